#include "study/study_results.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "io/results_output.hpp"

namespace screendem {
namespace {

// the numbers of summary.json taken into the table, in this order
const char* const run_fields[] = {"steady_state_from_s",
                                  "cut_size_d50_m",
                                  "imperfection",
                                  "ecart_probable_m",
                                  "particles_final",
                                  "steps",
                                  "time_step_s",
                                  "sim_time_s",
                                  "wall_time_s",
                                  "particle_steps_per_second",
                                  "ranks",
                                  "mass_fed_kg",
                                  "mass_underflow_kg",
                                  "mass_overflow_kg",
                                  "mass_escaped_kg",
                                  "feed_backlog"};
const char* const class_fields[] = {"feed_kg",
                                    "underflow_kg",
                                    "overflow_kg",
                                    "partition_number",
                                    "partition_spread",
                                    "retained_at_end",
                                    "retained_at_end_spread",
                                    "transport_velocity_m_s",
                                    "transport_velocity_spread_m_s",
                                    "length_over_residence_m_s",
                                    "residence_time_s",
                                    "residence_underflow_s",
                                    "residence_underflow_spread_s",
                                    "residence_overflow_s",
                                    "residence_overflow_spread_s"};

double number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nan("");  // null: NaN in summary.json
  return it->get<double>();
}

}  // namespace

std::optional<nlohmann::json> read_summary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

StudyTable run_table(const StudyPlan& plan, const std::vector<RunRecord>& records) {
  StudyTable t;
  for (const char* c : {"case", "seed", "status"}) t.declare(c, true);
  for (const auto& k : plan.varied_keys) t.declare(k, true);
  t.declare("steady_state_reached", false);
  for (const char* f : run_fields) t.declare(f, false);
  // the size classes of every run, by diameter (cases may feed different classes)
  std::map<double, std::string> classes;
  for (const auto& r : records)
    if (r.summary && r.summary->contains("size_classes"))
      for (const auto& c : (*r.summary)["size_classes"])
        classes.emplace(c["diameter_m"].get<double>(), class_label(c["diameter_m"].get<double>()));
  for (const auto& [d, label] : classes)
    for (const char* f : class_fields) t.declare(std::string(f) + "_" + label, false);
  for (const auto& r : records) {
    t.add_row();
    t.set("case", r.case_name);
    t.set("seed", r.seed);
    t.set("status", r.message.empty() ? r.status : r.status + ": " + r.message);
    for (std::size_t k = 0; k < plan.varied_keys.size(); ++k)
      t.set(plan.varied_keys[k], r.values[k]);
    if (!r.summary) continue;
    const nlohmann::json& s = *r.summary;
    t.set("steady_state_reached", r.steady() ? 1.0 : 0.0);
    for (const char* f : run_fields) t.set(f, number(s, f));
    if (s.contains("size_classes"))
      for (const auto& c : s["size_classes"]) {
        const std::string label = class_label(c["diameter_m"].get<double>());
        for (const char* f : class_fields) t.set(std::string(f) + "_" + label, number(c, f));
      }
  }
  return t;
}

StudyTable case_table(const StudyPlan& plan, const std::vector<RunRecord>& records,
                      const StudyTable& runs) {
  StudyTable t;
  t.declare("case", true);
  for (const auto& k : plan.varied_keys) t.declare(k, true);
  for (const char* c : {"runs", "runs_done", "runs_steady"}) t.declare(c, false);
  const std::size_t case_column = runs.find("case");
  for (std::size_t c = 0; c < plan.cases.size(); ++c) {
    const std::string& name = plan.cases[c].name;
    std::vector<std::size_t> rows, steady_rows;
    double done = 0;
    for (std::size_t r = 0; r < records.size(); ++r) {
      if (runs.text(case_column, r) != name) continue;
      rows.push_back(r);
      done += records[r].status == "done";
      if (records[r].steady()) steady_rows.push_back(r);
    }
    t.add_row();
    t.set("case", name);
    if (!rows.empty())
      for (std::size_t k = 0; k < plan.varied_keys.size(); ++k)
        t.set(plan.varied_keys[k], records[rows.front()].values[k]);
    t.set("runs", static_cast<double>(rows.size()));
    t.set("runs_done", done);
    t.set("runs_steady", static_cast<double>(steady_rows.size()));
    // a run that did not reach steady state is left out of the means (and counted above)
    for (std::size_t col = 0; col < runs.names().size(); ++col) {
      if (runs.is_text(col) || runs.names()[col] == "steady_state_reached") continue;
      double sum = 0.0, squares = 0.0;
      std::size_t n = 0;
      for (std::size_t r : steady_rows)
        if (const double v = runs.number(col, r); !std::isnan(v)) {
          sum += v;
          ++n;
        }
      const double mean = n ? sum / static_cast<double>(n) : std::nan("");
      for (std::size_t r : steady_rows)
        if (const double v = runs.number(col, r); !std::isnan(v))
          squares += (v - mean) * (v - mean);
      t.set(runs.names()[col] + "_mean", mean);
      t.set(runs.names()[col] + "_spread",
            n > 1 ? std::sqrt(squares / static_cast<double>(n - 1)) : std::nan(""));
    }
  }
  return t;
}

}  // namespace screendem
