#pragma once
// A deck's rocking: a rotation about an axis parallel to y through a pivot point, by the angle
// theta(t) = Theta sin(2 pi f t + phase), on top of its stroke (harmonic_motion.hpp), as real
// exciters move a deck whose stroke varies along it. A positive angle turns the deck's +x end
// down about the pivot (the right-handed rotation about +y). The pivot is a point of the deck
// frame at rest (x along the deck, z normal to it); it moves with the stroke.

#include <cmath>
#include <numbers>

namespace screendem {

struct Rocking {
  double amplitude = 0.0;  // Theta, rad (>= 0)
  double frequency = 0.0;  // f, Hz
  double phase = 0.0;      // rad
  double pivot_x = 0.0, pivot_z = 0.0;

  bool moves() const { return amplitude > 0.0 && frequency > 0.0; }
  double omega() const { return 2.0 * std::numbers::pi * frequency; }
  double angle(double t) const { return amplitude * std::sin(omega() * t + phase); }
  double rate(double t) const { return amplitude * omega() * std::cos(omega() * t + phase); }
  double rate_change(double t) const {
    return -amplitude * omega() * omega() * std::sin(omega() * t + phase);
  }
  // A bound on the rocking's displacement and speed of a deck point at most `distance` from the
  // pivot (|2 sin(theta/2)| <= Theta).
  double reach(double distance) const { return moves() ? amplitude * distance : 0.0; }
  double peak_speed(double distance) const {
    return moves() ? amplitude * omega() * distance : 0.0;
  }
};

}  // namespace screendem
