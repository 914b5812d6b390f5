// P1, P4, P5 (VALIDATION.md) through `screendem run`.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double g = 9.81;

TEST(P1, SlideToRollTimeDistanceAndFinalSpeed) {
  const double v0 = 1.0, mu = 0.3, R = 0.005;
  const double t_star = 2.0 * v0 / (7.0 * mu * g);  // 0.097083 s
  const auto out = fresh_output_dir("P1");
  const auto r =
      run_screendem({"run", config_path("validation/P1.toml"), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto trace = read_csv(out / "trace.csv");
  const auto &t = trace.at("t"), &vx = trace.at("vx"), &wy = trace.at("wy"), &x = trace.at("x");
  // slip velocity of the contact point, v_x - R w_y: first time it reaches zero
  std::size_t k = 1;
  while (k < t.size() && vx[k] - R * wy[k] > 0.0) ++k;
  ASSERT_LT(k, t.size()) << "the sphere never stopped sliding";
  const double s0 = vx[k - 1] - R * wy[k - 1], s1 = vx[k] - R * wy[k];
  const double measured_t_star = t[k - 1] + (t[k] - t[k - 1]) * s0 / (s0 - s1);
  EXPECT_NEAR(measured_t_star, t_star, 0.01 * t_star);
  EXPECT_NEAR(x[k], 0.083214, 0.01 * 0.083214);  // sliding distance
  // final speed: the mean over the last 0.05 s (the stuck spring rings without a dashpot)
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > t.back() - 0.05) sum += vx[i], ++count;
  EXPECT_NEAR(sum / count, 5.0 / 7.0 * v0, 0.002 * 5.0 / 7.0 * v0);
}

class P4 : public ::testing::TestWithParam<double> {};

TEST_P(P4, VelocityVerletIsExactInFreeFall) {
  const double dt = GetParam();
  const auto out = fresh_output_dir(fmt::format("P4_{}", dt));
  const auto r = run_screendem({"run", config_path("validation/P4.toml"), "--out", out.string(),
                                "--quiet", "--set", fmt::format("simulation.time_step={}", dt)});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_csv(out / "final_state.csv");
  const auto summary = read_json(out / "summary.json");
  EXPECT_NEAR(summary["sim_time_s"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(s.at("z")[0], 1.0 - 0.5 * g * 0.4 * 0.4, 1e-9);  // 0.21520 m
  EXPECT_NEAR(s.at("vz")[0], -g * 0.4, 1e-9);                  // -3.924 m/s
}

INSTANTIATE_TEST_SUITE_P(TimeSteps, P4, ::testing::Values(1e-4, 1e-6), [](const auto& param_info) {
  return param_info.param > 1e-5 ? "dt1e4" : "dt1e6";
});

TEST(P5, StaticOverlapIsWeightOverStiffness) {
  const auto out = fresh_output_dir("P5");
  const auto r =
      run_screendem({"run", config_path("validation/P5.toml"), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_csv(out / "final_state.csv");
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.005, 3);
  const double expected = m * g / 1e5;
  EXPECT_NEAR(expected, 1.28413e-7, 1e-12);
  EXPECT_NEAR(0.005 - s.at("z")[0], expected, 1e-6 * expected);
}

}  // namespace
}  // namespace screendem::testing

namespace screendem::testing {
namespace {

TEST(Domain, ASphereThatFallsOutOfTheBoxIsRemovedAsEscaped) {
  const auto out = fresh_output_dir("escaped");
  const auto r = run_screendem({"run", config_path("validation/P4.toml"), "--out", out.string(),
                                "--quiet", "--set", "domain.lower=[-0.1, -0.1, 0.5]"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["particles_final"].get<int>(), 0);
  EXPECT_EQ(summary["particles_escaped"].get<int>(), 1);
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.005, 3);
  // masses are counted in whole units of 1e-12 kg (analysis/fixed_point.hpp): the nearest one
  EXPECT_NEAR(summary["mass_escaped_kg"].get<double>(), m, 0.5e-12);
  EXPECT_EQ(summary["mass_on_deck_kg"].get<double>(), 0.0);
}

}  // namespace
}  // namespace screendem::testing
