// bench_bed: particle-steps per second on the resting bed of bed_scene.hpp. It settles for 0.24 s,
// then times 3000 steps and prints "PSPS <number>" and the share of time per phase.
// Usage: bench_bed [settle_seconds] [timed_steps] [layers]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "bed_scene.hpp"
#include "simulation.hpp"

int main(int argc, char** argv) {
  using namespace screendem;
  const double settle = argc > 1 ? std::atof(argv[1]) : 0.24;
  const long timed_steps = argc > 2 ? std::atol(argv[2]) : 3000;
  const int layers = argc > 3 ? std::atoi(argv[3]) : 10;
  Simulation sim(bench::bed_scene(layers));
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
  // entries whose spheres touch: what the force loop computes in full
  std::size_t touching = 0;
  {
    const auto& p = sim.particles();
    const auto& list = sim.neighbours();
    for (std::size_t e = 0; e < entries; ++e) {
      const auto i = list.owner[e], j = list.partner[e];
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      const double dz = p.z[i] - p.z[j];
      dx -= 0.198 * std::nearbyint(dx / 0.198);
      dy -= 0.198 * std::nearbyint(dy / 0.198);
      const double reach = p.radius[i] + p.radius[j];
      touching += dx * dx + dy * dy + dz * dz < reach * reach;
    }
  }
  const double per_particle = 1.0 / static_cast<double>(sim.particles().size());
  std::printf("particles %zu, list entries per particle %.2f (touching %.2f), rebuilds during timing %lld\n",
              sim.particles().size(), static_cast<double>(entries) * per_particle,
              static_cast<double>(touching) * per_particle, static_cast<long long>(sim.rebuilds() - rebuilds));
  std::printf("phases: neighbour %.1f %%, contacts %.1f %%, integration %.1f %%\n",
              100 * neighbour / phases, 100 * contacts / phases, 100 * integration / phases);
  std::printf("PSPS %.0f\n", static_cast<double>(sim.particles().size()) * static_cast<double>(timed_steps) / wall);
  return 0;
}
