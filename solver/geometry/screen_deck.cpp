#include "geometry/screen_deck.hpp"

#include <limits>

namespace screendem {

ThrowTheory throw_theory(const ScreenSpec& s, double g) {
  ThrowTheory t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double beta = s.stroke_angle(), alpha = s.inclination(), omega = s.stroke().omega();
  t.throw_number = s.amplitude * omega * omega * std::sin(beta) / (g * std::cos(alpha));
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
  t.transport_velocity = std::numbers::pi * s.amplitude * omega * std::cos(beta) * ratio * ratio *
                         (1.0 + std::tan(alpha) * std::tan(beta)) / kv;
  return t;
}

}  // namespace screendem
