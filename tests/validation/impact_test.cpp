// N3 (VALIDATION.md): a sphere on a fixed plane at every row of the table, and two spheres head-on.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double radius = 0.0025, speed = 3.9;

struct Row {
  double restitution, damping, contact_duration, max_overlap;
};
const Row rows[] = {{0.2, 14.7547, 5.71139e-5, 3.59666e-5},
                    {0.6, 5.19362, 5.14992e-5, 5.01773e-5},
                    {0.99, 0.103524, 5.08319e-5, 6.27872e-5},
                    {1.0, 0.0, 5.08316e-5, 6.31028e-5}};

struct Impact {
  double restitution, contact_duration, max_overlap, dt;
};

// One impact with the onset phase phi (start gap phi * v * dt) and time step dt.
Impact impact(double e, double phi, double dt, const std::string& tag) {
  const auto out = fresh_output_dir("N3_" + tag);
  const double z0 = radius + phi * speed * dt;
  const auto r = run_screendem({"run", config_path("validation/N3.toml"), "--out", out.string(),
                                "--quiet", "--set", fmt::format("contact.restitution={:.17g}", e),
                                "--set", fmt::format("simulation.time_step={:.17g}", dt), "--set",
                                fmt::format("particles.0.position=[0.0, 0.0, {:.17g}]", z0)});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto trace = read_csv(out / "trace.csv");
  const auto& z = trace.at("z");
  Impact result{};
  result.dt = dt;
  result.restitution = trace.at("vz").back() / speed;
  const auto steps_in_contact =
      std::count_if(z.begin(), z.end(), [](double zi) { return zi < radius; });
  result.contact_duration = static_cast<double>(steps_in_contact) * dt;
  result.max_overlap = radius - *std::min_element(z.begin(), z.end());
  return result;
}

class ImpactRow : public ::testing::TestWithParam<Row> {};

TEST_P(ImpactRow, ReboundDurationAndOverlapAtEveryOnsetPhase) {
  const Row row = GetParam();
  const std::string e = fmt::format("contact.restitution={:.17g}", row.restitution);
  const double dt = automatic_time_step(config_path("validation/N3.toml"), {e});
  EXPECT_NEAR(dt, row.contact_duration / 50.0, 1e-5 * dt);  // T_c of the table, dt = T_c / 50

  double worst_error[2] = {0.0, 0.0};
  for (int refinement = 0; refinement < 2; ++refinement) {
    const double step = dt / (1 << refinement);
    for (double phi : {0.0, 0.2, 0.4, 0.6, 0.8, 0.95}) {
      const Impact m = impact(row.restitution, phi, step,
                              fmt::format("{}_{}_{}", row.restitution, phi, refinement));
      const double error = std::fabs(m.restitution - row.restitution);
      worst_error[refinement] = std::max(worst_error[refinement], error);
      SCOPED_TRACE(fmt::format("e = {}, phi = {}, dt = {:g}", row.restitution, phi, step));
      EXPECT_LT(error, row.restitution < 1.0 ? 0.02 : 1e-4) << "measured e = " << m.restitution;
      EXPECT_NEAR(m.contact_duration, row.contact_duration, 0.02 * row.contact_duration + step);
      EXPECT_NEAR(m.max_overlap, row.max_overlap, 0.02 * row.max_overlap);
    }
  }
  // the order: halving dt lowers the worst rebound error
  EXPECT_LT(worst_error[1], worst_error[0]);
}

INSTANTIATE_TEST_SUITE_P(N3, ImpactRow, ::testing::ValuesIn(rows), [](const auto& param_info) {
  return fmt::format("e{:03.0f}", 100 * param_info.param.restitution);
});

TEST(N3, ClampedForceWouldBeToldApart) {
  // a clamped law gives 0.3249 for target 0.2 and 0.6323 for 0.6; ours must be nearer the target
  for (auto [target, clamped] : {std::pair{0.2, 0.3249}, std::pair{0.6, 0.6323}}) {
    const double dt = automatic_time_step(config_path("validation/N3.toml"),
                                          {fmt::format("contact.restitution={}", target)});
    const Impact m = impact(target, 0.5, dt, fmt::format("clamped_{}", target));
    EXPECT_LT(std::fabs(m.restitution - target), 0.5 * std::fabs(clamped - target));
  }
}

TEST(N3, HeadOnSpheresReboundWithTheSameRestitutionAndConserveMomentum) {
  for (double e : {0.2, 0.6, 1.0}) {
    const auto out = fresh_output_dir(fmt::format("N3_head_on_{}", e));
    const auto r =
        run_screendem({"run", config_path("validation/N3_head_on.toml"), "--out", out.string(),
                       "--quiet", "--set", fmt::format("contact.restitution={}", e)});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto s = read_csv(out / "final_state.csv");
    const double m = s.at("mass")[0];
    const double separation = s.at("vx")[1] - s.at("vx")[0];
    EXPECT_NEAR(separation / speed, e, e < 1.0 ? 0.02 : 1e-4);
    const double momentum = m * s.at("vx")[0] + m * s.at("vx")[1];
    EXPECT_LT(std::fabs(momentum) / (m * 0.5 * speed), 1e-12);
  }
}

}  // namespace
}  // namespace screendem::testing
