// `screendem fit RESULTS_DIR [--json] [--deck-length L] [--fit-length X]` (DESIGN.md §4): the
// process models fitted to a finished run, the table, fit.json and fit/*.csv.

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
  try {
    const ScreeningData data = read_fit_input(options.results_dir);
    const ScreeningFit fit = fit_screening(data, options.fit_length, options.deck_length);
    write_fit_files(options.results_dir, data, fit);
    if (options.json)
      std::printf("%s\n", fit_json(data, fit).dump(2).c_str());
    else
      std::printf("%s", fit_table(options.results_dir, data, fit).c_str());
    return 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "screendem fit: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "screendem fit: %s: %s\n", options.results_dir.c_str(), e.what());
  }
  return 2;
}

void fit_after_run(const std::string& out, bool quiet) {
  try {
    const ScreeningData data = read_fit_input(out);
    const ScreeningFit fit = fit_screening(data, std::nullopt, std::nullopt);
    write_fit_files(out, data, fit);
    auto first = [](const std::vector<ModelFit>& fits, const std::vector<std::size_t>& order) {
      return order.empty() || !fits[order.front()].fitted ? std::string("none")
                                                          : fits[order.front()].key;
    };
    if (!quiet)
      std::fprintf(stderr,
                   "screendem: process models fitted (%s/fit.json): best by AICc %s (spatial), %s "
                   "(separation); `screendem fit %s` prints the table\n",
                   out.c_str(), first(fit.spatial, fit.spatial_by_aicc).c_str(),
                   first(fit.separation, fit.separation_by_aicc).c_str(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem: analysis.fit: nothing fitted: %s\n", e.what());
  }
}

}  // namespace screendem
