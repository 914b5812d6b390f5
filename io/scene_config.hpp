#pragma once
// Reads a scene from a TOML file plus --set overrides, strictly (DESIGN.md §4), into a Scene and
// the effective configuration (file, overrides and filled-in defaults) that is written to
// config.toml.

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace screendem {

struct LoadedScene {
  Scene scene;
  toml::table effective;
};

// Throws ConfigError with "file:line:column: message" on any bad input.
LoadedScene load_scene(const std::string& path, const std::vector<std::string>& overrides);

// Applies one "a.b.c=VALUE" (or "particles.0.radius=VALUE") to the table; VALUE is TOML, or a bare
// string.
void apply_override(toml::table& table, const std::string& assignment, const std::string& file);

}  // namespace screendem
