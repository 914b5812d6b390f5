// The process models of PHYSICS.md §5 on synthetic data: each recovers the parameters it
// generated its data with (1e-6 relative without noise; within 3 standard errors with 1 % noise),
// and the AICc ranking puts the generating model first.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/model_fit.hpp"
#include "analysis/separation_models.hpp"
#include "analysis/spatial_models.hpp"

namespace screendem {
namespace {

// A 0.3 m deck of 10 mm apertures and 2 mm wires, five classes of 3 to 9 mm
ScreenClasses test_screen() {
  ScreenClasses s;
  s.aperture = 0.01;
  s.wire_diameter = 0.002;
  s.deck_length = 0.3;
  s.diameters = {0.003, 0.0045, 0.006, 0.0075, 0.009};
  s.feed_fractions = {0.15, 0.2, 0.3, 0.2, 0.15};
  return s;
}

ModelData spatial_points(const ScreenClasses& s) {
  ModelData d;
  for (int c = 0; c < static_cast<int>(s.classes()); ++c)
    for (int k = 1; k <= 25; ++k) d.points.push_back({c, 0.012 * k});
  return d;
}

ModelData separation_points(const ScreenClasses& s) {
  ModelData d;
  for (int k = 0; k < 12; ++k) d.points.push_back({k, s.aperture * (0.2 + 0.1 * k)});
  return d;
}

// The model's values at the points with the given parameters, plus noise of this standard
// deviation (fixed seed).
ModelData generated(const ProcessModel& m, ModelData d, const std::vector<double>& truth,
                    double noise) {
  const Eigen::VectorXd p = Eigen::Map<const Eigen::VectorXd>(truth.data(), truth.size());
  std::mt19937_64 random(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  d.values.clear();
  for (const ModelPoint& at : d.points)
    d.values.push_back(m.value(p, at) + (noise > 0.0 ? noise * normal(random) : 0.0));
  return d;
}

struct Case {
  std::string key;
  std::vector<double> truth;
};

const std::vector<Case> spatial_cases{
    {"K1", {30, 20, 12, 6, 2}},
    {"K2", {25, 15, 9, 5, 2, 0.6, 0.8, 1.0, 1.3, 1.6}},
    {"K3", {10, 8, 6, 4, 2, 60, 40, 30, 20, 10}},
    {"K4", {8, 6, 4, 2, 0.5, 40, 30, 20, 10, 3, 0.1}},
    {"K7", {0.05, 0.08, 0.1, 0.12, 0.15, 0.5, 0.6, 0.7, 0.8, 0.9}},
    {"K1s", {40, 1.5}},
    {"K2s", {40, 1.5, 0.8}},
    {"K4s", {10, 50, 1.5, 0.1}},
};

const std::vector<Case> separation_cases{
    {"S1", {0.007, 2.5}}, {"S2", {0.007, 3.0}},  {"S3", {0.007, 1.5}}, {"S4", {0.007}},
    {"S6", {8.0}},        {"S8", {0.007, 0.25}}, {"S9", {0.007, 6.0}},
};

ProcessModel model_for(const std::string& key, const ScreenClasses& s, const ModelData& data) {
  return key[0] == 'K' ? spatial_model(key, s, data) : separation_model(key, s, data);
}

ModelData points_for(const std::string& key, const ScreenClasses& s) {
  return key[0] == 'K' ? spatial_points(s) : separation_points(s);
}

class Recovery : public ::testing::TestWithParam<Case> {};

TEST_P(Recovery, NoiseFreeDataGiveBackTheParametersToOnePartInAMillion) {
  const Case& c = GetParam();
  const ScreenClasses s = test_screen();
  const ModelData points = points_for(c.key, s);
  const ModelData data = generated(model_for(c.key, s, points), points, c.truth, 0.0);
  const ModelFit fit = fit_model(model_for(c.key, s, data), data);  // started from the data
  ASSERT_TRUE(fit.fitted) << fit.note;
  for (std::size_t j = 0; j < c.truth.size(); ++j)
    EXPECT_NEAR(fit.parameters[j].value, c.truth[j], 1e-6 * std::abs(c.truth[j]))
        << c.key << " " << fit.parameters[j].name;
}

TEST_P(Recovery, OnePercentNoiseStaysWithinThreeStandardErrors) {
  const Case& c = GetParam();
  const ScreenClasses s = test_screen();
  const ModelData points = points_for(c.key, s);
  const ModelData data = generated(model_for(c.key, s, points), points, c.truth, 0.01);
  const ModelFit fit = fit_model(model_for(c.key, s, data), data);
  ASSERT_TRUE(fit.fitted) << fit.note;
  EXPECT_NEAR(fit.rmse, 0.01, 0.004) << c.key;  // the noise, not a misfit
  for (std::size_t j = 0; j < c.truth.size(); ++j) {
    const ParameterEstimate& e = fit.parameters[j];
    ASSERT_TRUE(std::isfinite(e.standard_error)) << c.key << " " << e.name;
    EXPECT_LE(std::abs(e.value - c.truth[j]), 3.0 * e.standard_error)
        << c.key << " " << e.name << " = " << e.value << " +- " << e.standard_error << ", true "
        << c.truth[j];
  }
}

INSTANTIATE_TEST_SUITE_P(Spatial, Recovery, ::testing::ValuesIn(spatial_cases),
                         [](const auto& test) { return test.param.key; });
INSTANTIATE_TEST_SUITE_P(Separation, Recovery, ::testing::ValuesIn(separation_cases),
                         [](const auto& test) { return test.param.key; });

std::vector<ModelFit> fit_all(const std::vector<ProcessModel>& models, const ModelData& data) {
  std::vector<ModelFit> fits;
  for (const auto& m : models) fits.push_back(fit_model(m, data));
  return fits;
}

TEST(Ranking, DataFromK2PutK2FirstByAICc) {
  const ScreenClasses s = test_screen();
  const ModelData data = generated(spatial_model("K2", s, spatial_points(s)), spatial_points(s),
                                   spatial_cases[1].truth, 0.01);
  const auto fits = fit_all(spatial_models(s, data), data);
  const auto order = ranking(fits, true);
  EXPECT_EQ(fits[order[0]].key, "K2");
}

TEST(Ranking, DataFromS1PutS1FirstByAICc) {
  const ScreenClasses s = test_screen();
  const ModelData data = generated(separation_model("S1", s, separation_points(s)),
                                   separation_points(s), separation_cases[0].truth, 0.01);
  const auto fits = fit_all(separation_models(s, data), data);
  const auto order = ranking(fits, true);
  EXPECT_EQ(fits[order[0]].key, "S1");
}

TEST(Ferrara, CrowdedFlowsSolveTheirEquation) {
  // dm_i/dx = -k_i m_i / sum m against a fine Runge-Kutta integration
  const std::vector<double> f{0.2, 0.5, 0.3}, k{9.0, 4.0, 0.0}, k_sep{1, 1, 1};
  std::vector<double> m = f;
  const int steps = 20000;
  const double x = 0.2, h = x / steps;
  auto rate = [&](const std::vector<double>& y) {
    double total = 0.0;
    for (double v : y) total += v;
    std::vector<double> d(y.size());
    for (std::size_t j = 0; j < y.size(); ++j) d[j] = -k[j] * y[j] / total;
    return d;
  };
  for (int s = 0; s < steps; ++s) {
    auto add = [&](const std::vector<double>& d, double a) {
      std::vector<double> y = m;
      for (std::size_t j = 0; j < y.size(); ++j) y[j] += a * d[j];
      return y;
    };
    const auto k1 = rate(m), k2 = rate(add(k1, h / 2)), k3 = rate(add(k2, h / 2)),
               k4 = rate(add(k3, h));
    for (std::size_t j = 0; j < m.size(); ++j)
      m[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  const auto exact = ferrara_flows(f, k, k_sep, 1.0, x);
  for (std::size_t j = 0; j < f.size(); ++j) EXPECT_NEAR(exact[j], m[j], 1e-12) << j;
  // separated beyond x*: plain exponential decay from m(x*)
  const auto at_star = ferrara_flows(f, k, k_sep, 0.1, 0.1);
  const auto beyond = ferrara_flows(f, k, k_sep, 0.1, 0.3);
  for (std::size_t j = 0; j < f.size(); ++j)
    EXPECT_NEAR(beyond[j], at_star[j] * std::exp(-0.2), 1e-15);
}

}  // namespace
}  // namespace screendem
