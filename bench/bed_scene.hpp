#pragma once
// The resting bed the peer codes were measured on (issue 2): 20,250 spheres d = 4 mm on a jittered
// 45 x 45 x 10 simple-cubic lattice of spacing 4.4 mm, periodic in x and y over 0.198 m, a bottom
// plane, k_n = 1e4 N/m, e = 0.5, k_t = 2/7 k_n, mu = 0.5 (walls the same), skin 1 mm, dt = 1e-5 s.

#include "solver/scene/scene.hpp"

namespace screendem::bench {

inline Scene bed_scene(int layers = 10) {
  Scene s;
  s.name = "bed";
  s.time_step = 1e-5;
  s.skin = 0.001;
  s.materials = {Material{"glass", 2500.0}};
  s.particle_law = ContactLaw{1e4, 0.5, 2.0 / 7.0 * 1e4, 0.5, 0.0};
  s.wall_law = s.particle_law;
  s.domain_lower = {0.0, 0.0, 0.0};
  s.domain_upper = {0.198, 0.198, 0.1};
  s.periodic = {true, true, false};
  PlaneWall floor;
  s.walls = {floor};
  LatticeSpec l;
  l.origin = {0.0022, 0.0022, 0.0025};
  l.counts = {45, 45, layers};
  l.spacing = 0.0044;
  l.radius = 0.002;
  l.jitter = 0.0003;
  s.lattices = {l};
  s.final_state = false;
  return s;
}

}  // namespace screendem::bench
