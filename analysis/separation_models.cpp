#include "analysis/separation_models.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace screendem {
namespace {

// Where the data cross T = 0.5 (linear between the neighbours), else the aperture's 0.8.
double d50_hint(const ScreenClasses& s, const ModelData& data) {
  std::vector<std::pair<double, double>> curve;
  if (data.values.size() == data.points.size())  // else points only
    for (std::size_t k = 0; k < data.size(); ++k)
      curve.emplace_back(data.points[k].x, data.values[k]);
  std::sort(curve.begin(), curve.end());
  for (std::size_t k = 1; k < curve.size(); ++k) {
    const auto [d0, t0] = curve[k - 1];
    const auto [d1, t1] = curve[k];
    if ((t0 - 0.5) * (t1 - 0.5) <= 0.0 && t0 != t1) return d0 + (0.5 - t0) * (d1 - d0) / (t1 - t0);
  }
  return 0.8 * s.aperture;
}

// A curve of x = d / d50 with d50 as its first parameter, then the shape parameters
ProcessModel of_reduced_size(std::string key, std::string name, double d50,
                             std::vector<ModelParameter> shape,
                             std::function<double(double x, const Eigen::VectorXd& p)> t) {
  ProcessModel m{std::move(key), std::move(name), ModelFamily::separation, {}, {}, {}};
  m.parameters.push_back({"d50", 0.0, unbounded, d50});
  m.parameters.insert(m.parameters.end(), shape.begin(), shape.end());
  m.value = [t = std::move(t)](const Eigen::VectorXd& p, const ModelPoint& at) {
    return t(at.x / p[0], p);
  };
  return m;
}

}  // namespace

std::vector<ProcessModel> separation_models(const ScreenClasses& s, const ModelData& partition) {
  const double d50 = d50_hint(s, partition);
  std::vector<ProcessModel> models;
  models.push_back(of_reduced_size("S1", "Whiten", d50, {{"alpha", 1e-3, 100.0, 3.0}},
                                   [](double x, const Eigen::VectorXd& p) {
                                     const double a = p[1];
                                     // (e^(ax) - 1) / (e^(ax) + e^a - 2), both parts as expm1 for
                                     // small a
                                     return std::expm1(a * x) / (std::expm1(a * x) + std::expm1(a));
                                   }));
  models.push_back(of_reduced_size(
      "S2", "Plitt (Rosin-Rammler form)", d50, {{"m", 0.05, 50.0, 3.0}},
      [](double x, const Eigen::VectorXd& p) { return -std::expm1(-0.693 * std::pow(x, p[1])); }));
  models.push_back(of_reduced_size("S3", "Molerus-Hoffmann", d50, {{"kappa", 1e-3, 100.0, 1.0}},
                                   [](double x, const Eigen::VectorXd& p) {
                                     return 1.0 / (1.0 + std::exp(p[1] * (1.0 - x * x)) / (x * x));
                                   }));
  models.push_back(of_reduced_size(
      "S4", "Karra form", d50, {},
      [](double x, const Eigen::VectorXd&) { return -std::expm1(-0.693 * std::pow(x, 5.9)); }));
  ProcessModel gaudin{"S6",
                      "Gaudin (probability of passage per trial)",
                      ModelFamily::separation,
                      {{"n", 0.0, unbounded, 10.0}},
                      {},
                      {}};
  gaudin.value = [w = s.aperture, dw = s.wire_diameter, l = s.slot_length, pl = s.slot_pitch](
                     const Eigen::VectorXd& p, const ModelPoint& at) {
    if (at.x >= w) return 1.0;
    // the untouched-passage fraction of a square opening, or of a w x l slot
    const double pass =
        pl > 0.0 ? (w - at.x) / (w + dw) * (l - at.x) / pl : std::pow((w - at.x) / (w + dw), 2.0);
    return std::pow(1.0 - pass, p[0]);
  };
  models.push_back(std::move(gaudin));
  models.push_back(
      of_reduced_size("S8", "log-normal (Trawinski)", d50, {{"sigma", 1e-3, 10.0, 0.3}},
                      [](double x, const Eigen::VectorXd& p) {
                        return 0.5 * std::erfc(-std::log(x) / (p[1] * std::numbers::sqrt2));
                      }));
  models.push_back(of_reduced_size(
      "S9", "logistic", d50, {{"lambda", 0.05, 100.0, 5.0}},
      [](double x, const Eigen::VectorXd& p) { return 1.0 / (1.0 + std::pow(x, -p[1])); }));
  return models;
}

ProcessModel separation_model(const std::string& key, const ScreenClasses& screen,
                              const ModelData& partition) {
  return model_of_key(separation_models(screen, partition), key);
}

}  // namespace screendem
