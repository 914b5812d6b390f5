#pragma once
// checkpoint.h5: a CheckpointState in HDF5, written to a temporary name, flushed and renamed (a
// kill at any moment leaves the previous checkpoint valid), and read back with every check a
// restart needs: a foreign checkpoint (another deck, other contact parameters, ...) is refused
// naming the keys that differ; a truncated or corrupt file is refused too.

#include <toml++/toml.h>

#include <filesystem>
#include <string>

#include "solver/checkpoint_state.hpp"

namespace screendem {

// What of the effective configuration a restart must share: all of it but simulation.end_time and
// the [output] table, as TOML text.
std::string restart_relevant_config(const toml::table& effective);

void write_checkpoint(const std::filesystem::path& path, const CheckpointState& state);

// Throws std::runtime_error with a message for the user: unreadable, corrupt, or from another
// configuration than `config` (restart_relevant_config of the run), naming what differs.
CheckpointState read_checkpoint(const std::filesystem::path& path, const std::string& config);

}  // namespace screendem
