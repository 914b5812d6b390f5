#pragma once
// An infinite plane wall that may vibrate: displacement s(t) = A sin(2 pi f t) e, with the analytic
// wall velocity ds/dt used in every contact.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace screendem {

struct PlaneWall {
  Eigen::Vector3d point{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};  // unit, pointing into the particles' side
  double amplitude = 0.0;           // m
  double frequency = 0.0;           // Hz
  Eigen::Vector3d direction{0, 0, 1};

  bool vibrates() const { return amplitude != 0.0 && frequency != 0.0; }
  Eigen::Vector3d displacement(double t) const {
    return amplitude * std::sin(2.0 * std::numbers::pi * frequency * t) * direction;
  }
  Eigen::Vector3d velocity(double t) const {
    const double omega = 2.0 * std::numbers::pi * frequency;
    return amplitude * omega * std::cos(omega * t) * direction;
  }
};

}  // namespace screendem
