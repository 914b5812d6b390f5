#pragma once
// The time step a scene runs with and its limits (PHYSICS.md §1), planned before the first step
// (and printed by check).

#include <string>
#include <vector>

#include "scene/scene.hpp"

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
};

TimeStepReport plan_time_step(const Scene& scene);
// Throws std::invalid_argument naming the limit when the time step is above it.
void require_stable(const TimeStepReport& plan);

}  // namespace screendem
