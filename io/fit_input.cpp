#include "io/fit_input.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>

#include "io/config_error.hpp"
#include "io/csv_table.hpp"
#include "io/results_output.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

double number_at(const toml::table& config, const fs::path& file, const char* key) {
  const auto node = config.at_path(key);
  if (const auto value = node.value<double>()) return *value;
  throw ConfigError(
      fmt::format("{}: no number '{}': `screendem fit` needs the config.toml of a "
                  "screen run",
                  file.string(), key));
}

void read_config(const fs::path& file, ScreenClasses& screen) {
  if (!fs::is_regular_file(file))
    throw ConfigError(
        fmt::format("{}: no such file: `screendem fit` needs the config.toml the run "
                    "wrote beside its results",
                    file.string()));
  toml::table config;
  try {
    config = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", file.string(), e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  if (!config["screen"].is_table())
    throw ConfigError(
        fmt::format("{}: no [screen]: `screendem fit` needs a screen run", file.string()));
  if (config.at_path("screen.mesh").value<std::string>() == "slotted") {
    // the slot's width against the side bar beside it, its length against the cross bar (either
    // way the slots run)
    screen.aperture = number_at(config, file, "screen.aperture");
    screen.slot_length = number_at(config, file, "screen.slot_length");
    screen.wire_diameter = number_at(config, file, "screen.side_bar");
    screen.slot_pitch = screen.slot_length + number_at(config, file, "screen.cross_bar");
  } else {
    screen.wire_diameter = number_at(config, file, "screen.wire_diameter");
    screen.aperture = config.at_path("screen.aperture").is_number()
                          ? number_at(config, file, "screen.aperture")
                          : number_at(config, file, "screen.pitch") - screen.wire_diameter;
  }
  if (const toml::array* panels = config.at_path("screen.panels").as_array()) {
    screen.deck_length = 0.0;  // a banana deck: its path length
    for (std::size_t k = 0; k < panels->size(); ++k)
      screen.deck_length +=
          number_at(config, file, fmt::format("screen.panels[{}].length", k).c_str());
  } else {
    screen.deck_length = number_at(config, file, "screen.length");
  }
  const toml::array* classes = config.at_path("feed.size_classes").as_array();
  if (!classes)
    throw ConfigError(
        fmt::format("{}: no [[feed.size_classes]]: `screendem fit` needs a fed "
                    "screen run",
                    file.string()));
  for (const auto& c : *classes) {
    const auto* table = c.as_table();
    const auto fraction = table ? (*table)["mass_fraction"].value<double>() : std::nullopt;
    if (!fraction)
      throw ConfigError(
          fmt::format("{}: a [[feed.size_classes]] without a mass_fraction", file.string()));
    screen.feed_fractions.push_back(*fraction);
  }
}

}  // namespace

ScreeningData read_fit_input(const fs::path& directory) {
  ScreeningData data;
  read_config(directory / "config.toml", data.screen);
  const CsvTable partition = read_csv_table(directory / "results" / "partition.csv");
  const CsvTable residual = read_csv_table(directory / "results" / "residual_mass_flow.csv");
  const auto& diameters = partition.column("diameter_m");
  const auto& numbers = partition.column("partition_number");
  if (diameters.size() != data.screen.feed_fractions.size())
    throw ConfigError(fmt::format("{}: {} size classes, but config.toml feeds {}",
                                  partition.path.string(), diameters.size(),
                                  data.screen.feed_fractions.size()));
  data.screen.diameters = diameters;
  const auto& x = residual.column("x_m");
  for (std::size_t c = 0; c < diameters.size(); ++c) {
    const int size_class = static_cast<int>(c);
    if (std::isfinite(numbers[c])) {
      data.partition.points.push_back({size_class, diameters[c]});
      data.partition.values.push_back(numbers[c]);
    }
    const auto& retained = residual.column("retained_" + class_label(diameters[c]));
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k] > 0.0 && std::isfinite(retained[k])) {
        data.retained.points.push_back({size_class, x[k]});
        data.retained.values.push_back(retained[k]);
      }
  }
  return data;
}

}  // namespace screendem
