#pragma once
// Loading a scene and building its simulation, with bad input turned into exit code 2.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/scene_config.hpp"
#include "simulation.hpp"

namespace screendem {

struct PreparedScene {
  LoadedScene loaded;
  TimeStepReport time_step;
  std::unique_ptr<Simulation> simulation;  // null for check, which does not build the particles
};

// Reads and validates; prints "screendem: message" to stderr and returns nothing on bad input.
std::optional<PreparedScene> prepare_scene(const std::string& config,
                                           const std::vector<std::string>& overrides,
                                           std::optional<double> end_time, bool build);

}  // namespace screendem
