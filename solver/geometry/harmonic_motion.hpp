#pragma once
// A rigid harmonic translation s(t) = A sin(2 pi f t) e and its analytic velocity ds/dt, which
// every contact with a moving surface uses (PHYSICS.md §2, §3): the deck's linear stroke, shared by
// the wire mesh, the feed plate and the deck's walls, and a vibrating plane wall's own motion.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace screendem {

struct HarmonicMotion {
  double amplitude = 0.0;              // A, m
  double frequency = 0.0;              // f, Hz
  Eigen::Vector3d direction{0, 0, 1};  // e, unit

  // amplitude and frequency are >= 0 (the config refuses negatives)
  bool moves() const { return amplitude > 0.0 && frequency > 0.0; }
  double omega() const { return 2.0 * std::numbers::pi * frequency; }
  Eigen::Vector3d displacement(double t) const {
    return amplitude * std::sin(omega() * t) * direction;
  }
  Eigen::Vector3d velocity(double t) const {
    return amplitude * omega() * std::cos(omega() * t) * direction;
  }
};

}  // namespace screendem
