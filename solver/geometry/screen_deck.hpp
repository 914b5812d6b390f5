#pragma once
// The screen deck of PHYSICS.md §3 in the deck frame (x along the deck toward the discharge, y
// across, z normal): a solid feed plate before x = 0, a wire mesh between x = 0 and x = L, a rigid
// harmonic stroke s(t) = A sin(2 pi f t) e_s with e_s = (cos beta, 0, sin beta)
// (harmonic_motion.hpp).

#include <Eigen/Core>
#include <cmath>
#include <numbers>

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
  double amplitude = 0.0;    // A, half stroke, m
  double frequency = 0.0;    // f, Hz
  double stroke_angle_deg = 45.0;

  double pitch() const { return aperture + wire_diameter; }
  double wire_radius() const { return 0.5 * wire_diameter; }
  double inclination() const { return inclination_deg * std::numbers::pi / 180.0; }
  double stroke_angle() const { return stroke_angle_deg * std::numbers::pi / 180.0; }
  Eigen::Vector3d stroke_direction() const {
    return {std::cos(stroke_angle()), 0.0, std::sin(stroke_angle())};
  }
  // the deck's linear stroke, which the mesh, the feed plate and the deck's walls share
  HarmonicMotion stroke() const { return {amplitude, frequency, stroke_direction()}; }
  // Lab gravity (along -z of the lab) seen in the deck frame: g (sin alpha, 0, -cos alpha).
  Eigen::Vector3d deck_gravity(const Eigen::Vector3d& lab_gravity) const {
    const double a = inclination();
    const Eigen::Vector3d ex(std::cos(a), 0.0, -std::sin(a)), ez(std::sin(a), 0.0, std::cos(a));
    return {lab_gravity.dot(ex), lab_gravity.y(), lab_gravity.dot(ez)};
  }
};

// The point-mass throw theory of PHYSICS.md §3.
struct ThrowTheory {
  double throw_number = 0.0;        // K_v
  double lift_off_phase_deg = 0.0;  // asin(1/K_v); NaN when K_v <= 1
  double flight_phase_deg = 0.0;    // Phi; NaN outside 1 < K_v < 3.297
  double transport_velocity = 0.0;  // m/s; 0 when K_v <= 1, NaN above 3.297
};

// K_v, lift-off and flight phase and the mean transport velocity for a deck under gravity g
// (m/s^2).
ThrowTheory throw_theory(const ScreenSpec& screen, double g);

}  // namespace screendem
