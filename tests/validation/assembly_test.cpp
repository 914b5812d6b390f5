// E1 (VALIDATION.md): energy and momentum of an elastic gas of 1000 spheres.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double stiffness = 1e5, box = 0.0241;

struct Totals {
  double energy = 0.0, momentum[3] = {0, 0, 0}, momentum_scale = 0.0;
};

// Kinetic energy (translation and rotation) plus the springs' energy, from final_state.csv.
Totals totals(const std::filesystem::path& file) {
  const auto s = read_csv(file);
  const auto &x = s.at("x"), &y = s.at("y"), &z = s.at("z"), &r = s.at("radius"), &m = s.at("mass");
  Totals t;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v2 = s.at("vx")[i] * s.at("vx")[i] + s.at("vy")[i] * s.at("vy")[i] +
                      s.at("vz")[i] * s.at("vz")[i];
    const double w2 = s.at("wx")[i] * s.at("wx")[i] + s.at("wy")[i] * s.at("wy")[i] +
                      s.at("wz")[i] * s.at("wz")[i];
    t.energy += 0.5 * m[i] * v2 + 0.5 * 0.4 * m[i] * r[i] * r[i] * w2;
    t.momentum[0] += m[i] * s.at("vx")[i];
    t.momentum[1] += m[i] * s.at("vy")[i];
    t.momentum[2] += m[i] * s.at("vz")[i];
    t.momentum_scale += m[i] * std::sqrt(v2);
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      double d[3] = {x[i] - x[j], y[i] - y[j], z[i] - z[j]};
      for (double& c : d) c -= box * std::round(c / box);
      const double overlap = r[i] + r[j] - std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (overlap > 0.0) t.energy += 0.5 * stiffness * overlap * overlap;
    }
  }
  return t;
}

class E1 : public ::testing::TestWithParam<bool> {};

// Both summation modes: canonical partner-id order (the default) and each pair once, scattered.
TEST_P(E1, EnergyAndMomentumOfAnElasticGas) {
  const std::string mode = GetParam() ? "canonical" : "scatter";
  const std::string set =
      std::string("simulation.canonical_order=") + (GetParam() ? "true" : "false");
  const auto start = fresh_output_dir("E1_start_" + mode), end = fresh_output_dir("E1_end_" + mode);
  auto r = run_screendem({"run", config_path("validation/E1.toml"), "--out", start.string(),
                          "--quiet", "--end-time", "0", "--set", set});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_screendem(
      {"run", config_path("validation/E1.toml"), "--out", end.string(), "--quiet", "--set", set});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Totals before = totals(start / "final_state.csv"), after = totals(end / "final_state.csv");
  EXPECT_LT(std::fabs(after.energy - before.energy) / before.energy, 1e-4);
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::fabs(after.momentum[a] - before.momentum[a]) / before.momentum_scale, 1e-12);
  const auto summary = read_json(end / "summary.json");
  EXPECT_EQ(summary["particles_final"].get<int>(), 1000);
  EXPECT_EQ(summary["kernel_variant"].get<std::string>().find("scatter") != std::string::npos,
            !GetParam());
}

INSTANTIATE_TEST_SUITE_P(SummationOrder, E1, ::testing::Bool(), [](const auto& param_info) {
  return param_info.param ? "canonical" : "scatter";
});

}  // namespace
}  // namespace screendem::testing
