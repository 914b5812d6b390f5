// X1 and runaway detection (VALIDATION.md, DESIGN.md §4 exit codes) through `screendem run`.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

TEST(X1, TimeStepAboveTheStabilityLimitIsRefusedBeforeTheFirstStep) {
  const auto out = fresh_output_dir("X1");
  const auto r =
      run_screendem({"run", config_path("validation/N3.toml"), "--out", out.string(), "--set",
                     "contact.restitution=1.0", "--set", "simulation.time_step=3.56e-5"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("stability limit 3.23604e-05 s"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json"));
  // with damping (e = 0.6) the limit is lower still, the scheme's (2/w0)(sqrt(1 + 4 zeta^2) -
  // 2 zeta) = 0.7293 of the undamped one (contact_law.cpp), and check refuses too
  const auto c = run_screendem(
      {"check", config_path("validation/N3.toml"), "--set", "simulation.time_step=3.0e-5"});
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("stability limit 2.35994e-05 s"), std::string::npos) << c.output;
}

TEST(X1, TimeStepAboveATenthOfTheContactDurationWarns) {
  const auto out = fresh_output_dir("X1_warn");
  const auto r = run_screendem({"run", config_path("validation/N3.toml"), "--out", out.string(),
                                "--set", "simulation.time_step=8e-6"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: time step"), std::string::npos) << r.output;
}

TEST(Runaway, OverlapBeyondHalfTheRadiusStopsTheRunWithExit3) {
  // 200 m/s into a soft plane with the time step chosen for 3.9 m/s: the overlap runs away
  const auto out = fresh_output_dir("runaway");
  const auto r = run_screendem({"run", config_path("validation/N3.toml"), "--out", out.string(),
                                "--set", "particles.0.velocity=[0.0, 0.0, -200.0]"});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("particle 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "emergency_state.csv"));
  // and the emergency checkpoint of the state at the failure
  EXPECT_TRUE(std::filesystem::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(std::filesystem::exists(out / "checkpoint.h5.tmp"));
  const auto summary = read_json(out / "summary.json");
  EXPECT_NE(summary["status"].get<std::string>().find("numerical failure"), std::string::npos);
}

TEST(Runaway, NotFiniteInputIsRefused) {
  const auto r = run_screendem({"check", config_path("validation/N3.toml"), "--set",
                                "particles.0.velocity=[0.0, 0.0, nan]"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace screendem::testing

namespace screendem::testing {
namespace {

TEST(Determinism, TheStateDoesNotDependOnTheNeighbourSkin) {
  std::string digest;
  long long rebuilds[2] = {0, 0};
  int k = 0;
  for (const char* skin : {"simulation.skin=auto", "simulation.skin=0.0002"}) {
    const auto out = fresh_output_dir(std::string("pile_") + std::to_string(k));
    const auto r = run_screendem({"run", config_path("validation/pile.toml"), "--out", out.string(),
                                  "--quiet", "--set", skin});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto summary = read_json(out / "summary.json");
    EXPECT_EQ(summary["particles_final"].get<int>(), 216);
    rebuilds[k++] = summary["neighbour_rebuilds"].get<long long>();
    if (digest.empty())
      digest = summary["state_digest"].get<std::string>();
    else
      EXPECT_EQ(summary["state_digest"].get<std::string>(), digest);
  }
  EXPECT_NE(rebuilds[0], rebuilds[1]);  // the lists really were rebuilt at other steps
}

}  // namespace
}  // namespace screendem::testing
