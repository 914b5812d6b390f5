// Stability stress suite (issue 15 §3, ctest label `stress`, each seconds): scenes pushed to the
// ends of what the configuration allows, each with the behaviour expected of it. None may crash,
// hang or write a NaN into a result file.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

namespace fs = std::filesystem;

// Every number of a result file is finite ("nan" means not measured in results/*.csv, never in
// the state files tested here).
void expect_finite(const fs::path& csv) {
  for (const auto& [column, values] : read_csv(csv))
    for (double v : values) EXPECT_TRUE(std::isfinite(v)) << csv << ": " << column;
}

double check_number(const std::string& config, const std::vector<std::string>& sets,
                    const char* key) {
  std::vector<std::string> args{"check", config_path(config), "--json"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const ProcessResult r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output)[key].get<double>();
}

ProcessResult run_with(const std::string& config, const fs::path& out,
                       const std::vector<std::string>& sets) {
  std::vector<std::string> args{"run", config_path(config), "--out", out.string(), "--quiet"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  return run_screendem(args);
}

TEST(Stress, TimeStepJustBelowTheStabilityLimitRunsAndJustAboveIsRefused) {
  const double limit = check_number("validation/N3.toml", {}, "stability_limit_s");
  const auto below = fresh_output_dir("stress_dt_below");
  const ProcessResult ok = run_with(
      "validation/N3.toml", below,
      {fmt::format("simulation.time_step={:.17g}", 0.99 * limit), "output.trace_interval=0"});
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("warning: time step"), std::string::npos) << ok.output;  // above T_c/10
  expect_finite(below / "final_state.csv");
  const auto above = fresh_output_dir("stress_dt_above");
  const ProcessResult refused = run_with(
      "validation/N3.toml", above, {fmt::format("simulation.time_step={:.17g}", 1.01 * limit)});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("stability limit"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(above / "final_state.csv"));
}

// The limit is the time step's own: a sphere set down on a plane (P1's, e = 0.5, no friction) at
// 0.99 of it comes to rest at its static overlap m g / k_n. At 0.99 of the textbook limit
// (2/w0)(sqrt(1 + zeta^2) - zeta), 23 % higher, which check gave before, it bounced for ever
// (still 0.7 mm/s after 0.2 s): the dashpot fed the predicted velocity (v_half + a dt/2) is
// unstable above (2/w0)(sqrt(1 + 4 zeta^2) - 2 zeta) (contact_law.cpp).
TEST(Stress, AtTheStabilityLimitAContactComesToRest) {
  const std::vector<std::string> resting{"contact.friction=0.0", "particles.0.velocity=[0, 0, 0]",
                                         "particles.0.position=[0, 0, 0.005]"};
  const double limit = check_number("validation/P1.toml", resting, "stability_limit_s");
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.005, 3), k = 1e5;
  const double zeta =
      -std::log(0.5) / std::sqrt(std::pow(std::numbers::pi, 2) + std::pow(std::log(0.5), 2));
  EXPECT_NEAR(limit, 2.0 / std::sqrt(k / m) * (std::sqrt(1.0 + 4.0 * zeta * zeta) - 2.0 * zeta),
              1e-12 * limit);
  const auto out = fresh_output_dir("stress_dt_resting");
  std::vector<std::string> sets = resting;
  sets.push_back(fmt::format("simulation.time_step={:.17g}", 0.99 * limit));
  const ProcessResult r = run_with("validation/P1.toml", out, sets);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_csv(out / "final_state.csv");
  EXPECT_LT(std::fabs(s.at("vz")[0]), 1e-9);
  EXPECT_NEAR(s.at("z")[0], 0.005 - m * 9.81 / k, 1e-10);
}

