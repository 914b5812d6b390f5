#pragma once
// The screen deck of PHYSICS.md §3 in the deck frame (x along the deck toward the discharge, y
// across, z normal): a solid feed plate before x = 0, a wire mesh between x = 0 and x = L, moving
// rigidly with the deck's stroke, a sum of harmonics in the deck frame (harmonic_motion.hpp; the
// linear stroke s(t) = A sin(2 pi f t) e_s with e_s = (cos beta, 0, sin beta) is one).

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>

#include "geometry/harmonic_motion.hpp"

namespace screendem {

enum class WireShape { round, square };
// square: wires along x and along y; slots: wires along x only (a harp deck, and W1's two wires)
enum class MeshKind { square, slots };

struct ScreenSpec {
  double length = 1.0;           // L, mesh from x = 0 to x = L, m
  double width = 0.12;           // W, m
  double inclination_deg = 0.0;  // alpha, deck sloping down toward the discharge
  double aperture = 0.01;        // w, clear opening, m
  double wire_diameter = 0.002;  // d_w, m
  WireShape wire_shape = WireShape::round;
  MeshKind mesh = MeshKind::square;
  bool periodic_width = true;
  double feed_length = 0.1;  // solid plate from x = -feed_length to 0, m
  double height = 0.25;      // top of the domain above the deck, m
  // the deck's stroke, which the mesh, the feed plate and the deck's walls share; at rest when
  // empty. motion_kind names the config's shortcut ("linear", "circular", ...) for the reports.
  HarmonicMotion motion;
  std::string motion_kind = "linear";

  double pitch() const { return aperture + wire_diameter; }
  double wire_radius() const { return 0.5 * wire_diameter; }
  double inclination() const { return inclination_deg * std::numbers::pi / 180.0; }
  // Lab gravity (along -z of the lab) seen in the deck frame: g (sin alpha, 0, -cos alpha).
  Eigen::Vector3d deck_gravity(const Eigen::Vector3d& lab_gravity) const {
    const double a = inclination();
    const Eigen::Vector3d ex(std::cos(a), 0.0, -std::sin(a)), ez(std::sin(a), 0.0, std::cos(a));
    return {lab_gravity.dot(ex), lab_gravity.y(), lab_gravity.dot(ez)};
  }
};

}  // namespace screendem
