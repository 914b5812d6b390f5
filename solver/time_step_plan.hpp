#pragma once
// The time step a scene runs with and its limits (PHYSICS.md §1), planned before the first step
// (and printed by check).

#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace screendem {

// What the scene needs before the first step: time step and its limits (also printed by check).
struct TimeStepReport {
  struct Duration {
    std::string pair;  // e.g. "particle-particle r=0.0025+0.0025"
    double reduced_mass, contact_duration, stability_limit;
  };
  std::vector<Duration> durations;
  double shortest_contact_duration = 0.0;
  double stability_limit = 0.0;
  double time_step = 0.0;
  bool automatic = true;
  // "auto" with a time_step_fraction that would put the step above the stability limit: the step
  // is capped at stable_share of the limit (`check` and `run` say so)
  bool capped = false;
  static constexpr double stable_share = 0.9;
  // the Hertz-Mindlin law: the speed its contact durations and limits are taken at (impact_speed),
  // and the Rayleigh time of the smallest sphere, s
  double impact_speed = 0.0, rayleigh_time = 0.0;
};

TimeStepReport plan_time_step(const Scene& scene);
// The largest normal speed two bodies of the scene can meet at, m/s: twice the fastest a particle
// can start or be fed, plus a fall through the domain's height, plus the deck's or a wall's peak
// speed, at least 0.1 m/s (the Hertz law's contact is shorter and stiffer the faster it is).
double impact_speed(const Scene& scene);
// Throws std::invalid_argument naming the limit when the time step is above it.
void require_stable(const TimeStepReport& plan);

}  // namespace screendem
