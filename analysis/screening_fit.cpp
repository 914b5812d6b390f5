#include "analysis/screening_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/separation_models.hpp"
#include "analysis/spatial_models.hpp"

namespace screendem {
namespace {

std::size_t fewest_parameters(const std::vector<ProcessModel>& models) {
  std::size_t fewest = models.front().parameters.size();
  for (const auto& m : models) fewest = std::min(fewest, m.parameters.size());
  return fewest;
}

// S10: the partition numbers T_i = R_i(L) of a fitted K4, not fitted to T itself
ProcessModel from_spatial(const ProcessModel& k4, double deck_length) {
  ProcessModel m{"S10",
                 "T_i = R_i(L) of the fitted K4 (not fitted to T)",
                 ModelFamily::separation,
                 k4.parameters,
                 {},
                 {}};
  m.value = [k4, deck_length](const Eigen::VectorXd& p, const ModelPoint& at) {
    return k4.value(p, {at.size_class, deck_length});
  };
  return m;
}

}  // namespace

double simulated_retained(const ModelData& retained, int size_class, double x) {
  std::vector<std::pair<double, double>> curve{{0.0, 1.0}};
  for (std::size_t k = 0; k < retained.size(); ++k)
    if (retained.points[k].size_class == size_class)
      curve.emplace_back(retained.points[k].x, retained.values[k]);
  std::sort(curve.begin(), curve.end());
  if (x < 0.0 || x > curve.back().first * (1.0 + 1e-12)) return std::nan("");
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (x <= curve[k].first) {
      const auto [x0, r0] = curve[k - 1];
      const auto [x1, r1] = curve[k];
      return x1 > x0 ? r0 + (x - x0) * (r1 - r0) / (x1 - x0) : r1;
    }
  return curve.back().second;
}

ScreeningFit fit_screening(const ScreeningData& data, std::optional<double> fit_length,
                           std::optional<double> deck_length) {
  ScreeningFit result;
  result.fit_length = fit_length.value_or(data.screen.deck_length);
  ModelData retained;
  for (std::size_t k = 0; k < data.retained.size(); ++k)
    if (!fit_length || data.retained.points[k].x <= *fit_length * (1.0 + 1e-12)) {
      retained.points.push_back(data.retained.points[k]);
      retained.values.push_back(data.retained.values[k]);
    }

  result.spatial_models = spatial_models(data.screen, retained);
  result.separation_models = separation_models(data.screen, data.partition);
  const std::size_t spatial_needs = fewest_parameters(result.spatial_models) + 1;
  if (retained.size() < spatial_needs)
    throw std::invalid_argument("only " + std::to_string(retained.size()) +
                                " measured points of the retained fractions R_i(x) at x > 0" +
                                (fit_length ? " within the fit length" : "") +
                                ": the spatial models need at least " +
                                std::to_string(spatial_needs) +
                                " (more points than parameters); was the run long "
                                "enough to reach its steady state?");
  const std::size_t separation_needs = fewest_parameters(result.separation_models) + 1;
  if (data.partition.size() < separation_needs)
    throw std::invalid_argument(
        "only " + std::to_string(data.partition.size()) +
        " measured partition numbers: the separation curves need at least " +
        std::to_string(separation_needs) + " (more points than parameters)");

  for (const auto& m : result.spatial_models) result.spatial.push_back(fit_model(m, retained));
  for (const auto& m : result.separation_models)
    result.separation.push_back(fit_model(m, data.partition));
  // S10 from K4
  for (std::size_t k = 0; k < result.spatial.size(); ++k) {
    if (result.spatial[k].key != "K4") continue;
    ProcessModel s10 = from_spatial(result.spatial_models[k], data.screen.deck_length);
    ModelFit fit;
    if (result.spatial[k].fitted) {
      fit = score_model(s10, result.spatial[k].values, data.partition, 0);
      fit.aicc = std::nan("");  // not fitted to T: an AICc with p = 0 would flatter it
      fit.note = "parameters of K4, not fitted to T";
    } else {
      fit.key = s10.key;
      fit.name = s10.name;
      fit.family = s10.family;
      fit.note = "K4 was not fitted";
    }
    result.separation_models.push_back(std::move(s10));
    result.separation.push_back(std::move(fit));
  }
  result.spatial_by_rmse = ranking(result.spatial, false);
  result.spatial_by_aicc = ranking(result.spatial, true);
  result.separation_by_rmse = ranking(result.separation, false);
  result.separation_by_aicc = ranking(result.separation, true);

  if (deck_length) {
    Prediction p;
    p.deck_length = *deck_length;
    const auto classes = static_cast<int>(data.screen.classes());
    for (int c = 0; c < classes; ++c)
      p.simulated.push_back(simulated_retained(data.retained, c, *deck_length));
    for (std::size_t k = 0; k < result.spatial.size(); ++k) {
      if (!result.spatial[k].fitted) continue;
      PredictionByModel m;
      m.key = result.spatial[k].key;
      m.shared_law = is_shared_law(m.key);
      for (int c = 0; c < classes; ++c)
        m.retained.push_back(
            result.spatial_models[k].value(result.spatial[k].values, {c, *deck_length}));
      p.models.push_back(std::move(m));
    }
    result.prediction = std::move(p);
  }
  return result;
}

}  // namespace screendem
