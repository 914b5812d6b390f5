// W1, A1 and V on the screen deck (VALIDATION.md), through `screendem run` and its output files.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double g = 9.81, density = 2500.0, stiffness = 1.0e5;

double sphere_mass(double r) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

std::map<std::string, std::vector<double>> run_final_state(const std::string& name,
                                                           const std::string& config,
                                                           std::vector<std::string> sets = {}) {
  const auto out = fresh_output_dir(name);
  std::vector<std::string> args{"run", config_path(config), "--out", out.string(), "--quiet"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_csv(out / "final_state.csv");
}

TEST(W1, SphereRestsOnTwoRoundWires) {
  const auto s = run_final_state("W1", "validation/W1.toml");
  const double h = s.at("z")[0], r = 0.005, wire = 0.001, half_spacing = 0.005;
  // each wire's force from its overlap; the wire axes are in the plane z = 0
  const double overlap = r + wire - std::hypot(h, half_spacing);
  EXPECT_NEAR(stiffness * overlap, 0.0116159, 1e-4 * 0.0116159);
  EXPECT_NEAR(std::atan2(half_spacing, h) * 180 / std::numbers::pi, 56.444, 0.001);
  EXPECT_NEAR(h, 3.31641e-3, 1e-5 * 3.31641e-3);
  EXPECT_NEAR(s.at("y")[0], 0.015, 1e-12);  // centred between the wires
}

TEST(W1, SphereRestsOnTheEdgesOfTwoSquareWires) {
  // square wires of side 2 mm: the sphere touches the two inner top edges, 4 mm from its centre
  // line across and 1 mm above the axes' plane, so the normal is 3:4 and N = m g / (2 * 3/5)
  const auto s = run_final_state(
      "W1_square", "validation/W1.toml",
      {"screen.wire_shape=\"square\"", "particles.0.position=[0.025, 0.015, 0.0041]"});
  const double r = 0.005, h = s.at("z")[0];
  const double force = sphere_mass(r) * g / (2 * 0.6);
  const double distance = r - force / stiffness;
  EXPECT_NEAR(h, 0.001 + std::sqrt(distance * distance - 0.004 * 0.004), 1e-9);
  EXPECT_NEAR(stiffness * (r - std::hypot(h - 0.001, 0.004)), force, 1e-4 * force);
}

TEST(A1, SphereSlightlySmallerThanTheApertureFallsThroughWithoutContact) {
  const auto out = fresh_output_dir("A1_pass");
  const auto r =
      run_screendem({"run", config_path("validation/A1.toml"), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto events = read_csv(out / "results" / "events.csv");
  ASSERT_EQ(events.at("id").size(), 1u);
  EXPECT_EQ(events.at("id")[0], 0);
  EXPECT_NEAR(events.at("x_m")[0], 0.018, 1e-12);  // straight down through the opening
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["particles_underflow"], 1);
  // free fall all the way: no contact changed any velocity component
  const auto trace = read_csv(out / "trace.csv");
  for (std::size_t i = 0; i < trace.at("t").size(); ++i) {
    const double t = trace.at("t")[i];
    ASSERT_EQ(trace.at("vx")[i], 0.0) << t;
    ASSERT_EQ(trace.at("vy")[i], 0.0) << t;
    ASSERT_EQ(trace.at("wx")[i], 0.0) << t;
    ASSERT_EQ(trace.at("wy")[i], 0.0) << t;
    ASSERT_NEAR(trace.at("vz")[i], -g * t, 1e-12) << t;
  }
}

TEST(A1, SphereSlightlyLargerThanTheApertureIsRetainedOnFourWires) {
  const auto out = fresh_output_dir("A1_retain");
  const auto r =
      run_screendem({"run", config_path("validation/A1.toml"), "--out", out.string(), "--quiet",
                     "--set", "particles.0.radius=0.00505", "--set", "simulation.end_time=1.0"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(out / "summary.json")["particles_underflow"], 0);
  const auto s = read_csv(out / "final_state.csv");
  // resting on the four wires around the opening, each 6 mm from the centre's vertical (without
  // friction the nearly horizontal normals damp the bounces slowly: 1 s to come to rest)
  const double radius = 0.00505, reach = radius + 0.001, half_pitch = 0.006;
  const double h = s.at("z")[0];
  const double cos_normal = h / std::hypot(h, half_pitch);
  const double force = sphere_mass(radius) * g / (4 * cos_normal);
  EXPECT_NEAR(stiffness * (reach - std::hypot(h, half_pitch)), force, 1e-4 * force);
  // the equilibrium height: each wire's overlap carries a quarter of the weight along its normal
  double expected = std::sqrt(reach * reach - half_pitch * half_pitch);
  for (int k = 0; k < 100; ++k) {
    const double n = sphere_mass(radius) * g * std::hypot(expected, half_pitch) / (4 * expected);
    const double distance = reach - n / stiffness;
    expected = std::sqrt(distance * distance - half_pitch * half_pitch);
  }
  EXPECT_NEAR(h, expected, 1e-9);
  EXPECT_NEAR(s.at("x")[0], 0.018, 1e-9);
  EXPECT_NEAR(s.at("y")[0], 0.018, 1e-9);
}

// V on the screen's own vibration: the feed plate is the flat vibrating plane
constexpr double frequency = 15.0, amplitude = 0.004, stroke = std::numbers::pi / 4;
constexpr double radius = 0.005, plate_top = 0.001;

double gap(double t, double z) {
  return z - radius - plate_top -
         amplitude * std::sin(2 * std::numbers::pi * frequency * t) * std::sin(stroke);
}

// The mean x-velocity over 50 periods after 9, from the trace of `run`.
double mean_transport_velocity(const std::string& config, const std::vector<std::string>& sets) {
  const auto out = run_config(std::filesystem::path(config).stem().string(), config, sets);
  const auto trace = read_csv(out / "trace.csv");
  const auto& t = trace.at("t");
  const auto& x = trace.at("x");
  std::size_t first = 0, last = 0;
  while (t[first] < 9 / frequency) ++first;
  while (t[last] < 59 / frequency) ++last;
  return (x[last] - x[first]) / (t[last] - t[first]);
}

double point_mass_velocity(const std::string& config, const std::vector<std::string>& sets) {
  std::vector<std::string> args{"check", config_path(config), "--json"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto c = run_screendem(args);
  EXPECT_EQ(c.exit_code, 0) << c.output;
  return nlohmann::json::parse(c.output)["point_mass_transport_velocity_m_s"].get<double>();
}

TEST(V, TransportVelocityOnTheVibratingDeck) {
  EXPECT_NEAR(mean_transport_velocity("validation/V_deck.toml", {}), 0.2472, 0.1 * 0.2472);
  // check agrees with the theory it is compared with
  const auto c = run_screendem({"check", config_path("validation/V_deck.toml"), "--json"});
  const auto j = nlohmann::json::parse(c.output);
  EXPECT_NEAR(j["throw_number"].get<double>(), 2.5611, 1e-4);
  EXPECT_NEAR(j["lift_off_phase_deg"].get<double>(), 22.98, 0.01);
  EXPECT_NEAR(j["theoretical_transport_velocity_m_s"].get<double>(), 0.2472, 1e-4);
}

// A sphere with locked rotation and mu = 1 on a plate moving on a circle and on an ellipse (with
// and against the flow) travels at the point-mass model's velocity that `check` integrates.
TEST(V, CircularAndEllipticalStrokesTransportAtThePointMassVelocity) {
  for (const std::string config : {"validation/V_circular.toml", "validation/V_elliptical.toml"}) {
    const double expected = point_mass_velocity(config, {});
    EXPECT_GT(expected, 0.05) << config;
    EXPECT_NEAR(mean_transport_velocity(config, {}), expected, 0.03 * expected) << config;
  }
  // against the flow the circle carries the sphere back (from x = -0.2 m: it reaches neither the
  // mesh nor the plate's back wall in 4 s)
  const std::vector<std::string> back{"screen.vibration.sense=\"against_flow\"",
                                      "particles.0.position=[-0.2, 0.018, 0.0059998715870]"};
  const double expected = point_mass_velocity("validation/V_circular.toml", back);
  EXPECT_LT(expected, -0.05);
  EXPECT_NEAR(mean_transport_velocity("validation/V_circular.toml", back), expected,
              0.03 * std::fabs(expected));
}

TEST(V, SphereAtRestOnTheDeckLiftsOffAtAsinOneOverKv) {
  // moving with the deck from t = 0, it lifts off when the deck's downward acceleration first
  // exceeds g: phase asin(1/K_v) = 22.98 deg (later lift-offs follow the e = 0.1 bounce instead)
  const auto out = fresh_output_dir("V_deck_lift_off");
  const auto r =
      run_screendem({"run", config_path("validation/V_deck.toml"), "--out", out.string(), "--quiet",
                     "--set", "simulation.end_time=0.01", "--set", "output.trace_interval=1e-5"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto trace = read_csv(out / "trace.csv");
  const auto& t = trace.at("t");
  const auto& z = trace.at("z");
  std::size_t i = 1;
  while (i < t.size() && gap(t[i], z[i]) <= 0.0) ++i;
  ASSERT_LT(i, t.size()) << "no lift-off";
  const double phase = 2 * std::numbers::pi * frequency * t[i] * 180 / std::numbers::pi;
  EXPECT_NEAR(phase, 22.98, 1.0);
}

TEST(V, BelowThrowNumberOneTheSphereStaysOnTheDeck) {
  const auto out = fresh_output_dir("V_deck_no_throw");
  const auto r = run_screendem({"run", config_path("validation/V_deck.toml"), "--out", out.string(),
                                "--quiet", "--set", "screen.vibration.amplitude=0.001", "--set",
                                "particles.0.velocity=[0.0666432, 0.0, "
                                "0.0666432]",
                                "--set", "simulation.end_time=1.0"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto trace = read_csv(out / "trace.csv");
  for (std::size_t i = 0; i < trace.at("t").size(); ++i) {
    const double t = trace.at("t")[i], z = trace.at("z")[i];
    const double deck = 0.001 * std::sin(2 * std::numbers::pi * frequency * t) * std::sin(stroke);
    ASSERT_LE(z - radius - plate_top - deck, 0.0) << "airborne at t = " << t;
  }
}

TEST(Inclination, SphereSlidesDownTheInclinedFeedPlateAtGSinAlphaMinusMuGCosAlpha) {
  // the V deck at rest, inclined 20 deg, wall friction 0.1 < tan 20 deg, rotation locked: gravity
  // in the deck frame is g (sin a, 0, -cos a), so the sphere slides at a = g (sin a - mu cos a)
  const double alpha = 20.0 * std::numbers::pi / 180.0, mu = 0.1, t = 0.2;
  const auto s = run_final_state(
      "inclination", "validation/V_deck.toml",
      {"screen.vibration.amplitude=0.0", "screen.inclination_deg=20.0", "contact.wall.friction=0.1",
       "particles.0.velocity=[0.0, 0.0, 0.0]", "simulation.end_time=0.2",
       "particles.0.position=[-1.15, 0.018, " + std::to_string(0.006 - 1.2e-7) + "]"});
  const double a = g * (std::sin(alpha) - mu * std::cos(alpha));
  EXPECT_NEAR(s.at("vx")[0], a * t, 2e-3 * a * t);
  EXPECT_NEAR(s.at("x")[0] + 1.15, 0.5 * a * t * t, 2e-3 * 0.5 * a * t * t);
  const auto c = run_screendem({"check", config_path("validation/V_deck.toml"), "--json", "--set",
                                "screen.inclination_deg=10.0"});
  const auto j = nlohmann::json::parse(c.output);
  // K_v grows by 1 / cos(alpha), and v by (1 + tan a tan b) (PHYSICS.md §3)
  EXPECT_NEAR(j["throw_number"].get<double>(), 2.5611 / std::cos(10 * std::numbers::pi / 180),
              1e-3);
}

// check's throw theory at every throw number of 1 < K_v < 3.297: the flight phase is the root of
// PHYSICS.md §3's equation (at K_v = 1.64 the search once stopped at its start: Phi = 0, v = 0)
TEST(ThrowTheory, FlightPhaseSolvesItsEquationAtEveryThrowNumber) {
  for (const char* hz : {"10.0", "12.0", "13.0", "15.0"}) {
    const auto c = run_screendem({"check", config_path("validation/V_deck.toml"), "--json", "--set",
                                  std::string("screen.vibration.frequency=") + hz});
    ASSERT_EQ(c.exit_code, 0) << c.output;
    const auto j = nlohmann::json::parse(c.output);
    const double kv = j["throw_number"].get<double>(), phi = std::asin(1.0 / kv);
    const double flight = j["flight_phase_deg"].get<double>() * std::numbers::pi / 180.0;
    EXPECT_GT(flight, 1.0) << hz;
    EXPECT_NEAR(std::sin(phi) + flight * std::cos(phi) - std::sin(phi + flight),
                flight * flight / (2.0 * kv), 1e-9)
        << hz;
    EXPECT_GT(j["theoretical_transport_velocity_m_s"].get<double>(), 0.01) << hz;
  }
}

}  // namespace
}  // namespace screendem::testing
