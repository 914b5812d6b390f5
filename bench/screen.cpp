// bench_screen: particle-steps per second on the reference screen (configs/reference.toml) once the
// deck holds its steady load. It runs the scene for `settle` simulated seconds, then times whole
// vibration periods of the real time loop (particles fly most of a period and land on the wires
// in the rest) and prints "PSPS <number>", the phases, and what the particle-deck contacts cost
// per step against the particle-particle contacts.
// Usage: bench_screen [settle_seconds=4] [periods=1] [config=configs/reference.toml]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/scene_config.hpp"
#include "memory_report.hpp"
#include "solver/simulation.hpp"

namespace {

using namespace screendem;
using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
  const double settle = argc > 1 ? std::atof(argv[1]) : 4.0;
  const double periods = argc > 2 ? std::atof(argv[2]) : 1.0;
  const std::string config =
      argc > 3 ? argv[3] : std::string(SCREENDEM_SOURCE_DIR) + "/configs/reference.toml";
  const Scene scene = load_scene(config, {}).scene;
  Simulation sim(scene);

  const auto start = Clock::now();
  auto last_report = start;
  while (sim.time() < settle) {
    sim.advance(std::min<std::int64_t>(
        20000, static_cast<std::int64_t>((settle - sim.time()) / sim.time_step()) + 1));
    if (seconds_since(last_report) > 30.0) {
      last_report = Clock::now();
      std::fprintf(stderr, "settling: t = %.2f of %.2f s, %zu particles, %.0f s\n", sim.time(),
                   settle, sim.particles().size(), seconds_since(start));
    }
  }

  const auto steps = static_cast<std::int64_t>(
      std::llround(periods / (scene.screen->motion.lowest_frequency() * sim.time_step())));
  const PhaseTimes before = sim.phase_times();
  const std::int64_t particle_steps = sim.particle_steps(), rebuilds = sim.rebuilds();
  const auto timed = Clock::now();
  sim.advance(steps);
  const double wall = seconds_since(timed);
  const PhaseTimes after = sim.phase_times();
  const double neighbour = after.neighbour - before.neighbour,
               contacts = after.contacts - before.contacts,
               integration = after.integration - before.integration,
               screen = after.screen - before.screen;
  const double phases = neighbour + contacts + integration + screen;
  std::printf("reference screen after %.2f s: %zu particles on the deck, %s\n", sim.time(),
              sim.particles().size(), sim.variant().name().c_str());
  std::printf(
      "phases: neighbour %.1f %%, contacts %.1f %%, integration %.1f %%, feed+samples %.1f %%\n",
      100 * neighbour / phases, 100 * contacts / phases, 100 * integration / phases,
      100 * screen / phases);
  std::printf("PSPS %.0f\n", static_cast<double>(sim.particle_steps() - particle_steps) / wall);
  // (for cycles per particle-step: perf stat of this run minus one with periods = 0)
  std::printf("particle-steps %lld, steps per neighbour rebuild %.1f\n",
              static_cast<long long>(sim.particle_steps() - particle_steps),
              static_cast<double>(steps) /
                  static_cast<double>(std::max<std::int64_t>(1, sim.rebuilds() - rebuilds)));

  const double walls = after.wall_contacts - before.wall_contacts, pairs = contacts - walls;
  std::printf(
      "contacts per step: particle-particle %.3g s, particle-deck and walls %.3g s: the "
      "wires cost %.3f of the pairs\n",
      pairs / static_cast<double>(steps), walls / static_cast<double>(steps), walls / pairs);
  bench::print_memory(sim);
  return 0;
}
