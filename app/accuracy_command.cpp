// `screendem accuracy CONFIG` and `screendem tune CONFIG --budget E`: run time against error. The
// accuracy sweep (study/accuracy_sweep.hpp) is a study of the config's numerical settings run by
// `screendem study`; its cases' errors against the reference run (study/accuracy_table.hpp) go
// into accuracy.csv, and tune writes the cheapest config within an error budget.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/config_error.hpp"
#include "io/scene_config.hpp"
#include "solver/scene_facts.hpp"
#include "solver/simulation.hpp"
#include "study/accuracy_table.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

const char* const study_file_name = "accuracy_study.toml";
const char* const sweep_file_name = "accuracy_sweep.json";

// What the sweep needs of the config; throws ConfigError on a bad config.
SweepBasis sweep_basis(const std::string& config, const std::vector<std::string>& overrides,
                       const char* command) {
  const LoadedScene loaded = load_scene(config, overrides);
  const Scene& scene = loaded.scene;
  if (!scene.screen)
    throw ConfigError(
        fmt::format("{}: screendem {} compares a screen's results; this config has "
                    "no [screen]",
                    config, command));
  const TimeStepReport step = plan_time_step(scene);
  SweepBasis basis;
  basis.config = config;
  basis.time_step_fraction =
      step.automatic ? scene.time_step_fraction : step.time_step / step.shortest_contact_duration;
  basis.normal_stiffness = scene.particle_law.hertz() ? 0.0 : scene.particle_law.normal_stiffness;
  if (uses_hertz(scene))
    for (const Material& m : scene.materials) basis.youngs_moduli.push_back(m.youngs_modulus);
  const toml::table raw = parse_config_file(config);
  if (node_at(raw, "contact.wall.normal_stiffness"))
    basis.wall_stiffness = scene.wall_law.normal_stiffness;
  if (const toml::node* list = node_at(raw, "interactions"); list && list->is_array())
    for (std::size_t k = 0; k < list->as_array()->size(); ++k) {
      const toml::node* stiffness =
          node_at(raw, fmt::format("interactions.{}.normal_stiffness", k));
      basis.interaction_stiffness.push_back(stiffness ? stiffness->value<double>() : std::nullopt);
    }
  basis.skin = neighbour_skin(scene);
  basis.overrides = overrides;
  return basis;
}

fs::path sweep_folder(const std::string& config, const std::optional<std::string>& out) {
  return out ? fs::path(*out)
             : fs::path("output") / (fs::path(config).stem().string() + "_accuracy");
}

NumericalSettings configured_settings(const SweepBasis& basis) {
  return {basis.time_step_fraction, 1.0, basis.skin};
}

std::vector<AccuracyMetric> metrics_of(const std::vector<std::string>& names) {
  std::vector<AccuracyMetric> metrics;
  for (const auto& n : names) {
    const auto m = metric_of_name(n);
    if (!m)
      throw ConfigError(
          fmt::format("--metrics: '{}' is not a result the sweep compares; allowed: "
                      "partition, retained, d50, transport, residence",
                      n));
    metrics.push_back(*m);
  }
  if (metrics.empty()) metrics.assign(all_accuracy_metrics.begin(), all_accuracy_metrics.end());
  return metrics;
}

// "partition 0.011 (noise 0.004), ..." for the chosen metrics
std::string errors_text(const CaseAccuracy& c, const std::vector<AccuracyMetric>& metrics) {
  std::string s;
  for (AccuracyMetric m : metrics) {
    const int k = static_cast<int>(m);
    if (std::isnan(c.error[k])) continue;
    s += fmt::format("{}{} {:.2g} (noise {:.2g})", s.empty() ? "" : ", ", metric_name(m),
                     c.error[k], c.noise[k]);
  }
  return s;
}

// "3.2x less wall time than" or "1.5x more wall time than"
std::string saving(double theirs, double mine) {
  return theirs >= mine ? fmt::format("{:.2f}x less wall time than", theirs / mine)
                        : fmt::format("{:.2f}x more wall time than", mine / theirs);
}

// Says which case is the cheapest within the budget and what it saves; false when none is.
bool report_choice(const AccuracyReport& report, double budget,
                   const std::vector<AccuracyMetric>& metrics, const CaseAccuracy*& chosen) {
  chosen = cheapest_within(report, budget, metrics);
  if (!chosen) {
    std::printf("no case of the sweep keeps every error within %g\n", budget);
    return false;
  }
  const CaseAccuracy* as_given = report.configured();
  std::printf("cheapest within %g: %s (dt = %.4g s, k_n x %g, skin %.3g m): %s\n", budget,
              chosen->sweep_case.name.c_str(), chosen->time_step,
              chosen->sweep_case.settings.stiffness_factor, chosen->sweep_case.settings.skin,
              errors_text(*chosen, metrics).c_str());
  std::printf("  wall time %.1f s: %s the reference settings (T_c/%g)%s\n", chosen->wall_seconds,
              saving(report.reference().wall_seconds, chosen->wall_seconds).c_str(),
              1.0 / reference_time_step_fraction,
              as_given ? (", " + saving(as_given->wall_seconds, chosen->wall_seconds) +
                          " the config as given")
                             .c_str()
                       : "");
  for (AccuracyMetric m : metrics)
    if (const double noise = chosen->noise[static_cast<int>(m)]; noise > budget)
      std::printf(
          "  the replicates' noise in %s (%.2g) exceeds the budget: the sweep cannot "
          "resolve errors this small there (longer runs or more replicates can)\n",
          metric_name(m), noise);
  std::size_t runs = 0, finished = 0;
  for (const auto& c : report.cases) runs += c.runs, finished += c.done + c.failed;
  if (finished < runs)
    std::printf("  (%zu of %zu runs of the sweep finished so far: the choice may change)\n",
                finished, runs);
  return true;
}

