// bench_bed: particle-steps per second on the resting bed of bed_scene.hpp. It settles for 0.24 s,
// then times 3000 steps and prints "PSPS <number>" and the share of time per phase.
// Usage: bench_bed [settle_seconds] [timed_steps]

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bed_scene.hpp"
#include "simulation.hpp"

int main(int argc, char** argv) {
  using namespace screendem;
  const double settle = argc > 1 ? std::atof(argv[1]) : 0.24;
  const long timed_steps = argc > 2 ? std::atol(argv[2]) : 3000;
  Simulation sim(bench::bed_scene());
  sim.advance(static_cast<std::int64_t>(settle / sim.time_step() + 0.5));
  const PhaseTimes before = sim.phase_times();
  const auto rebuilds = sim.rebuilds();
  const auto start = std::chrono::steady_clock::now();
  sim.advance(timed_steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const PhaseTimes after = sim.phase_times();
  const double neighbour = after.neighbour - before.neighbour, contacts = after.contacts - before.contacts,
               integration = after.integration - before.integration;
  const double phases = neighbour + contacts + integration;
  std::size_t entries = sim.neighbours().entries();
  std::printf("particles %zu, list entries per particle %.2f, rebuilds during timing %lld\n",
              sim.particles().size(), static_cast<double>(entries) / static_cast<double>(sim.particles().size()),
              static_cast<long long>(sim.rebuilds() - rebuilds));
  std::printf("phases: neighbour %.1f %%, contacts %.1f %%, integration %.1f %%\n",
              100 * neighbour / phases, 100 * contacts / phases, 100 * integration / phases);
  std::printf("PSPS %.0f\n", static_cast<double>(sim.particles().size()) * static_cast<double>(timed_steps) / wall);
  return 0;
}
