#pragma once
// How a point mass moves on the vibrating deck (PHYSICS.md §3): the closed-form throw theory of the
// linear stroke, and for any stroke a numerical integration of the same model (a point mass that
// sticks to the deck while pressed onto it, flies when the deck pulls away faster than gravity,
// and lands plastically without sliding), since closed forms exist only for the linear stroke.

#include <Eigen/Core>
#include <optional>

#include "solver/geometry/harmonic_motion.hpp"
#include "solver/geometry/rocking.hpp"
#include "solver/geometry/screen_deck.hpp"

namespace screendem {

// The closed form of PHYSICS.md §3.
struct ThrowTheory {
  double throw_number = 0.0;        // K_v
  double lift_off_phase_deg = 0.0;  // asin(1/K_v); NaN when K_v <= 1
  double flight_phase_deg = 0.0;    // Phi; NaN outside 1 < K_v < 3.297
  double transport_velocity = 0.0;  // m/s; 0 when K_v <= 1, NaN above 3.297
};

// K_v, lift-off and flight phase and the mean transport velocity under gravity g (m/s^2), for a
// deck at rest or with a linear stroke in the x-z plane; none for any other stroke.
std::optional<ThrowTheory> throw_theory(const ScreenSpec& screen, double g);

// The point-mass model integrated over many periods of the stroke.
struct PointMassTransport {
  double peak_normal_acceleration_g = 0.0;  // max |d2s_z/dt2| / |g|
  double throw_number = 0.0;                // max(-d2s_z/dt2) / (g cos alpha): > 1 lifts off
  double lift_off_phase_deg = 0.0;  // of a mass resting on the deck from t = 0, in the period of
                                    // the lowest frequency; NaN when it never lifts off
  double transport_velocity = 0.0;  // mean velocity along the deck (x), m/s
  double cross_velocity = 0.0;      // mean velocity across it (y), m/s
  double flights_per_period = 0.0;  // of the lowest frequency, in the measured window
};

// deck_gravity: gravity in the deck frame (ScreenSpec::deck_gravity), its z component < 0. Settles
// for 10 periods of the lowest frequency, then averages over 50.
PointMassTransport point_mass_transport(const HarmonicMotion& motion,
                                        const Eigen::Vector3d& deck_gravity);
// The same on a rocking deck at its point (x, z) (deck frame, at rest): that point's path and the
// surface's tilt there (the model is local: the motion at x everywhere). Without rocking, the one
// above.
PointMassTransport point_mass_transport(const HarmonicMotion& stroke, const Rocking& rocking,
                                        double x, double z, const Eigen::Vector3d& deck_gravity);

}  // namespace screendem
