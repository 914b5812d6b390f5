// A short screen section through `screendem run`: feed rate and composition, the mass balance at
// every step, the partition curve and the residual mass flow, sinks, square wires, and the output
// contract of DESIGN.md §4.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

const std::string section = "validation/screen_section.toml";
constexpr double feed_rate = 0.15;  // kg/s
const std::vector<double> fractions{0.3, 0.3, 0.4}, diameters{0.004, 0.0055, 0.0075};

// The 4 s run these tests read is made once by the ctest fixture validation.screen_section_run
// (tests/CMakeLists.txt), results from 1.5 s on (the deck is full by then).
class ScreenSection : public ::testing::Test {
 protected:
  static std::filesystem::path run_dir() { return SCREENDEM_SCREEN_SECTION_OUTPUT; }
  static std::filesystem::path results(const std::string& file) {
    return run_dir() / "results" / file;
  }
};

TEST_F(ScreenSection, FeedRateIsWithinOnePercentOverEverySecond) {
  const auto balance = read_csv(results("mass_balance.csv"));
  const auto& t = balance.at("t_s");
  const auto& fed = balance.at("fed_kg");
  auto fed_at = [&](double time) {
    std::size_t i = 0;
    while (i + 1 < t.size() && t[i + 1] <= time) ++i;
    return fed[i];
  };
  for (double start = 0.25; start + 1.0 <= t.back(); start += 0.25)
    EXPECT_NEAR(fed_at(start + 1.0) - fed_at(start), feed_rate, 0.01 * feed_rate) << start;
}

TEST_F(ScreenSection, FeedHasTheConfiguredSizeFractions) {
  const auto partition = read_csv(results("partition.csv"));
  const auto& feed = partition.at("feed_kg");
  ASSERT_EQ(feed.size(), 3u);
  const double total = feed[0] + feed[1] + feed[2];
  EXPECT_NEAR(total / 2.5, feed_rate, 0.01 * feed_rate);  // the 2.5 s window
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(partition.at("diameter_m")[c], diameters[c], 1e-15);
    EXPECT_NEAR(feed[c] / total, fractions[c], 0.01 * fractions[c]) << c;
  }
}

TEST_F(ScreenSection, PartitionNumberEqualsRetainedFractionAtTheDischarge) {
  const auto partition = read_csv(results("partition.csv"));
  const auto retained = read_csv(results("residual_mass_flow.csv"));
  const std::vector<std::string> labels{"4mm", "5.5mm", "7.5mm"};
  for (std::size_t c = 0; c < 3; ++c) {
    const double t = partition.at("partition_number")[c];
    const double r = retained.at("retained_" + labels[c]).back();
    const double spread = partition.at("spread")[c];
    EXPECT_GT(spread, 0.0);
    EXPECT_LE(std::fabs(t - r), spread) << labels[c] << ": T = " << t << ", R(L) = " << r;
  }
  // R starts at 1 at x = 0 and never rises along the deck
  for (const auto& [name, column] : retained) {
    if (name.rfind("retained_", 0) != 0) continue;
    EXPECT_EQ(column.front(), 1.0) << name;
    for (std::size_t b = 1; b < column.size(); ++b) EXPECT_LE(column[b], column[b - 1]) << name;
  }
}

TEST_F(ScreenSection, SmallerClassesPassMoreAndSpheresLargerThanTheApertureNever) {
  const auto partition = read_csv(results("partition.csv"));
  const auto& t = partition.at("partition_number");
  EXPECT_LT(t[0], t[1]);
  EXPECT_LT(t[1], t[2]);
  EXPECT_GT(1.0 - t[0], 0.3);  // the fines do pass
  EXPECT_EQ(partition.at("underflow_kg")[2], 0.0);
  const auto events = read_csv(results("events.csv"));
  const auto kinds = read_csv_text(results("events.csv"), "kind");
  const auto summary = read_json(run_dir() / "summary.json");
  std::size_t underflow = 0;
  for (std::size_t e = 0; e < events.at("class").size(); ++e) {
    if (events.at("class")[e] != 2.0) continue;
    // the 7.5 mm class leaves over the discharge end only, after crossing the whole mesh
    EXPECT_GT(events.at("x_m")[e], 0.15) << "a 7.5 mm sphere left at x = " << events.at("x_m")[e];
    EXPECT_EQ(kinds[e], "overflow");
    EXPECT_GT(events.at("residence_s")[e], 0.0);
  }
  for (const auto& c : summary["size_classes"]) underflow += c["underflow_kg"].get<double>() > 0;
  EXPECT_EQ(underflow, 2u);
}

