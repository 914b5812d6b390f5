#include "app/scene_setup.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "app/scene_estimate.hpp"
#include "io/config_error.hpp"
#include "partitioning/communicator.hpp"
#include "solver/geometry/deck_pose.hpp"

namespace screendem {

namespace {

// "file:line:column: " of a dotted key of the scene as read (see location_of), or "file: ".
std::string where(const LoadedScene& loaded, const std::string& config, const std::string& key) {
  const toml::node* node = node_at(loaded.effective, key);
  return node ? location_of(*node, config) : config + ": ";
}

// A time step so small that the run would never end (or overflow the step counter), one longer
// than the run, and one that cannot resolve the deck's stroke are refused.
void refuse_meaningless_steps(const LoadedScene& loaded, const std::string& config,
                              const TimeStepReport& step) {
  const Scene& scene = loaded.scene;
  const std::string source =
      where(loaded, config, "simulation.time_step") +
      (step.automatic ? fmt::format("the automatic time step {:g} s (time_step_fraction x the "
                                    "shortest contact duration)",
                                    step.time_step)
                      : fmt::format("simulation.time_step = {:g} s", step.time_step));
  if (scene.end_time > 0.0 && step.time_step > scene.end_time)
    throw ConfigError(
        fmt::format("{} is longer than simulation.end_time = {:g} s: the run would be one step; "
                    "allowed: a time step below the end time",
                    source, scene.end_time));
  constexpr double most_steps = 1e15;  // a million years at 30 M steps/s
  if (!(scene.end_time / step.time_step <= most_steps))
    throw ConfigError(
        fmt::format("{} would take {:.3g} steps to simulation.end_time = {:g} s; allowed: at most "
                    "{:g} steps",
                    source, scene.end_time / step.time_step, scene.end_time, most_steps));
  if (scene.screen && scene.screen->moves()) {
    constexpr double fewest_per_period = 20.0;
    const double frequency = highest_frequency(scene.screen->motion, scene.screen->rocking);
    const double per_period = 1.0 / (frequency * step.time_step);
    if (per_period < fewest_per_period)
      throw ConfigError(fmt::format(
          "{} resolves a period of the deck's vibration ({:g} Hz) by {:.3g} steps; allowed: at "
          "least {:g} (a smaller time step, or a stiffer contact with \"auto\")",
          source, frequency, per_period, fewest_per_period));
  }
}

// A scene larger than the machine's memory is refused before anything is allocated, naming the
// largest lattice (where most particles come from). Under MPI each rank holds its share.
void refuse_too_large(const LoadedScene& loaded, const std::string& config,
                      const TimeStepReport& step) {
  const Scene& scene = loaded.scene;
  const double memory =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  const double needed = estimate_scene(scene, step).memory_bytes / Communicator::world_size();
  if (!(memory > 0.0) || needed <= memory) return;
  auto spheres = [&](std::size_t k) {
    const auto& c = scene.lattices[k].counts;
    return static_cast<double>(c[0]) * c[1] * c[2];
  };
  std::size_t largest = 0;
  for (std::size_t k = 1; k < scene.lattices.size(); ++k)
    if (spheres(k) > spheres(largest)) largest = k;
  const std::string at = scene.lattices.empty()
                             ? config + ": "
                             : where(loaded, config, fmt::format("lattices.{}", largest));
  throw ConfigError(fmt::format(
      "{}the scene needs about {:.3g} GB per rank ({} particles at the start), more than this "
      "machine's {:.3g} GB; allowed: a scene that fits (fewer particles, or more ranks)",
      at, needed / 1e9, particle_count(scene), memory / 1e9));
}

}  // namespace

TimeStepReport checked_time_step(const LoadedScene& loaded, const std::string& config) {
  // what plan_time_step and require_stable refuse is located at the time step's key
  TimeStepReport step;
  try {
    step = plan_time_step(loaded.scene);
    require_stable(step);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(where(loaded, config, "simulation.time_step") + e.what());
  }
  refuse_meaningless_steps(loaded, config, step);
  refuse_too_large(loaded, config, step);
  return step;
}

bool build_simulation(PreparedScene& prepared, const std::string& config) {
  try {
    prepared.simulation = std::make_unique<Simulation>(prepared.loaded.scene);
    return true;
  } catch (const InitialOverlap& e) {
    // named by the entry's line in the config file
    if (Communicator::world_rank() == 0)
      std::fprintf(stderr, "screendem: %s%s\n", where(prepared.loaded, config, e.entry).c_str(),
                   e.what());
  } catch (const std::invalid_argument& e) {
    if (Communicator::world_rank() == 0)
      std::fprintf(stderr, "screendem: %s: %s\n", config.c_str(), e.what());
  }
  return false;
}

std::optional<PreparedScene> prepare_scene(const std::string& config,
                                           const std::vector<std::string>& overrides,
                                           std::optional<double> end_time, bool build) {
  PreparedScene prepared;
  try {
    prepared.loaded = load_scene(config, overrides);
    if (end_time) {
      if (!(*end_time >= 0.0 && std::isfinite(*end_time)))
        throw ConfigError(fmt::format("--end-time {}: must be a finite time >= 0 s", *end_time));
      prepared.loaded.scene.end_time = *end_time;
      prepared.loaded.effective.at_path("simulation")
          .as_table()
          ->insert_or_assign("end_time", *end_time);
    }
    prepared.time_step = checked_time_step(prepared.loaded, config);
  } catch (const ConfigError& e) {
    // every rank reads the same file and fails alike; one says so
    if (Communicator::world_rank() == 0) std::fprintf(stderr, "screendem: %s\n", e.what());
    return std::nullopt;
  } catch (const std::invalid_argument& e) {
    if (Communicator::world_rank() == 0)
      std::fprintf(stderr, "screendem: %s: %s\n", config.c_str(), e.what());
    return std::nullopt;
  }
  if (build && !build_simulation(prepared, config)) return std::nullopt;
  return prepared;
}

}  // namespace screendem
