#include "solver/geometry/throw_theory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/geometry/deck_pose.hpp"

namespace screendem {

std::optional<ThrowTheory> throw_theory(const ScreenSpec& s, double g) {
  if (s.rocking.moves()) return std::nullopt;  // the stroke varies along the deck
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

// The deck as a point mass on it sees it (deck frame, not turning): the path of the deck's point
// under it, and the component along the surface's normal of a vector. A translating deck's normal
// is z.
struct TranslatingDeck {
  const HarmonicMotion& motion;
  Eigen::Vector3d displacement(double t) const { return motion.displacement(t); }
  Eigen::Vector3d velocity(double t) const { return motion.velocity(t); }
  Eigen::Vector3d acceleration(double t) const { return motion.acceleration(t); }
  double normal(const Eigen::Vector3d& v, double) const { return v.z(); }
  double lowest_frequency() const { return motion.lowest_frequency(); }
  double highest_frequency() const { return motion.highest_frequency(); }
};

// A rocking deck at its point (x, z) of the deck at rest: that point's path exactly (the stroke
// plus the rotation R(theta) about the pivot), and the surface there turned by theta, normal
// (sin theta, 0, cos theta). The point mass sees this one point's motion (the model is local).
struct RockingDeckPoint {
  const HarmonicMotion& stroke;
  Rocking rocking;
  double arm_x = 0.0, arm_z = 0.0;  // the point from the pivot, at rest

  // R(theta) of the arm
  Eigen::Vector3d arm(double t) const {
    const double a = rocking.angle(t), c = std::cos(a), s = std::sin(a);
    return {c * arm_x + s * arm_z, 0.0, c * arm_z - s * arm_x};
  }
  static Eigen::Vector3d y_cross(const Eigen::Vector3d& v) { return {v.z(), 0.0, -v.x()}; }
  Eigen::Vector3d displacement(double t) const {
    return stroke.displacement(t) + arm(t) - Eigen::Vector3d(arm_x, 0.0, arm_z);
  }
  Eigen::Vector3d velocity(double t) const {
    return stroke.velocity(t) + rocking.rate(t) * y_cross(arm(t));
  }
  Eigen::Vector3d acceleration(double t) const {
    const double w = rocking.rate(t);
    return stroke.acceleration(t) + rocking.rate_change(t) * y_cross(arm(t)) - w * w * arm(t);
  }
  double normal(const Eigen::Vector3d& v, double t) const {
    const double a = rocking.angle(t);
    return std::sin(a) * v.x() + std::cos(a) * v.z();
  }
  double lowest_frequency() const { return screendem::lowest_frequency(stroke, rocking); }
  double highest_frequency() const { return screendem::highest_frequency(stroke, rocking); }
};

// The point mass: resting on the deck's point (moving with it), or in flight since `start` from
// `p0` at `v0` (deck frame). Where it lands it rests on the deck's point again, and `travel` keeps
// how far from that point it landed, added up: the model is local, each landing on the deck's
// motion at the one point (of a rocking deck, whose motion varies along it).
template <class Deck>
struct PointMass {
  const Deck& motion;
  Eigen::Vector3d gravity;
  bool resting = true;
  Eigen::Vector3d travel = Eigen::Vector3d::Zero(), p0 = Eigen::Vector3d::Zero(),
                  v0 = Eigen::Vector3d::Zero();
  double start = 0.0;
  int flights = 0;

  // relative to the deck's point (where it lands is its point again)
  Eigen::Vector3d position(double t) const {
    if (resting) return motion.displacement(t);
    const double tau = t - start;
    return p0 + v0 * tau + 0.5 * tau * tau * gravity;
  }
  // how far it has gone along the deck
  Eigen::Vector3d travelled(double t) const { return travel + position(t); }
  // the deck's push per unit mass needed to keep a resting mass on it; it lifts off below 0
  double push(double t) const { return motion.normal(motion.acceleration(t) - gravity, t); }
  // height above the deck in flight
  double gap(double t) const { return motion.normal(position(t) - motion.displacement(t), t); }

  void lift_off(double t) {
    p0 = position(t), v0 = motion.velocity(t), start = t;
    resting = false;
    ++flights;
  }
  void land(double t) {
    travel += position(t) - motion.displacement(t);
    travel.z() = 0.0;  // on the deck's surface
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

template <class Deck>
PointMassTransport integrate_point_mass(const Deck& motion, const Eigen::Vector3d& deck_gravity) {
  PointMassTransport r;
  r.lift_off_phase_deg = std::numeric_limits<double>::quiet_NaN();
  const double normal_g = -deck_gravity.z();
  const double period = 1.0 / motion.lowest_frequency();
  // about 1000 steps in the shortest period (each step's events are found exactly), at most 4e6
  constexpr int settle = 10, measured = 50;
  const double per_period =
      std::min(4e6 / (settle + measured),
               std::ceil(1000.0 * motion.highest_frequency() / motion.lowest_frequency()));
  const auto steps = static_cast<int>(per_period);
  const double h = period / per_period;

  PointMass<Deck> mass{.motion = motion, .gravity = deck_gravity};
  double peak_up = 0.0, peak_down = 0.0;
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  int flights_before = 0;
  for (int k = 0; k < steps * (settle + measured); ++k) {
    const double a = k * h, b = (k + 1) * h;
    const double az = motion.normal(motion.acceleration(b), b);
    peak_up = std::max(peak_up, az), peak_down = std::max(peak_down, -az);
    mass.advance(a, b);
    if (mass.flights == 1 && std::isnan(r.lift_off_phase_deg))
      r.lift_off_phase_deg = std::fmod(mass.start / period, 1.0) * 360.0;
    if (k + 1 == steps * settle) from = mass.travelled(b), flights_before = mass.flights;
  }
  const double window = measured * period;
  const Eigen::Vector3d travelled = mass.travelled(steps * (settle + measured) * h) - from;
  r.transport_velocity = travelled.x() / window;
  r.cross_velocity = travelled.y() / window;
  r.flights_per_period = static_cast<double>(mass.flights - flights_before) / measured;
  r.peak_normal_acceleration_g = std::max(peak_up, peak_down) / deck_gravity.norm();
  r.throw_number = peak_down / normal_g;
  return r;
}

}  // namespace

PointMassTransport point_mass_transport(const HarmonicMotion& motion,
                                        const Eigen::Vector3d& deck_gravity) {
  PointMassTransport r;
  r.lift_off_phase_deg = std::numeric_limits<double>::quiet_NaN();
  if (!motion.moves() || !(deck_gravity.z() < 0.0)) return r;
  return integrate_point_mass(TranslatingDeck{motion}, deck_gravity);
}

PointMassTransport point_mass_transport(const HarmonicMotion& stroke, const Rocking& rocking,
                                        double x, double z, const Eigen::Vector3d& deck_gravity) {
  if (!rocking.moves()) return point_mass_transport(stroke, deck_gravity);
  PointMassTransport r;
  r.lift_off_phase_deg = std::numeric_limits<double>::quiet_NaN();
  if (!(deck_gravity.z() < 0.0)) return r;
  return integrate_point_mass(
      RockingDeckPoint{stroke, rocking, x - rocking.pivot_x, z - rocking.pivot_z}, deck_gravity);
}

}  // namespace screendem
