#include "study/accuracy_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/fit_input.hpp"
#include "study/study_results.hpp"

namespace screendem {
namespace {

// A run's results as named components: "partition 6mm", "retained 6mm 0.012", "d50", ...
using Components = std::map<std::string, double>;
// prefix of each metric's components, in the order of AccuracyMetric
const char* const component_prefix[] = {"partition ", "retained ", "d50", "transport ",
                                        "residence "};
constexpr bool relative_metric[] = {false, false, true, true, true};

double number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

Components components_of(const nlohmann::json& summary, const std::filesystem::path& dir) {
  Components c;
  c["d50"] = number(summary, "cut_size_d50_m");
  for (const auto& k : summary.value("size_classes", nlohmann::json::array())) {
    const std::string d = fmt::format("{:.9g}", k["diameter_m"].get<double>());
    c["partition " + d] = number(k, "partition_number");
    c["transport " + d] = number(k, "transport_velocity_m_s");
    c["residence underflow " + d] = number(k, "residence_underflow_s");
    c["residence overflow " + d] = number(k, "residence_overflow_s");
  }
  const ScreeningData data = read_fit_input(dir);
  for (std::size_t p = 0; p < data.retained.size(); ++p) {
    const ModelPoint& at = data.retained.points[p];
    c[fmt::format("retained {:.9g} {:.17g}", data.screen.diameters[at.size_class], at.x)] =
        data.retained.values[p];
  }
  return c;
}

struct Moments {
  double mean = NAN, variance = NAN;
  std::size_t n = 0;
};

Moments moments(const std::vector<double>& v) {
  Moments m;
  double sum = 0.0;
  for (double x : v)
    if (std::isfinite(x)) sum += x, ++m.n;
  if (m.n == 0) return m;
  m.mean = sum / static_cast<double>(m.n);
  if (m.n > 1) {
    double squares = 0.0;
    for (double x : v)
      if (std::isfinite(x)) squares += (x - m.mean) * (x - m.mean);
    m.variance = squares / static_cast<double>(m.n - 1);
  }
  return m;
}

// NaN-aware maximum: NaN only when every value is
double larger(double a, double b) {
  return std::isnan(a) || b > a ? b : a;
}

std::string cell(double error, double noise) {
  if (std::isnan(error)) return "-";
  return fmt::format("{:.2g}{}", error, error > 2.0 * noise ? "*" : "");
}

}  // namespace

const char* metric_name(AccuracyMetric metric) {
  static const char* const names[] = {"partition", "retained", "d50", "transport", "residence"};
  return names[static_cast<int>(metric)];
}

std::optional<AccuracyMetric> metric_of_name(const std::string& name) {
  for (AccuracyMetric m : all_accuracy_metrics)
    if (name == metric_name(m)) return m;
  return std::nullopt;
}

AccuracyReport evaluate_accuracy(const StudyPlan& plan, const std::vector<AccuracyCase>& cases,
                                 const NumericalSettings& configured) {
  if (plan.cases.size() != cases.size())
    throw std::invalid_argument(plan.file.string() + " is not this config's accuracy sweep");
  AccuracyReport report;
  // the steady runs' components of every case
  std::vector<std::map<std::string, std::vector<double>>> samples(cases.size());
  std::vector<std::vector<double>> wall(cases.size()), psps(cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c) {
    if (plan.cases[c].name != cases[c].name)
      throw std::invalid_argument(plan.file.string() + " is not this config's accuracy sweep");
    CaseAccuracy a;
    a.sweep_case = cases[c];
    a.configured = cases[c].settings.time_step_fraction == configured.time_step_fraction &&
                   cases[c].settings.stiffness_factor == 1.0 &&
                   cases[c].settings.skin == configured.skin;
    report.cases.push_back(a);
  }
  for (const StudyRun& run : study_runs(plan)) {
    CaseAccuracy& a = report.cases[run.case_index];
    ++a.runs;
    const std::optional<nlohmann::json> summary = read_summary(run.dir);
    if (!summary) continue;
    if (summary->value("status", "") != "done") {
      ++a.failed;
      continue;
    }
    ++a.done;
    wall[run.case_index].push_back(number(*summary, "wall_time_s"));
    psps[run.case_index].push_back(number(*summary, "particle_steps_per_second"));
    a.steps = number(*summary, "steps");
    a.time_step = number(*summary, "time_step_s");
    if (!summary->value("steady_state_reached", false)) continue;
    ++a.steady;
    for (const auto& [key, value] : components_of(*summary, run.dir))
      samples[run.case_index][key].push_back(value);
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    CaseAccuracy& a = report.cases[c];
    a.wall_seconds = moments(wall[c]).mean;
    a.particle_steps_per_second = moments(psps[c]).mean;
    for (std::size_t m = 0; m < all_accuracy_metrics.size(); ++m)
      for (const auto& [key, values] : samples[c]) {
        if (key.rfind(component_prefix[m], 0) != 0) continue;
        const auto ref = samples[0].find(key);
        if (ref == samples[0].end()) continue;
        const Moments mine = moments(values), theirs = moments(ref->second);
        if (mine.n == 0 || theirs.n == 0) continue;
        const double scale = relative_metric[m] ? std::abs(theirs.mean) : 1.0;
        if (!(scale > 0.0)) continue;
        a.error[m] = larger(a.error[m], std::abs(mine.mean - theirs.mean) / scale);
        const double noise =
            std::sqrt(mine.variance / double(mine.n) + theirs.variance / double(theirs.n)) / scale;
        a.noise[m] = larger(a.noise[m], noise);
      }
  }
  return report;
}

const CaseAccuracy* AccuracyReport::configured() const {
  for (const auto& c : cases)
    if (c.configured) return &c;
  return nullptr;
}

StudyTable AccuracyReport::table() const {
  StudyTable t;
  const CaseAccuracy* as_given = configured();
  for (const CaseAccuracy& c : cases) {
    t.add_row();
    t.set("case", c.sweep_case.name);
    t.set("configured", c.configured ? 1.0 : 0.0);
    t.set("time_step_fraction", c.sweep_case.settings.time_step_fraction);
    t.set("stiffness_factor", c.sweep_case.settings.stiffness_factor);
    t.set("skin_m", c.sweep_case.settings.skin);
    t.set("runs", double(c.runs));
    t.set("runs_done", double(c.done));
    t.set("runs_failed", double(c.failed));
    t.set("runs_steady", double(c.steady));
    t.set("time_step_s", c.time_step);
    t.set("steps", c.steps);
    t.set("wall_time_s", c.wall_seconds);
    t.set("particle_steps_per_second", c.particle_steps_per_second);
    t.set("speedup_vs_reference", reference().wall_seconds / c.wall_seconds);
    t.set("speedup_vs_configured", as_given ? as_given->wall_seconds / c.wall_seconds : NAN);
    double worst = NAN;
    for (std::size_t m = 0; m < all_accuracy_metrics.size(); ++m) {
      const std::string name = metric_name(all_accuracy_metrics[m]);
      t.set(name + "_error", c.error[m]);
      t.set(name + "_noise", c.noise[m]);
      t.set(name + "_significant", std::isnan(c.error[m]) || std::isnan(c.noise[m])
                                       ? NAN
                                       : double(c.error[m] > 2.0 * c.noise[m]));
      worst = larger(worst, c.error[m]);
    }
    t.set("max_error", worst);
  }
  return t;
}

std::string AccuracyReport::text() const {
  std::string s = fmt::format(
      "{:<22} {:>9} {:>6} {:>5} {:>9} {:>7}  {:>9} {:>9} {:>9} {:>9} {:>9}\n", "case", "dt (s)",
      "k x", "runs", "wall (s)", "x ref", "partition", "R(x)", "d50", "transport", "residence");
  for (const CaseAccuracy& c : cases) {
    s += fmt::format("{:<22} {:>9.3g} {:>6g} {:>5} {:>9.1f} {:>7.2f}", c.sweep_case.name,
                     c.time_step, c.sweep_case.settings.stiffness_factor,
                     fmt::format("{}/{}", c.steady, c.runs), c.wall_seconds,
                     reference().wall_seconds / c.wall_seconds);
    s += " ";
    for (std::size_t m = 0; m < all_accuracy_metrics.size(); ++m)
      s += fmt::format(" {:>9}", &c == &reference() ? "ref" : cell(c.error[m], c.noise[m]));
    s += c.configured ? "  (as configured)\n" : "\n";
  }
  s += "errors: partition numbers and R_i(x) max abs, d50, transport velocity and residence times "
       "max relative over the classes; * exceeds twice the replicates' noise; x ref: wall time of "
       "the reference over the case's; runs: steady of all\n";
  return s;
}

const CaseAccuracy* cheapest_within(const AccuracyReport& report, double budget,
                                    const std::vector<AccuracyMetric>& metrics) {
  const CaseAccuracy* best = nullptr;
  for (const CaseAccuracy& c : report.cases) {
    if (c.steady == 0 || c.steady < c.runs || std::isnan(c.wall_seconds)) continue;
    bool within = true;
    for (AccuracyMetric m : metrics) {
      // a result the reference does not have (no d50 where every class passes) is not compared
      if (std::isnan(report.reference().error[static_cast<int>(m)])) continue;
      within = within && c.error[static_cast<int>(m)] <= budget;
    }
    if (within && (!best || c.wall_seconds < best->wall_seconds)) best = &c;
  }
  return best;
}

}  // namespace screendem
