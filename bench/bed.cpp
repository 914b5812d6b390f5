// bench_bed: particle-steps per second on the resting bed of bed_scene.hpp. It settles the bed for
// 0.24 s, then times 3000 steps and prints "PSPS <number>" with the share of time per phase and the
// touching entries per particle. With "compare" it settles a second bed with
// simulation.canonical_order = false (each pair once, scattered) and times the two alternately, in
// chunks, so that their ratio is measured in one run: "canonical order costs <ratio>".
// Usage: bench_bed [settle_seconds] [timed_steps] [layers] [compare]
// With BENCH_BED_SETTLED=FILE the settled bed is kept in FILE (a checkpoint; FILE.scatter for the
// second bed of compare) and read from there by the next run with the same arguments, so that two
// builds can be timed alternately on the same bed without settling it each time (a restart
// continues bit for bit).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "bed_scene.hpp"
#include "io/checkpoint_file.hpp"
#include "memory_report.hpp"
#include "solver/simulation.hpp"

namespace {

using namespace screendem;

// Entries whose spheres touch: what the force loop computes in full.
double touching_per_particle(const Simulation& sim) {
  const auto& p = sim.particles();
  const auto& list = sim.neighbours();
  const std::vector<std::uint32_t> owner = owners_of_entries(list);
  std::size_t touching = 0;
  for (std::size_t e = 0; e < list.entries(); ++e) {
    const auto i = owner[e], j = list.partner[e];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
    const double dz = p.z[i] - p.z[j];
    dx -= 0.198 * std::nearbyint(dx / 0.198);
    dy -= 0.198 * std::nearbyint(dy / 0.198);
    const double reach = p.radius[i] + p.radius[j];
    touching += dx * dx + dy * dy + dz * dz < reach * reach;
  }
  return static_cast<double>(touching) / static_cast<double>(p.size());
}

// The bed settled for `settle` seconds: from the cache file when it has this bed, else settled here
// (and cached when a file is named).
Simulation settled_bed(const Scene& scene, double settle, int layers) {
  const char* cache_variable = std::getenv("BENCH_BED_SETTLED");
  const std::string cache_name =
      cache_variable == nullptr
          ? std::string()
          : std::string(cache_variable) + (scene.canonical_order ? "" : ".scatter");
  const char* cache = cache_variable == nullptr ? nullptr : cache_name.c_str();
  const std::string key = "bench_bed layers " + std::to_string(layers) + " settle " +
                          std::to_string(settle) + (scene.canonical_order ? "" : " scatter");
  if (cache && std::filesystem::exists(cache)) {
    try {
      const CheckpointState state = read_checkpoint(cache, key);
      return Simulation(scene, &state);
    } catch (const std::runtime_error&) {
      // another bed: settle this one and replace it
    }
  }
  Simulation sim(scene);
  sim.advance(static_cast<std::int64_t>(settle / sim.time_step() + 0.5));
  if (cache) {
    CheckpointState state = sim.checkpoint();
    state.config = key;
    write_checkpoint(cache, state);
  }
  return sim;
}

double timed(Simulation& sim, long steps) {
  const auto start = std::chrono::steady_clock::now();
  sim.advance(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const double settle = argc > 1 ? std::atof(argv[1]) : 0.24;
  const long timed_steps = argc > 2 ? std::atol(argv[2]) : 3000;
  const int layers = argc > 3 ? std::atoi(argv[3]) : 10;
  const bool compare = argc > 4 && std::strcmp(argv[4], "compare") == 0;

  Simulation sim = settled_bed(bench::bed_scene(layers), settle, layers);
  const PhaseTimes before = sim.phase_times();
  const auto rebuilds = sim.rebuilds();
  double wall = 0.0;
  if (!compare) {
    wall = timed(sim, timed_steps);
  } else {
    Scene scatter_scene = bench::bed_scene(layers);
    scatter_scene.canonical_order = false;
    Simulation scatter = settled_bed(scatter_scene, settle, layers);
    double scatter_wall = 0.0;
    for (long done = 0; done < timed_steps; done += 250) {
      wall += timed(sim, 250);
      scatter_wall += timed(scatter, 250);
    }
    std::printf("PSPS scatter %.0f\n", static_cast<double>(scatter.particles().size()) *
                                           static_cast<double>(timed_steps) / scatter_wall);
    std::printf("canonical order costs %.3f (scatter PSPS / canonical PSPS)\n",
                wall / scatter_wall);
  }
  const PhaseTimes after = sim.phase_times();
  const double neighbour = after.neighbour - before.neighbour,
               contacts = after.contacts - before.contacts,
               integration = after.integration - before.integration;
  const double phases = neighbour + contacts + integration;
  const double per_particle = 1.0 / static_cast<double>(sim.particles().size());
  std::printf(
      "particles %zu, list entries per particle %.2f (touching %.2f), rebuilds during timing "
      "%lld\n",
      sim.particles().size(), static_cast<double>(sim.neighbours().entries()) * per_particle,
      touching_per_particle(sim), static_cast<long long>(sim.rebuilds() - rebuilds));
  std::printf("phases: neighbour %.1f %%, contacts %.1f %%, integration %.1f %%\n",
              100 * neighbour / phases, 100 * contacts / phases, 100 * integration / phases);
  std::printf("PSPS %.0f\n", static_cast<double>(sim.particles().size()) *
                                 static_cast<double>(timed_steps) / wall);
  bench::print_memory(sim);
  return 0;
}
