#include "solver/geometry/throw_theory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace screendem {

std::optional<ThrowTheory> throw_theory(const ScreenSpec& s, double g) {
  int moving = 0;
  const Harmonic* stroke = nullptr;
  for (const Harmonic& h : s.motion.harmonics)
    if (h.moves()) ++moving, stroke = &h;
  ThrowTheory t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (moving == 0) {  // at rest: K_v = 0
    t.lift_off_phase_deg = t.flight_phase_deg = nan;
    return t;
  }
  if (moving > 1 || stroke->direction.y() != 0.0 || stroke->direction.z() < 0.0)
    return std::nullopt;
  // e_s = (cos beta, 0, sin beta)
  const double cos_beta = stroke->direction.x(), sin_beta = stroke->direction.z();
  const double alpha = s.inclination(), omega = stroke->omega(), amplitude = stroke->amplitude;
  t.throw_number = amplitude * omega * omega * sin_beta / (g * std::cos(alpha));
  const double kv = t.throw_number;
  if (!(kv > 1.0)) {
    t.lift_off_phase_deg = t.flight_phase_deg = nan;
    return t;
  }
  const double phi = std::asin(1.0 / kv);
  t.lift_off_phase_deg = phi * 180.0 / std::numbers::pi;
  if (kv >= std::sqrt(1.0 + std::numbers::pi * std::numbers::pi)) {
    t.flight_phase_deg = t.transport_velocity = nan;
    return t;
  }
  // the flight ends where the deck catches the particle: the first root Phi > 0 of
  // h(Phi) = sin(phi) + Phi cos(phi) - sin(phi + Phi) - Phi^2 / (2 K_v); h > 0 in flight.
  auto h = [&](double x) {
    return std::sin(phi) + x * std::cos(phi) - std::sin(phi + x) - x * x / (2.0 * kv);
  };
  // h ~ Phi^3 cos(phi) / 6 near 0 (the Phi^2 terms cancel): start where that is far above the
  // round-off of the sum, or a rounding below zero ends the search at once
  double lower = 1e-2, upper = lower;
  while (h(upper) > 0.0 && upper < 4.0 * std::numbers::pi) upper += 0.01;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lower + upper);
    (h(mid) > 0.0 ? lower : upper) = mid;
  }
  const double flight = 0.5 * (lower + upper);
  t.flight_phase_deg = flight * 180.0 / std::numbers::pi;
  const double ratio = flight / (2.0 * std::numbers::pi);
  // cos beta (1 + tan alpha tan beta), which also holds at beta = 90 deg
  t.transport_velocity = std::numbers::pi * amplitude * omega *
                         (cos_beta + std::tan(alpha) * sin_beta) * ratio * ratio / kv;
  return t;
}

namespace {

// The point mass: resting on the deck (moving with it, offset by `rest` from the deck's origin), or
// in flight since `start` from `p0` at `v0` (deck frame).
struct PointMass {
  const HarmonicMotion& motion;
  Eigen::Vector3d gravity;
  bool resting = true;
  Eigen::Vector3d rest = Eigen::Vector3d::Zero(), p0 = Eigen::Vector3d::Zero(),
                  v0 = Eigen::Vector3d::Zero();
  double start = 0.0;
  int flights = 0;

  Eigen::Vector3d position(double t) const {
    if (resting) return motion.displacement(t) + rest;
    const double tau = t - start;
    return p0 + v0 * tau + 0.5 * tau * tau * gravity;
  }
  // the deck's push per unit mass needed to keep a resting mass on it; it lifts off below 0
  double push(double t) const { return motion.acceleration(t).z() - gravity.z(); }
  // height above the deck in flight
  double gap(double t) const { return position(t).z() - motion.displacement(t).z(); }

  void lift_off(double t) {
    p0 = position(t), v0 = motion.velocity(t), start = t;
    resting = false;
    ++flights;
  }
  void land(double t) {
    rest = position(t) - motion.displacement(t);
    rest.z() = 0.0;  // on the deck's surface
    resting = true;
  }
  // The first t in [a, b] where f turns from > 0 (at a, or just after it) to <= 0 at b.
  template <class F>
  static double first_root(F f, double a, double b) {
    for (int k = 0; k < 80 && b - a > 0.0; ++k) {
      const double mid = 0.5 * (a + b);
      (f(mid) > 0.0 ? a : b) = mid;
    }
    return b;
  }
  // From `now` to `end`: every lift-off and landing inside, found to round-off.
  void advance(double now, double end) {
    for (int events = 0; events < 100 && now < end; ++events) {
      if (resting) {
        if (push(end) >= 0.0) return;
        const double t =
            push(now) < 0.0 ? now : first_root([&](double x) { return push(x); }, now, end);
        lift_off(t);
        now = t;
      } else {
        if (gap(end) > 0.0) return;
        const double t = first_root([&](double x) { return gap(x); }, now, end);
        land(t);
        now = t;
        if (push(now) < 0.0) lift_off(now);  // pulled away again at once
      }
    }
  }
};

}  // namespace

PointMassTransport point_mass_transport(const HarmonicMotion& motion,
                                        const Eigen::Vector3d& deck_gravity) {
  PointMassTransport r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.lift_off_phase_deg = nan;
  if (!motion.moves() || !(deck_gravity.z() < 0.0)) return r;
  const double normal_g = -deck_gravity.z();
  const double period = 1.0 / motion.lowest_frequency();
  // about 1000 steps in the shortest period (each step's events are found exactly), at most 4e6
  constexpr int settle = 10, measured = 50;
  const double per_period =
      std::min(4e6 / (settle + measured),
               std::ceil(1000.0 * motion.highest_frequency() / motion.lowest_frequency()));
  const auto steps = static_cast<int>(per_period);
  const double h = period / per_period;

  PointMass mass{.motion = motion, .gravity = deck_gravity};
  double peak_up = 0.0, peak_down = 0.0;
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  int flights_before = 0;
  for (int k = 0; k < steps * (settle + measured); ++k) {
    const double a = k * h, b = (k + 1) * h;
    const double az = motion.acceleration(b).z();
    peak_up = std::max(peak_up, az), peak_down = std::max(peak_down, -az);
    mass.advance(a, b);
    if (mass.flights == 1 && std::isnan(r.lift_off_phase_deg))
      r.lift_off_phase_deg = std::fmod(mass.start / period, 1.0) * 360.0;
    if (k + 1 == steps * settle) from = mass.position(b), flights_before = mass.flights;
  }
  const double window = measured * period;
  const Eigen::Vector3d travelled = mass.position(steps * (settle + measured) * h) - from;
  r.transport_velocity = travelled.x() / window;
  r.cross_velocity = travelled.y() / window;
  r.flights_per_period = static_cast<double>(mass.flights - flights_before) / measured;
  r.peak_normal_acceleration_g = std::max(peak_up, peak_down) / deck_gravity.norm();
  r.throw_number = peak_down / normal_g;
  return r;
}

}  // namespace screendem
