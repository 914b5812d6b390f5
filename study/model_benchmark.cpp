#include "study/model_benchmark.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "io/config_error.hpp"
#include "io/fit_input.hpp"
#include "io/fit_report.hpp"

namespace screendem {
namespace {

struct Score {
  std::size_t record;
  std::string family, key;
  bool fitted = false;
  double rmse = NAN, aicc = NAN, max_abs_error = NAN, scale_up_error = NAN;
  double rank_rmse = NAN, rank_aicc = NAN;
  bool best_aicc = false, best_rmse = false;
};

void add_family(std::size_t record, const char* family, const std::vector<ModelFit>& fits,
                const std::vector<std::size_t>& by_rmse, const std::vector<std::size_t>& by_aicc,
                std::vector<Score>& out) {
  const std::size_t first = out.size();
  for (const auto& f : fits) {
    Score s{record, family, f.key};
    s.fitted = f.fitted;
    if (f.fitted) {
      s.rmse = f.rmse;
      s.aicc = f.aicc;
      s.max_abs_error = f.max_abs_error;
    }
    out.push_back(s);
  }
  // the rankings put the models without the metric last: those get no rank
  for (std::size_t r = 0; r < by_rmse.size(); ++r)
    if (!std::isnan(out[first + by_rmse[r]].rmse))
      out[first + by_rmse[r]].rank_rmse = double(r + 1);
  for (std::size_t r = 0; r < by_aicc.size(); ++r)
    if (!std::isnan(out[first + by_aicc[r]].aicc))
      out[first + by_aicc[r]].rank_aicc = double(r + 1);
  for (std::size_t k = first; k < out.size(); ++k) {
    out[k].best_rmse = out[k].rank_rmse == 1.0;
    out[k].best_aicc = out[k].rank_aicc == 1.0;
  }
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double worst(const std::vector<double>& v) {
  double w = NAN;
  for (double x : v)
    if (!std::isnan(x) && !(x <= w)) w = x;
  return w;
}

// The summary columns of a group of scores of one model.
void summarise(StudyTable& t, const std::vector<const Score*>& group) {
  std::vector<double> rmse, scale_up;
  double best_aicc = 0, best_rmse = 0, fitted = 0;
  for (const Score* s : group) {
    rmse.push_back(s->rmse);
    scale_up.push_back(s->scale_up_error);
    best_aicc += s->best_aicc;
    best_rmse += s->best_rmse;
    fitted += s->fitted;
  }
  t.set("runs", static_cast<double>(group.size()));
  t.set("fitted", fitted);
  t.set("median_rmse", median(rmse));
  t.set("worst_rmse", worst(rmse));
  t.set("best_by_aicc", best_aicc);
  t.set("best_by_rmse", best_rmse);
  t.set("median_scale_up_error", median(scale_up));
  t.set("worst_scale_up_error", worst(scale_up));
}

std::string cell(double v, const char* format = "{:.4f}") {
  return std::isnan(v) ? std::string("-") : fmt::format(fmt::runtime(format), v);
}

nlohmann::json table_json(const StudyTable& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    nlohmann::json row;
    for (std::size_t c = 0; c < t.names().size(); ++c) {
      if (t.is_text(c))
        row[t.names()[c]] = t.text(c, r);
      else if (std::isnan(t.number(c, r)))
        row[t.names()[c]] = nullptr;
      else
        row[t.names()[c]] = t.number(c, r);
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

nlohmann::json ModelBenchmark::json() const {
  return {{"summary", table_json(summary)},
          {"by_parameter", table_json(by_parameter)},
          {"scores", table_json(scores)},
          {"notes", notes}};
}

ModelBenchmark benchmark_models(const StudyPlan& plan, const std::vector<RunRecord>& records,
                                std::optional<double> fit_length) {
  ModelBenchmark b;
  std::vector<Score> scores;
  for (std::size_t r = 0; r < records.size(); ++r) {
    const RunRecord& record = records[r];
    if (record.status != "done") continue;
    try {
      const ScreeningData data = read_fit_input(record.run->dir);
      const ScreeningFit fit = fit_screening(data, std::nullopt, std::nullopt);
      write_fit_files(record.run->dir, data, fit);
      const std::size_t first = scores.size();
      add_family(r, "spatial", fit.spatial, fit.spatial_by_rmse, fit.spatial_by_aicc, scores);
      add_family(r, "separation", fit.separation, fit.separation_by_rmse, fit.separation_by_aicc,
                 scores);
      // scale-up: fitted on the first part of the deck, R_i(L) predicted at its end
      const double L = data.screen.deck_length;
      const ScreeningFit part = fit_screening(data, fit_length.value_or(0.5 * L), L);
      for (const auto& m : part.prediction->models)
        for (std::size_t k = first; k < scores.size(); ++k) {
          if (scores[k].key != m.key || scores[k].family != "spatial") continue;
          double error = NAN;
          for (std::size_t c = 0; c < m.retained.size(); ++c) {
            const double d = std::fabs(m.retained[c] - part.prediction->simulated[c]);
            if (!std::isnan(d) && !(d <= error)) error = d;
          }
          scores[k].scale_up_error = error;
        }
    } catch (const std::exception& e) {
      b.notes.push_back(fmt::format("{}: not fitted: {}", record.run->label, e.what()));
    }
  }
  for (const auto& r : records)
    if (r.status == "done" && !r.steady())
      b.notes.push_back(fmt::format(
          "{}: did not reach steady state: in benchmark.csv (steady = 0), left out of the summary",
          r.run->label));

  for (const char* c : {"case", "seed", "steady", "family", "model"})
    b.scores.declare(c, std::string(c) != "steady");
  for (const auto& k : plan.varied_keys) b.scores.declare(k, true);
  for (const Score& s : scores) {
    const RunRecord& r = records[s.record];
    b.scores.add_row();
    b.scores.set("case", r.case_name);
    b.scores.set("seed", r.seed);
    b.scores.set("steady", r.steady() ? 1.0 : 0.0);
    b.scores.set("family", s.family);
    b.scores.set("model", s.key);
    for (std::size_t k = 0; k < plan.varied_keys.size(); ++k)
      b.scores.set(plan.varied_keys[k], r.values[k]);
    b.scores.set("fitted", s.fitted ? 1.0 : 0.0);
    b.scores.set("rmse", s.rmse);
    b.scores.set("aicc", s.aicc);
    b.scores.set("max_abs_error", s.max_abs_error);
    b.scores.set("rank_by_rmse", s.rank_rmse);
    b.scores.set("rank_by_aicc", s.rank_aicc);
    b.scores.set("scale_up_error", s.scale_up_error);
  }

  // the models in the order of the fits; the summary over the steady runs only
  std::vector<std::pair<std::string, std::string>> models;
  for (const Score& s : scores)
    if (std::find(models.begin(), models.end(), std::pair{s.family, s.key}) == models.end())
      models.emplace_back(s.family, s.key);
  auto group_of = [&](const std::pair<std::string, std::string>& model, auto&& keep) {
    std::vector<const Score*> group;
    for (const Score& s : scores)
      if (s.family == model.first && s.key == model.second && records[s.record].steady() &&
          keep(records[s.record]))
        group.push_back(&s);
    return group;
  };
  for (const auto& model : models) {
    b.summary.add_row();
    b.summary.set("family", model.first);
    b.summary.set("model", model.second);
    summarise(b.summary, group_of(model, [](const RunRecord&) { return true; }));
  }
  for (std::size_t k = 0; k < plan.varied_keys.size(); ++k) {
    std::vector<std::string> values;
    for (const auto& r : records)
      if (std::find(values.begin(), values.end(), r.values[k]) == values.end())
        values.push_back(r.values[k]);
    for (const auto& value : values)
      for (const auto& model : models) {
        b.by_parameter.add_row();
        b.by_parameter.set("parameter", plan.varied_keys[k]);
        b.by_parameter.set("value", value);
        b.by_parameter.set("family", model.first);
        b.by_parameter.set("model", model.second);
        summarise(b.by_parameter,
                  group_of(model, [&](const RunRecord& r) { return r.values[k] == value; }));
      }
  }

  std::string& text = b.table;
  std::size_t steady = 0;
  for (const auto& r : records) steady += r.steady();
  text += fmt::format(
      "process models over {} runs at steady state (scale-up: fitted on x <= {}, R_i(L) "
      "predicted)\n",
      steady, fit_length ? fmt::format("{:g} m", *fit_length) : std::string("L/2"));
  text += fmt::format("{:<11}{:<6}{:>7}{:>12}{:>12}{:>10}{:>10}{:>13}{:>13}\n", "family", "model",
                      "fitted", "median RMSE", "worst RMSE", "best AICc", "best RMSE",
                      "scale-up med", "scale-up max");
  for (std::size_t r = 0; r < b.summary.rows(); ++r) {
    auto n = [&](const char* c) { return b.summary.number(b.summary.find(c), r); };
    text += fmt::format(
        "{:<11}{:<6}{:>7}{:>12}{:>12}{:>10}{:>10}{:>13}{:>13}\n",
        b.summary.text(b.summary.find("family"), r), b.summary.text(b.summary.find("model"), r),
        fmt::format("{:g}/{:g}", n("fitted"), n("runs")), cell(n("median_rmse")),
        cell(n("worst_rmse")), cell(n("best_by_aicc"), "{:g}"), cell(n("best_by_rmse"), "{:g}"),
        cell(n("median_scale_up_error")), cell(n("worst_scale_up_error")));
  }
  text +=
      "best AICc counts the runs where the model's AICc is the lowest of those defined (N > p "
      "+ 1: with few size classes only the models with fewest parameters have one)\n";
  for (const auto& note : b.notes) text += "note: " + note + "\n";
  return b;
}

}  // namespace screendem
