#include "io/fit_input.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>

#include "io/config_error.hpp"
#include "io/csv_table.hpp"
#include "io/deck_products.hpp"
#include "io/results_output.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

double number_at(const toml::table& config, const fs::path& file, const std::string& key) {
  const auto node = config.at_path(key);
  if (const auto value = node.value<double>()) return *value;
  throw ConfigError(
      fmt::format("{}: no number '{}': `screendem fit` needs the config.toml of a "
                  "screen run",
                  file.string(), key));
}

toml::table read_config(const fs::path& file) {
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
  return config;
}

// One deck's openings and length from its table: "screen" for the top deck, "decks[k]" for a
// lower one (the same keys, README, Multi-deck screens).
void read_deck(const toml::table& config, const fs::path& file, const std::string& deck,
               ScreenClasses& screen) {
  auto number = [&](const std::string& key) { return number_at(config, file, deck + "." + key); };
  if (config.at_path(deck + ".mesh").value<std::string>() == "slotted") {
    // the slot's width against the side bar beside it, its length against the cross bar (either
    // way the slots run)
    screen.aperture = number("aperture");
    screen.slot_length = number("slot_length");
    screen.wire_diameter = number("side_bar");
    screen.slot_pitch = screen.slot_length + number("cross_bar");
  } else {
    screen.wire_diameter = number("wire_diameter");
    screen.aperture = config.at_path(deck + ".aperture").is_number()
                          ? number("aperture")
                          : number("pitch") - screen.wire_diameter;
  }
  if (const toml::array* panels = config.at_path(deck + ".panels").as_array()) {
    screen.deck_length = 0.0;  // a banana deck: its path length
    for (std::size_t k = 0; k < panels->size(); ++k)
      screen.deck_length += number(fmt::format("panels[{}].length", k));
  } else {
    screen.deck_length = number("length");
  }
}

std::vector<double> feed_fractions(const toml::table& config, const fs::path& file) {
  const toml::array* classes = config.at_path("feed.size_classes").as_array();
  if (!classes)
    throw ConfigError(fmt::format(
        "{}: no [[feed.size_classes]] or [feed.distribution]: `screendem fit` needs a fed "
        "screen run",
        file.string()));
  std::vector<double> fractions;
  for (const auto& c : *classes) {
    const auto* table = c.as_table();
    const auto fraction = table ? (*table)["mass_fraction"].value<double>() : std::nullopt;
    if (!fraction)
      throw ConfigError(
          fmt::format("{}: a [[feed.size_classes]] without a mass_fraction", file.string()));
    fractions.push_back(*fraction);
  }
  return fractions;
}

// A lower deck is fed what the deck above passed: its classes' shares of the mass it received.
std::vector<double> fed_fractions(const CsvTable& partition, std::size_t deck) {
  const auto& fed = partition.column("feed_kg");
  double total = 0.0;
  for (double m : fed) total += m;
  if (!(total > 0.0))
    throw ConfigError(fmt::format("{}: deck {} received nothing in its window: nothing to fit",
                                  partition.path.string(), deck + 1));
  std::vector<double> fractions;
  for (double m : fed) fractions.push_back(m / total);
  return fractions;
}

std::size_t decks_in(const toml::table& config) {
  const toml::array* lower = config["decks"].as_array();
  return 1 + (lower ? lower->size() : 0);
}

}  // namespace

fs::path fit_directory(const fs::path& directory, std::size_t deck) {
  return deck == 0 ? directory : directory / deck_results_folder(deck);
}

ScreeningData read_fit_input(const fs::path& directory, std::size_t deck) {
  ScreeningData data;
  const fs::path file = directory / "config.toml";
  const toml::table config = read_config(file);
  const std::size_t decks = decks_in(config);
  if (deck >= decks)
    throw ConfigError(
        fmt::format("{}: --deck {}: the run has {} deck{}; allowed: 1 (the top) to {}",
                    file.string(), deck + 1, decks, decks == 1 ? "" : "s", decks));
  read_deck(config, file, deck == 0 ? "screen" : fmt::format("decks[{}]", deck - 1), data.screen);
  // a distribution's bins are fed as the shares of the mass fed in the window (within one
  // particle of the distribution's), as a lower deck's classes are
  const bool distribution = config.at_path("feed.distribution").is_table();
  const std::vector<double> fed =
      distribution ? std::vector<double>{} : feed_fractions(config, file);
  const fs::path results = directory / deck_results_folder(deck);
  const CsvTable partition = read_csv_table(results / "partition.csv");
  const CsvTable residual = read_csv_table(results / "residual_mass_flow.csv");
  const auto& diameters = partition.column("diameter_m");
  const auto& numbers = partition.column("partition_number");
  if (!distribution && diameters.size() != fed.size())
    throw ConfigError(fmt::format("{}: {} size classes, but config.toml feeds {}",
                                  partition.path.string(), diameters.size(), fed.size()));
  data.screen.feed_fractions = deck == 0 && !distribution ? fed : fed_fractions(partition, deck);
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
