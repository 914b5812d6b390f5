// Clumps in the time loop (issue 6, one rank), through `screendem run`: a dimer dropped flat on a
// plane comes to rest flat with each member carrying half its weight; a rod longer than the
// aperture but thinner passes end-on and is retained lying flat; a cube8 larger than the aperture
// never passes; fed clumps keep the mass balance exact.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

std::filesystem::path run(const std::string& name, const std::string& config,
                          const std::vector<std::string>& sets = {}) {
  return run_config(name, config, sets);
}

TEST(Clumps, DimerDroppedFlatRestsFlatOnHalfItsWeightEach) {
  const auto out = run("clump_drop", "validation/clump_drop.toml");
  const auto s = read_csv(out / "final_state.csv");
  ASSERT_EQ(s.at("z").size(), 2u);
  const double r = 0.0025, clump = 2 * 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // each member's overlap holds half the clump: k delta = M g / 2
  for (double z : s.at("z"))
    EXPECT_NEAR(1e5 * (r - z), 0.5 * clump * 9.81, 1e-6 * 0.5 * clump * 9.81);
  EXPECT_EQ(s.at("z")[0], s.at("z")[1]);                   // flat to the last bit
  EXPECT_NEAR(s.at("x")[1] - s.at("x")[0], 2 * r, 1e-12);  // still touching: rigid
}

TEST(Clumps, RodThinnerThanTheApertureButLongerPassesEndOnNotFlat) {
  const auto end_on = run("clump_rod_end_on", "validation/clump_aperture.toml");
  const auto events = read_csv(end_on / "results" / "events.csv");
  ASSERT_EQ(events.at("id").size(), 1u);
  EXPECT_EQ(read_csv_text(end_on / "results" / "events.csv", "kind")[0], "underflow");
  // the clump leaves as one, with the mass of the union: four spheres 1 radius apart overlap in
  // three lenses of 5 pi r^3 / 12 each, V = 49 pi r^3 / 12
  const double mass = 2500.0 * 49.0 / 12.0 * std::numbers::pi * std::pow(0.0045, 3);
  EXPECT_NEAR(events.at("mass_kg")[0], mass, 0.005 * mass);
  const auto flat = run("clump_rod_flat", "validation/clump_aperture.toml",
                        {"particles.0.orientation_angle_deg=0.0"});
  EXPECT_EQ(read_json(flat / "summary.json")["particles_underflow"], 0);
  const auto s = read_csv(flat / "final_state.csv");
  ASSERT_EQ(s.at("z").size(), 4u);
  for (double z : s.at("z")) EXPECT_GT(z, 0.0);  // on the wires
}

TEST(Clumps, Cube8LargerThanTheApertureNeverPasses) {
  for (const char* angle : {"0.0", "30.0", "45.0"}) {
    const auto out = run(std::string("clump_cube8_") + angle, "validation/clump_aperture.toml",
                         {"particles.0.shape=\"cube8\"", "particles.0.diameter=0.014",
                          std::string("particles.0.orientation_angle_deg=") + angle});
    EXPECT_EQ(read_json(out / "summary.json")["particles_underflow"], 0) << angle;
    EXPECT_EQ(read_json(out / "summary.json")["particles_final"], 8) << angle;
  }
}

TEST(Clumps, FedClumpsKeepTheMassBalanceAndCube8sStayOnTheDeck) {
  // the test section fed with spheres, rods, dimers and cube8s in random orientations
  const auto out = run("clump_feed", "validation/screen_clumps.toml",
                       {"simulation.end_time=0.8", "analysis.interval=50"});
  const auto b = read_csv(out / "results" / "mass_balance.csv");
  for (std::size_t i = 0; i < b.at("t_s").size(); ++i) {
    // a clump counts once, and its mass once: exact in the balance's integer units
    ASSERT_EQ(b.at("fed")[i],
              b.at("on_deck")[i] + b.at("underflow")[i] + b.at("overflow")[i] + b.at("escaped")[i]);
    ASSERT_NEAR(b.at("fed_kg")[i],
                b.at("on_deck_kg")[i] + b.at("underflow_kg")[i] + b.at("overflow_kg")[i] +
                    b.at("escaped_kg")[i],
                1e-12 * std::max(1e-3, b.at("fed_kg")[i]));
  }
  const auto s = read_json(out / "summary.json");
  ASSERT_EQ(s["size_classes"].size(), 4u);
  EXPECT_GT(s["size_classes"][0]["underflow_kg"].get<double>(), 0.0);  // 4 mm spheres pass
  EXPECT_GT(s["size_classes"][1]["underflow_kg"].get<double>(), 0.0);  // 5 mm rods, end-on
  EXPECT_GT(s["size_classes"][2]["underflow_kg"].get<double>(), 0.0);  // 5.5 mm dimers pass
  EXPECT_EQ(s["size_classes"][3]["underflow_kg"].get<double>(), 0.0);  // 7.5 mm cube8s never
  EXPECT_EQ(s["feed_backlog"].get<int>(), 0);
}

}  // namespace
}  // namespace screendem::testing