TEST(Stress, RestitutionFromAlmostZeroToOne) {
  for (double e : {0.01, 0.1, 0.9, 1.0}) {
    const auto out = fresh_output_dir(fmt::format("stress_e_{}", e));
    const ProcessResult r =
        run_with("validation/N3.toml", out,
                 {fmt::format("contact.restitution={}", e), "output.trace_interval=0"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto s = read_csv(out / "final_state.csv");
    EXPECT_NEAR(s.at("vz")[0] / 3.9, e, e < 1.0 ? 0.02 : 1e-4) << "e = " << e;
  }
}

TEST(Stress, StiffnessOverEightDecadesWithTheAutomaticStep) {
  // a sphere resting on a plane: its static overlap m g / k once damped, at every stiffness
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.005, 3);
  for (double k : {1e2, 1e4, 1e6, 1e8, 1e10}) {
    const double overlap = m * 9.81 / k;
    const double tc =
        check_number("validation/P5.toml", {fmt::format("contact.normal_stiffness={:g}", k)},
                     "shortest_contact_duration_s");
    const auto out = fresh_output_dir(fmt::format("stress_k_{:g}", k));
    const ProcessResult r =
        run_with("validation/P5.toml", out,
                 {fmt::format("contact.normal_stiffness={:g}", k),
                  fmt::format("simulation.end_time={:.17g}", 300.0 * tc),
                  fmt::format("particles.0.position=[0.0, 0.0, {:.17g}]", 0.005 - overlap)});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto s = read_csv(out / "final_state.csv");
    EXPECT_NEAR(0.005 - s.at("z")[0], overlap, 1e-6 * overlap) << "k = " << k;
  }
}

TEST(Stress, FrictionUpToTenNeverGainsEnergy) {
  for (double mu : {1.0, 10.0}) {
    const auto out = fresh_output_dir(fmt::format("stress_mu_{}", mu));
    const ProcessResult r =
        run_with("validation/oblique_wall.toml", out,
                 {fmt::format("contact.friction={}", mu), "particles.0.velocity=[1.0, 0.0, -3.9]",
                  "output.trace_interval=0"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_finite(out / "final_state.csv");
    const auto s = read_csv(out / "final_state.csv");
    const double m = s.at("mass")[0], r2 = std::pow(s.at("radius")[0], 2);
    const double before = 0.5 * m * (1.0 + 3.9 * 3.9);
    const double after = 0.5 * m * (std::pow(s.at("vx")[0], 2) + std::pow(s.at("vz")[0], 2)) +
                         0.5 * 0.4 * m * r2 * std::pow(s.at("wy")[0], 2);
    EXPECT_LT(after, before) << "mu = " << mu;
    EXPECT_GT(s.at("vz")[0], 0.0);  // it rebounds
  }
}

TEST(Stress, VibrationAt200HzWithThrowNumberTen) {
  // K_v = A w^2 sin(b) / g = 10 at 200 Hz: the sphere flies and lands many times a period
  const double w = 2.0 * std::numbers::pi * 200.0;
  const double amplitude = 10.0 * 9.81 / (w * w * std::sin(std::numbers::pi / 4));
  const std::vector<std::string> sets{
      "screen.vibration.frequency=200.0",
      fmt::format("screen.vibration.amplitude={:.17g}", amplitude),
      fmt::format("particles.0.velocity=[{0:.17g}, 0.0, {0:.17g}]", amplitude * w * std::sqrt(0.5)),
      "simulation.end_time=0.2",
      "output.trace_interval=0",
      "output.final_state=true"};
  EXPECT_NEAR(check_number("validation/V_deck.toml", sets, "throw_number"), 10.0, 1e-9);
  const auto out = fresh_output_dir("stress_200hz");
  const ProcessResult r = run_with("validation/V_deck.toml", out, sets);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_finite(out / "final_state.csv");
  const auto s = read_csv(out / "final_state.csv");
  ASSERT_EQ(s.at("id").size(), 1u);  // still on the plate, not escaped
  EXPECT_GT(s.at("z")[0], 0.0);
}

TEST(Stress, CrowdedInletDefersTheFeedAndKeepsTheBalance) {
  const auto out = fresh_output_dir("stress_crowded");
  const ProcessResult r = run_with(
      "validation/screen_section.toml", out,
      {"feed.mass_flow_rate=30.0", "simulation.end_time=0.2", "analysis.steady_state=0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(out / "summary.json");
  EXPECT_GT(s["feed_backlog"].get<double>(), 0.0);  // 200 times the section's usual feed
  EXPECT_NE(r.output.find("warning: the feed is"), std::string::npos) << r.output;
  EXPECT_EQ(
      s["particles_fed"].get<std::int64_t>(),
      s["particles_final"].get<std::int64_t>() + s["particles_underflow"].get<std::int64_t>() +
          s["particles_overflow"].get<std::int64_t>() + s["particles_escaped"].get<std::int64_t>());
}

TEST(Stress, DensePileSettlesInItsBox) {
  const auto out = fresh_output_dir("stress_pile");
  const ProcessResult r = run_with("validation/pile.toml", out, {"simulation.end_time=0.15"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_finite(out / "final_state.csv");
  const auto s = read_csv(out / "final_state.csv");
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["particles_escaped"].get<std::int64_t>(), 0);
  for (std::size_t k = 0; k < s.at("id").size(); ++k) {
    EXPECT_GT(s.at("z")[k], 0.0);
    EXPECT_LT(std::hypot(s.at("vx")[k], s.at("vy")[k], s.at("vz")[k]), 0.5) << "particle " << k;
  }
}

TEST(Stress, OverflowingValueMidRunStopsNamingParticleAndStep) {
  // gravity at the top of the doubles: the velocity would overflow to infinity after 17978 steps;
  // the particle is stopped at the first, where it moves 1e300 m, far more than its radius
  const auto out = fresh_output_dir("stress_non_finite");
  const ProcessResult r =
      run_with("validation/P4.toml", out,
               {"simulation.gravity=[0.0, 0.0, -1e308]", "domain.periodic=[true, true, true]",
                "simulation.end_time=3.0"});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("numerical failure at step 1 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle 0 moved 5e+299 m in one step"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "emergency_state.csv"));
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(out / "final_state.csv"));
  const std::string summary = file_text(out / "summary.json");
  EXPECT_EQ(summary.find("NaN"), std::string::npos);
  EXPECT_NE(read_json(out / "summary.json")["status"].get<std::string>().find("particle 0"),
            std::string::npos);
}

// A sphere shot into a plane at 100 m/s: the overlap it needs to stop (v sqrt(m/k), 1.6 mm) is
// above half its radius, so the run stops there, naming it; at 5 km/s it would cross the plane
// within one step (v dt > r) and is stopped before it can pass unseen, never counted as escaped.
TEST(Stress, SphereShotIntoAWallStopsNamingItInsteadOfPassing) {
  for (const auto& [speed, what] : std::vector<std::pair<double, std::string>>{
           {100.0, "overlap of particle 0 is above half the smaller radius"},
           {5000.0, "particle 0 moved"}}) {
    const auto out = fresh_output_dir(fmt::format("stress_shot_{}", speed));
    const ProcessResult r = run_with("validation/N3.toml", out,
                                     {"particles.0.position=[0.0, 0.0, 0.01]",
                                      fmt::format("particles.0.velocity=[0.0, 0.0, {}]", -speed),
                                      "output.trace_interval=0", "simulation.end_time=1e-3"});
    EXPECT_EQ(r.exit_code, 3) << speed << ": " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out / "emergency_state.csv")) << speed;
    EXPECT_EQ(file_text(out / "summary.json").find("NaN"), std::string::npos);
    EXPECT_EQ(read_json(out / "summary.json")["particles_escaped"].get<double>(), 0.0) << speed;
  }
}

// The same at a round wire of the section's deck (the sphere centred over the wire along x at
// y = 0): at 100 m/s the overlap runs past half the radius, at 5 km/s it would cross in one step.
TEST(Stress, SphereShotAtAWireStopsNamingItInsteadOfPassing) {
  for (const auto& [speed, what] : std::vector<std::pair<double, std::string>>{
           {100.0, "overlap of particle 0 is above half the smaller radius"},
           {5000.0, "particle 0 moved"}}) {
    const auto out = fresh_output_dir(fmt::format("stress_wire_shot_{}", speed));
    const ProcessResult r =
        run_with("validation/screen_section.toml", out,
                 {fmt::format("particles=[{{position=[0.05, 0.0, 0.01], velocity=[0.0, 0.0, {}], "
                              "radius=0.002, material=\"glass\"}}]",
                              -speed),
                  "feed.mass_flow_rate=0.0001", "simulation.end_time=0.01"});
    EXPECT_EQ(r.exit_code, 3) << speed << ": " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out / "emergency_state.csv")) << speed;
    const auto s = read_json(out / "summary.json");
    EXPECT_EQ(s["particles_underflow"].get<double>(), 0.0) << speed << ": it passed the wire";
    EXPECT_EQ(file_text(out / "summary.json").find("NaN"), std::string::npos);
  }
}