AccuracyReport read_report(const fs::path& folder, const std::vector<AccuracyCase>& cases,
                           const SweepBasis& basis) {
  const StudyPlan plan = read_study(folder / study_file_name, folder.string());
  return evaluate_accuracy(plan, cases, configured_settings(basis));
}

}  // namespace

int accuracy_command(const AccuracyOptions& options) {
  if (options.replicates < 1 || options.replicates > 1000 ||
      (options.budget && !(*options.budget > 0.0)) ||
      (options.end_time && !(*options.end_time > 0.0 && std::isfinite(*options.end_time)))) {
    std::fprintf(stderr,
                 "screendem accuracy: --replicates must be 1..1000, --budget > 0 and --end-time a "
                 "finite time > 0 s\n");
    return 2;
  }
  SweepBasis basis;
  try {
    basis = sweep_basis(options.config, options.overrides, "accuracy");
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "screendem accuracy: %s\n", e.what());
    return 2;
  }
  basis.end_time = options.end_time;
  basis.replicates = options.replicates;
  const fs::path folder = sweep_folder(options.config, options.out);
  const std::vector<AccuracyCase> cases = accuracy_cases(basis);
  try {
    fs::create_directories(folder);
    const toml::table study =
        accuracy_study(basis, cases, fs::path(options.config).stem().string() + "_accuracy");
    write_atomically(folder / study_file_name, [&](std::ostream& s) { s << study << "\n"; });
    write_atomically(folder / sweep_file_name,
                     [&](std::ostream& s) { s << sweep_json(basis, cases).dump(2) << "\n"; });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem accuracy: cannot write to %s: %s\n", folder.c_str(), e.what());
    return 2;
  }

  StudyOptions study;
  study.study = (folder / study_file_name).string();
  study.runs = options.runs;
  study.print_benchmark = false;  // the accuracy table is this command's answer
  const int code = study_command(study);
  if (options.runs.dry_run || !options.runs.slurm.empty() || code == 2 || code == 130) return code;

  try {
    const AccuracyReport report = read_report(folder, cases, basis);
    report.table().write_csv(folder / "accuracy.csv");
    std::printf("\naccuracy of %s against its reference (dt = T_c/%g):\n%s", options.config.c_str(),
                1.0 / reference_time_step_fraction, report.text().c_str());
    std::printf("table: %s; Pareto plot: scripts/plot_accuracy %s\n",
                (folder / "accuracy.csv").c_str(), folder.c_str());
    if (options.budget) {
      const CaseAccuracy* chosen = nullptr;
      report_choice(report, *options.budget, metrics_of({}), chosen);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem accuracy: %s\n", e.what());
    return 1;
  }
  return code;
}

int tune_command(const TuneOptions& options) {
  if (!(options.budget > 0.0)) {
    std::fprintf(stderr, "screendem tune: --budget must be > 0 (e.g. 0.02)\n");
    return 2;
  }
  const fs::path folder = sweep_folder(options.config, options.from);
  std::vector<AccuracyMetric> metrics;
  try {
    metrics = metrics_of(options.metrics);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "screendem tune: %s\n", e.what());
    return 2;
  }
  std::ifstream sweep_file(folder / sweep_file_name);
  if (!sweep_file || !fs::exists(folder / study_file_name)) {
    std::fprintf(stderr,
                 "screendem tune: %s holds no accuracy sweep; run screendem accuracy %s first "
                 "(or name its folder with --from)\n",
                 folder.c_str(), options.config.c_str());
    return 2;
  }
  SweepBasis swept, as_given;
  std::vector<AccuracyCase> cases;
  AccuracyReport report;
  try {
    read_sweep_json(nlohmann::json::parse(sweep_file), swept, cases);
    // the config now, with the sweep's overrides, must be the one swept
    if (!same_settings(sweep_basis(options.config, swept.overrides, "tune"), swept))
      throw std::invalid_argument(
          fmt::format("the time step, stiffness or skin of {} changed since the sweep; run "
                      "screendem accuracy again",
                      options.config));
    as_given = sweep_basis(options.config, {}, "tune");
    report = read_report(folder, cases, swept);
  } catch (const std::exception& e) {
    // ConfigError names the config's line; the rest the sweep's folder
    std::fprintf(stderr, "screendem tune: %s: %s\n", folder.c_str(), e.what());
    return 2;
  }
  if (report.reference().steady == 0) {
    std::fprintf(stderr,
                 "screendem tune: the sweep's reference runs have not finished steady in %s\n",
                 folder.c_str());
    return 4;
  }
  const CaseAccuracy* chosen = nullptr;
  if (!report_choice(report, options.budget, metrics, chosen)) return 4;

  const fs::path written = options.write ? fs::path(*options.write) : folder / "tuned.toml";
  try {
    toml::table config = parse_config_file(options.config);
    apply_settings(config, as_given, chosen->sweep_case.settings);
    std::ostringstream text;
    text << fmt::format(
                "# {} with the numerical settings of case {} of the accuracy sweep in {}: every "
                "error within {} ({}); written by screendem tune\n",
                options.config, chosen->sweep_case.name, folder.string(), options.budget,
                errors_text(*chosen, metrics))
         << config << "\n";
    read_scene(toml::parse(text.str(), written.string()), written.string());  // it runs
    write_atomically(written, [&](std::ostream& s) { s << text.str(); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem tune: writing %s failed: %s\n", written.c_str(), e.what());
    return 1;
  }
  std::printf("wrote %s\n", written.c_str());
  return 0;
}

}  // namespace screendem