TEST_F(ScreenSection, SummaryCarriesTheContractKeys) {
  const auto s = read_json(run_dir() / "summary.json");
  for (const char* key :
       {"version", "ranks", "steps", "sim_time_s", "wall_time_s", "particle_steps_per_second",
        "particles_final", "mass_fed_kg", "mass_underflow_kg", "mass_overflow_kg",
        "mass_escaped_kg", "mass_on_deck_kg", "state_digest", "size_classes", "steady_state_from_s",
        "load_balance", "kernel_variant"})
    EXPECT_TRUE(s.contains(key)) << key;
  ASSERT_EQ(s["size_classes"].size(), 3u);
  for (const auto& c : s["size_classes"])
    for (const char* key : {"diameter_m", "feed_kg", "underflow_kg", "overflow_kg",
                            "partition_number", "transport_velocity_m_s", "residence_time_s"})
      EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_EQ(s["steady_state_from_s"].get<double>(), 1.5);
  // particles travel forward, at a speed the throw theory bounds (0.2472 m/s for a point mass)
  for (const auto& c : s["size_classes"]) {
    const double v = c["transport_velocity_m_s"].get<double>();
    EXPECT_GT(v, 0.1);
    EXPECT_LT(v, 0.2472 * 1.1);
  }
  const double fed = s["mass_fed_kg"], on_deck = s["mass_on_deck_kg"],
               under = s["mass_underflow_kg"], over = s["mass_overflow_kg"],
               escaped = s["mass_escaped_kg"];
  EXPECT_NEAR(fed, on_deck + under + over + escaped, 1e-12 * fed);
  EXPECT_GT(under, 0.0);
  EXPECT_GT(over, 0.0);
  // the phases are disjoint parts of the run (particle_steps_per_second divides by their sum):
  // the blocks' half-kicks, taken inside the force loop, count as integration only
  const auto& t = s["phase_seconds"];
  const double phases = t["neighbour"].get<double>() + t["contacts"].get<double>() +
                        t["integration"].get<double>() + t["screen"].get<double>();
  EXPECT_LE(phases, s["wall_time_s"].get<double>());
  EXPECT_LE(t["wall_contacts"].get<double>(), t["contacts"].get<double>());
  EXPECT_GT(t["integration"].get<double>(), 0.0);
}

TEST(ScreenBalance, FedEqualsOnDeckPlusUnderflowPlusOverflowPlusEscapedAtEveryStep) {
  // a 4-pitch mesh fed over the plate and the mesh, so that all sinks act within 0.6 s
  const auto out = fresh_output_dir("screen_balance");
  const auto r = run_screendem({"run", config_path(section), "--out", out.string(), "--quiet",
                                "--set", "simulation.end_time=0.6", "--set", "screen.length=0.03",
                                "--set", "feed.inlet_length=0.09", "--set", "analysis.interval=1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto b = read_csv(out / "results" / "mass_balance.csv");
  const auto summary = read_json(out / "summary.json");
  ASSERT_EQ(b.at("t_s").size(), summary["steps"].get<std::size_t>());
  for (std::size_t i = 0; i < b.at("t_s").size(); ++i) {
    ASSERT_EQ(b.at("fed")[i],
              b.at("on_deck")[i] + b.at("underflow")[i] + b.at("overflow")[i] + b.at("escaped")[i])
        << "step " << i + 1;
    const double fed = b.at("fed_kg")[i];
    ASSERT_NEAR(fed,
                b.at("on_deck_kg")[i] + b.at("underflow_kg")[i] + b.at("overflow_kg")[i] +
                    b.at("escaped_kg")[i],
                1e-12 * std::max(fed, 1e-3))
        << "step " << i + 1;
  }
  EXPECT_GT(b.at("underflow").back(), 0);
  EXPECT_GT(b.at("overflow").back(), 0);
  // every removal is an event, with a unique id
  const auto events = read_csv(out / "results" / "events.csv");
  EXPECT_EQ(events.at("id").size(),
            b.at("underflow").back() + b.at("overflow").back() + b.at("escaped").back());
  std::set<double> ids(events.at("id").begin(), events.at("id").end());
  EXPECT_EQ(ids.size(), events.at("id").size());
}

TEST(ScreenSquareWires, SquareWiresScreenToo) {
  const auto out = fresh_output_dir("screen_square");
  const auto r =
      run_screendem({"run", config_path(section), "--out", out.string(), "--quiet", "--set",
                     "screen.wire_shape=\"square\"", "--set", "simulation.end_time=1.5"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(out / "summary.json");
  EXPECT_EQ(s["mass_escaped_kg"].get<double>(), 0.0);
  EXPECT_GT(s["size_classes"][0]["underflow_kg"].get<double>(), 0.0);
  EXPECT_EQ(s["size_classes"][2]["underflow_kg"].get<double>(), 0.0);
}

TEST(ScreenSideWalls, SideWallsKeepEverySphereOnTheDeck) {
  const auto out = fresh_output_dir("screen_side_walls");
  const auto r = run_screendem({"run", config_path(section), "--out", out.string(), "--quiet",
                                "--set", "screen.periodic_width=false", "--set",
                                "simulation.end_time=1.5", "--set", "output.final_state=true"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(out / "summary.json");
  EXPECT_EQ(s["mass_escaped_kg"].get<double>(), 0.0);
  EXPECT_GT(s["mass_underflow_kg"].get<double>(), 0.0);
  const auto state = read_csv(out / "final_state.csv");
  for (std::size_t i = 0; i < state.at("y").size(); ++i) {
    // inside the walls, up to the contact overlap
    EXPECT_GT(state.at("y")[i], 0.99 * state.at("radius")[i]);
    EXPECT_LT(state.at("y")[i], 0.03 - 0.99 * state.at("radius")[i]);
  }
}

}  // namespace
}  // namespace screendem::testing
