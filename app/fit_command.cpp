// `screendem fit RESULTS_DIR [--json] [--deck-length L] [--fit-length X] [--deck K]` (DESIGN.md
// §4): the process models fitted to one deck of a finished run, the table, fit.json and fit/*.csv.

#include <fmt/format.h>

#include <cstdio>

#include "analysis/screening_fit.hpp"
#include "app/commands.hpp"
#include "io/config_error.hpp"
#include "io/fit_input.hpp"
#include "io/fit_report.hpp"

namespace screendem {

int fit_command(const FitOptions& options) {
  for (const auto& [name, value] : {std::pair{"--deck-length", options.deck_length},
                                    std::pair{"--fit-length", options.fit_length}})
    if (value && !(*value > 0.0)) {
      std::fprintf(stderr, "screendem fit: %s = %g: a length in m > 0 is needed\n", name, *value);
      return 2;
    }
  if (options.deck < 1) {
    std::fprintf(stderr, "screendem fit: --deck %d: a deck number from 1 (the top) is needed\n",
                 options.deck);
    return 2;
  }
  try {
    const auto deck = static_cast<std::size_t>(options.deck - 1);
    const ScreeningData data = read_fit_input(options.results_dir, deck);
    const ScreeningFit fit = fit_screening(data, options.fit_length, options.deck_length);
    const auto directory = fit_directory(options.results_dir, deck);
    write_fit_files(directory, data, fit);
    if (options.json)
      std::printf("%s\n", fit_json(data, fit).dump(2).c_str());
    else
      std::printf("%s", fit_table(directory, data, fit).c_str());
    return 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "screendem fit: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "screendem fit: %s: %s\n", options.results_dir.c_str(), e.what());
  }
  return 2;
}

void fit_after_run(const std::string& out, bool quiet, std::size_t decks) {
  for (std::size_t deck = 0; deck < decks; ++deck) {
    const std::string which = decks == 1 ? "" : fmt::format(" (deck {})", deck + 1);
    const std::string option = deck == 0 ? "" : fmt::format(" --deck {}", deck + 1);
    try {
      const ScreeningData data = read_fit_input(out, deck);
      const ScreeningFit fit = fit_screening(data, std::nullopt, std::nullopt);
      const auto directory = fit_directory(out, deck);
      write_fit_files(directory, data, fit);
      auto first = [](const std::vector<ModelFit>& fits, const std::vector<std::size_t>& order) {
        return order.empty() || !fits[order.front()].fitted ? std::string("none")
                                                            : fits[order.front()].key;
      };
      if (!quiet)
        std::fprintf(
            stderr,
            "screendem: process models fitted%s (%s/fit.json): best by AICc %s "
            "(spatial), %s (separation); `screendem fit %s%s` prints the table\n",
            which.c_str(), directory.c_str(), first(fit.spatial, fit.spatial_by_aicc).c_str(),
            first(fit.separation, fit.separation_by_aicc).c_str(), out.c_str(), option.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "screendem: analysis.fit%s: nothing fitted: %s\n", which.c_str(),
                   e.what());
    }
  }
}

}  // namespace screendem