TEST(Stress, EnergyOfABoxOfBouncingSpheresStaysBoundedOverAMillionSteps) {
  // 27 spheres, e = 1, mu = 0, no gravity, periodic: kinetic + spring energy at the start and
  // after more than 10^6 steps (thousands of collisions)
  const auto out = fresh_output_dir("stress_energy");
  const double side = 3 * 0.00241;
  const ProcessResult r =
      run_with("validation/E1.toml", out,
               {"lattices.0.counts=[3, 3, 3]",
                fmt::format("domain.upper=[{0:.17g}, {0:.17g}, {0:.17g}]", side),
                "simulation.end_time=0.46", "output.trace_interval=0.46"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(read_json(out / "summary.json")["steps"].get<double>(), 1e6);
  const auto trace = read_csv(out / "trace.csv");
  const auto state = read_csv(out / "final_state.csv");
  const double m = state.at("mass")[0], kn = 1e5, d = 0.002;
  double energy[2] = {0.0, 0.0};
  const std::size_t n = 27;
  ASSERT_EQ(trace.at("t").size(), 2 * n);
  for (int snapshot = 0; snapshot < 2; ++snapshot) {
    const std::size_t first = snapshot * n;
    for (std::size_t i = first; i < first + n; ++i) {
      energy[snapshot] += 0.5 * m *
                          (std::pow(trace.at("vx")[i], 2) + std::pow(trace.at("vy")[i], 2) +
                           std::pow(trace.at("vz")[i], 2));
      for (std::size_t j = i + 1; j < first + n; ++j) {
        double r2 = 0.0;
        for (const char* axis : {"x", "y", "z"}) {
          double delta = trace.at(axis)[i] - trace.at(axis)[j];
          delta -= side * std::nearbyint(delta / side);
          r2 += delta * delta;
        }
        const double overlap = d - std::sqrt(r2);
        if (overlap > 0.0) energy[snapshot] += 0.5 * kn * overlap * overlap;
      }
    }
  }
  EXPECT_TRUE(std::isfinite(energy[1]));
  EXPECT_LT(std::fabs(energy[1] - energy[0]) / energy[0], 1e-3)
      << "start " << energy[0] << " J, end " << energy[1] << " J";
}

}  // namespace
}  // namespace screendem::testing
