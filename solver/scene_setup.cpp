#include "scene_setup.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "io/config_error.hpp"
#include "partitioning/communicator.hpp"

namespace screendem {

namespace {

// "file:line:column" of a dotted key of the config file, or the file alone.
std::string where_in_config(const std::string& config, const std::string& key) {
  try {
    const toml::table raw = parse_config_file(config);
    if (const toml::node* node = key.empty() ? nullptr : node_at(raw, key))
      if (node->source().begin.line > 0)
        return fmt::format("{}:{}:{}", config, node->source().begin.line,
                           node->source().begin.column);
  } catch (const std::exception&) {
  }
  return config;
}

}  // namespace

std::optional<PreparedScene> prepare_scene(const std::string& config,
                                           const std::vector<std::string>& overrides,
                                           std::optional<double> end_time, bool build) {
  PreparedScene prepared;
  try {
    prepared.loaded = load_scene(config, overrides);
    if (end_time) {
      if (!(*end_time >= 0.0))
        throw ConfigError(fmt::format("--end-time {}: must be >= 0 s", *end_time));
      prepared.loaded.scene.end_time = *end_time;
      prepared.loaded.effective.at_path("simulation")
          .as_table()
          ->insert_or_assign("end_time", *end_time);
    }
    prepared.time_step = plan_time_step(prepared.loaded.scene);
    require_stable(prepared.time_step);
    if (build) prepared.simulation = std::make_unique<Simulation>(prepared.loaded.scene);
  } catch (const ConfigError& e) {
    // every rank reads the same file and fails alike; one says so
    if (Communicator::world_rank() == 0) std::fprintf(stderr, "screendem: %s\n", e.what());
    return std::nullopt;
  } catch (const InitialOverlap& e) {
    // named by the entry's line in the config file
    if (Communicator::world_rank() == 0)
      std::fprintf(stderr, "screendem: %s: %s\n", where_in_config(config, e.entry).c_str(),
                   e.what());
    return std::nullopt;
  } catch (const std::invalid_argument& e) {
    if (Communicator::world_rank() == 0)
      std::fprintf(stderr, "screendem: %s: %s\n", config.c_str(), e.what());
    return std::nullopt;
  }
  return prepared;
}

}  // namespace screendem
