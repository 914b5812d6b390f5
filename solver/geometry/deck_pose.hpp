#pragma once
// Where the deck is at one time: its stroke's displacement s and velocity, and, on a rocking deck,
// its angle theta about the pivot P (rocking.hpp). A point X of the deck at rest is at
// s + P + R(theta) (X - P), and moves at ds/dt + dtheta/dt y x (q - s - P) at its lab point q
// (PHYSICS.md §3: every contact uses the analytic velocity of the point it touches). Without
// rocking the deck only translates, and every mapping below is today's x - s, bit for bit.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "solver/geometry/harmonic_motion.hpp"
#include "solver/geometry/rocking.hpp"

namespace screendem {

struct DeckPose {
  double shift_x = 0, shift_y = 0, shift_z = 0, velocity_x = 0, velocity_y = 0, velocity_z = 0;
  bool rocks = false;  // the rest is used only when it rocks
  double cos_angle = 1.0, sin_angle = 0.0, angular_velocity = 0.0;
  double pivot_x = 0.0, pivot_z = 0.0;

  static DeckPose at(const HarmonicMotion& stroke, const Rocking& rocking, double t) {
    const Eigen::Vector3d d = stroke.displacement(t), u = stroke.velocity(t);
    DeckPose pose{d.x(), d.y(), d.z(), u.x(), u.y(), u.z()};
    if (rocking.moves()) {
      const double angle = rocking.angle(t);
      pose.rocks = true;
      pose.cos_angle = std::cos(angle), pose.sin_angle = std::sin(angle);
      pose.angular_velocity = rocking.rate(t);
      pose.pivot_x = rocking.pivot_x, pose.pivot_z = rocking.pivot_z;
    }
    return pose;
  }

  // The deck-frame x and z (the deck at rest) of a lab point's x and z: R(-theta) (x - s - P) + P.
  void to_deck(double x, double z, double& xd, double& zd) const {
    xd = x - shift_x, zd = z - shift_z;
    if (rocks) unturn(cos_angle, sin_angle, pivot_x, pivot_z, xd, zd);
  }
  // The turn of to_deck alone, on a point already relative to the shifted deck (x - s), without a
  // branch: the vectorised loops over every particle call it with their local copies.
  static void unturn(double cos_a, double sin_a, double px, double pz, double& xd, double& zd) {
    const double rx = xd - px, rz = zd - pz;
    xd = cos_a * rx - sin_a * rz + px, zd = sin_a * rx + cos_a * rz + pz;
  }
  // A deck-frame vector's x and z turned into the lab: R(theta) v (rocking only).
  void turn_to_lab(double& vx, double& vz) const {
    const double ax = vx, az = vz;
    vx = cos_angle * ax + sin_angle * az;
    vz = cos_angle * az - sin_angle * ax;
  }
  // A lab vector's x and z in the deck frame: R(-theta) v (rocking only).
  void turn_to_deck(double& vx, double& vz) const {
    const double ax = vx, az = vz;
    vx = cos_angle * ax - sin_angle * az;
    vz = cos_angle * az + sin_angle * ax;
  }
  // The velocity x and z of the deck's material at lab point (x, z).
  void velocity_at(double x, double z, double& ux, double& uz) const {
    ux = velocity_x, uz = velocity_z;
    if (rocks) {
      ux += angular_velocity * (z - shift_z - pivot_z);
      uz -= angular_velocity * (x - shift_x - pivot_x);
    }
  }
  // Where deck point (xd, zd) is in the lab, and its displacement from rest (the feed's inlet).
  Eigen::Vector3d displacement_of(double xd, double zd) const {
    if (!rocks) return {shift_x, shift_y, shift_z};
    double rx = xd - pivot_x, rz = zd - pivot_z;
    turn_to_lab(rx, rz);
    return {shift_x + pivot_x + rx - xd, shift_y, shift_z + pivot_z + rz - zd};
  }
  Eigen::Vector3d velocity_of(double xd, double zd) const {
    const Eigen::Vector3d lab = displacement_of(xd, zd) + Eigen::Vector3d(xd, 0.0, zd);
    double ux, uz;
    velocity_at(lab.x(), lab.z(), ux, uz);
    return {ux, velocity_y, uz};
  }
};

// The lowest and highest frequency the deck moves at, its stroke's and its rocking's (0 at rest).
inline double lowest_frequency(const HarmonicMotion& stroke, const Rocking& rocking) {
  const double f = stroke.lowest_frequency();
  if (!rocking.moves()) return f;
  return f > 0.0 ? std::min(f, rocking.frequency) : rocking.frequency;
}
inline double highest_frequency(const HarmonicMotion& stroke, const Rocking& rocking) {
  return std::max(stroke.highest_frequency(), rocking.moves() ? rocking.frequency : 0.0);
}

}  // namespace screendem
