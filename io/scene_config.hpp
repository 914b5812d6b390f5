#pragma once
// Reads a scene from a TOML file plus --set overrides, strictly (DESIGN.md §4), into a Scene and
// the effective configuration (file, overrides and filled-in defaults) that is written to
// config.toml.

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace screendem {

struct LoadedScene {
  Scene scene;
  toml::table effective;
};

// Throws ConfigError with "file:line:column: message" on any bad input.
LoadedScene load_scene(const std::string& path, const std::vector<std::string>& overrides);
// The same from a parsed table (path: for messages about keys that have no source of their own).
LoadedScene read_scene(toml::table table, const std::string& path);
// toml::parse_file with its errors as ConfigError "file:line:column: what".
toml::table parse_config_file(const std::string& path);

// Sets the dotted key (an array element by its index: "particles.0.radius") to value, creating
// the tables on the way; what: said first in a message about a key that cannot be set.
void assign_value(toml::table& table, const std::string& key, toml::node&& value,
                  const std::string& what);

// The node at a dotted key (array elements by index: "particles.0.radius"), or null.
const toml::node* node_at(const toml::table& table, const std::string& key);

// Applies one "a.b.c=VALUE" (or "particles.0.radius=VALUE") to the table; VALUE is TOML, or a bare
// string.
void apply_override(toml::table& table, const std::string& assignment, const std::string& file);

}  // namespace screendem
