#pragma once
// An infinite plane wall that may vibrate (a harmonic motion of its own, or the deck's stroke when
// it is one of the deck's walls), its analytic velocity used in every contact.

#include <Eigen/Core>

#include "solver/geometry/harmonic_motion.hpp"
#include "solver/geometry/rocking.hpp"

namespace screendem {

struct PlaneWall {
  Eigen::Vector3d point{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};  // unit, pointing into the particles' side
  HarmonicMotion motion;            // at rest unless its amplitude and frequency are > 0
  Rocking rocking;                  // a rocking deck's wall turns with it (point: at rest)
  int material = 0;                 // index into Scene::materials
};

}  // namespace screendem
