// Facts of a scene that several parts of the solver need: the spheres it can hold, how many it
// starts with, its skin, its clumps and the kernel variant its physics needs.

#include "solver/scene_facts.hpp"

#include <algorithm>
#include <numbers>

#include "solver/bodies/clump_shape.hpp"

namespace screendem {

// Every kind of sphere the scene can hold: explicit, lattices and feed classes.
std::vector<SphereKind> sphere_kinds(const Scene& scene) {
  std::vector<SphereKind> kinds;
  for (const auto& s : scene.particles) {
    const double density = scene.materials[s.material].density;
    if (s.shape < 0) {
      kinds.push_back({s.radius, sphere_mass(s.radius, density), s.material});
      continue;
    }
    // a clump's members: their own radius, the whole clump's mass
    const ClumpTemplate t = scaled_to(scene.shapes[s.shape], 2.0 * s.radius);
    const double mass = density * mass_properties(t.members).volume;
    for (const auto& m : t.members) kinds.push_back({m.radius, mass, s.material});
  }
  for (const auto& l : scene.lattices)
    kinds.push_back(
        {l.radius, sphere_mass(l.radius, scene.materials[l.material].density), l.material});
  if (scene.feed && scene.feed->distribution) {
    // a distribution's spheres: the two ends of its range bound the contacts of every size between
    const auto& classes = scene.feed->classes;
    const double density = scene.materials[scene.feed->material].density;
    for (const double d : {classes.front().smallest, classes.back().largest})
      kinds.push_back({0.5 * d, sphere_mass(0.5 * d, density), scene.feed->material});
  } else if (scene.feed) {
    for (const auto& c : scene.feed->classes) {
      const double density = scene.materials[scene.feed->material].density;
      if (c.shape < 0) {
        kinds.push_back(
            {0.5 * c.diameter, sphere_mass(0.5 * c.diameter, density), scene.feed->material});
        continue;
      }
      const ClumpTemplate t = scaled_to(scene.shapes[c.shape], c.diameter);
      const double mass = density * mass_properties(t.members).volume;
      for (const auto& m : t.members) kinds.push_back({m.radius, mass, scene.feed->material});
    }
  }
  std::sort(kinds.begin(), kinds.end());
  kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
  return kinds;
}

// The largest distance of a member's centre from its clump's centre of mass over the clumps the
// scene can hold (0 without clumps): how far outside its owner's slab a member can lie.
double clump_reach(const Scene& scene) {
  double reach = 0.0;
  auto add = [&](int shape, double diameter) {
    if (shape < 0) return;
    for (const auto& m : scaled_to(scene.shapes[shape], diameter).members)
      reach = std::max(reach, m.centre.norm());
  };
  for (const auto& s : scene.particles) add(s.shape, 2.0 * s.radius);
  if (scene.feed)
    for (const auto& c : scene.feed->classes) add(c.shape, c.diameter);
  return reach;
}

bool scene_has_clumps(const Scene& scene) {
  bool clumps = false;
  for (const auto& s : scene.particles) clumps |= s.shape >= 0;
  if (scene.feed)
    for (const auto& c : scene.feed->classes) clumps |= c.shape >= 0;
  return clumps;
}

std::vector<const ContactLaw*> scene_laws(const Scene& scene) {
  std::vector<const ContactLaw*> laws{&scene.particle_law, &scene.wall_law};
  for (const ContactLaw& law : scene.wall_law_by_material) laws.push_back(&law);
  for (const auto& surface : {&scene.wall_laws, &scene.deck_laws})
    for (const auto& by_material : *surface)
      for (const ContactLaw& law : by_material) laws.push_back(&law);
  for (const ContactLaw& law : scene.pair_laws.laws) laws.push_back(&law);
  return laws;
}

bool uses_hertz(const Scene& scene) {
  const auto laws = scene_laws(scene);
  return std::any_of(laws.begin(), laws.end(), [](const ContactLaw* l) { return l->hertz(); });
}

KernelVariant choose_variant(const Scene& scene) {
  KernelVariant v;
  for (const ContactLaw* law : scene_laws(scene)) {
    v.friction |= law->friction > 0.0;
    v.rolling |= law->rolling_friction > 0.0;
  }
  v.moving_walls = std::any_of(scene.walls.begin(), scene.walls.end(),
                               [](const PlaneWall& w) { return w.motion.moves(); });
  v.canonical = scene.canonical_order;
  v.hertz = scene.particle_law.hertz();  // the pair kernel's, and the surfaces' common kind
  v.cohesion = scene.cohesion.active();
  v.screen = scene.screen.has_value();
  v.moving_walls |= v.screen && scene.screen->moves();
  return v;
}

std::size_t particle_count(const Scene& scene) {
  std::size_t n = scene.particles.size();
  for (const auto& l : scene.lattices)
    n += static_cast<std::size_t>(l.counts[0]) * l.counts[1] * l.counts[2];
  return n;
}

double neighbour_skin(const Scene& scene) {
  if (scene.skin) return *scene.skin;
  double min_radius = std::numeric_limits<double>::infinity();
  for (const auto& kind : sphere_kinds(scene)) min_radius = std::min(min_radius, kind.radius);
  return 0.5 * (std::isfinite(min_radius) ? min_radius : 1.0);
}

}  // namespace screendem
