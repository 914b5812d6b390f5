#pragma once
// Where the time step's wall-clock time goes, per phase (summary.json "seconds", the benchmarks).

#include <chrono>

namespace screendem {

// Wall-clock seconds spent per phase of the step.
struct PhaseTimes {
  double neighbour = 0.0, contacts = 0.0, integration = 0.0;
  double wall_contacts = 0.0;  // the part of contacts spent on walls and the deck
  double screen = 0.0;         // feed and samples
  double halo = 0.0;           // several ranks: ghost refresh and the step's flag reductions
};

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace screendem
