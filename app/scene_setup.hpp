#pragma once
// Loading a scene and building its simulation, with bad input turned into exit code 2.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/scene_config.hpp"
#include "io/toml_reader.hpp"
#include "solver/simulation.hpp"

namespace screendem {

struct PreparedScene {
  LoadedScene loaded;
  TimeStepReport time_step;
  std::unique_ptr<Simulation> simulation;  // null for check, which does not build the particles
};

// The checks of a read scene that need its time step, before anything is built: the time step
// stable, meaningful (at most 1e15 steps, shorter than the run, at least 20 per period of the
// deck's vibration), and the scene within the machine's memory. Throws ConfigError naming the
// key's file:line:column. `run`, `check` and `study` call it.
TimeStepReport checked_time_step(const LoadedScene& loaded, const std::string& config);

// Places the scene's particles as `run` does; false (said on stderr) on bad input found there,
// such as particles that overlap at the start.
bool build_simulation(PreparedScene& prepared, const std::string& config);

// Reads and validates; prints "screendem: message" to stderr and returns nothing on bad input.
std::optional<PreparedScene> prepare_scene(const std::string& config,
                                           const std::vector<std::string>& overrides,
                                           std::optional<double> end_time, bool build);

}  // namespace screendem
