// Gaudin's untouched passage at normal incidence (issue 18), through the real program on each
// opening layout: the fraction of spheres that fall through the deck in free fall, never touched,
// is the opening's clear area for a centre, ((a - d) / p_a) ((b - d) / p_b). The configs place
// their lattices so that the count is exact (configs/validation/G_*.toml).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

// Whether each sphere of a run's trace (by id) stayed in free fall from t = 0 (v = v0 + g t, no
// sideways velocity) until it left it.
std::map<double, bool> free_fall_of(const std::string& config, const std::string& name,
                                    const std::vector<std::string>& sets = {}) {
  const auto out = run_config(name, config, sets);
  const auto trace = read_csv(out / "trace.csv");
  std::map<double, bool> free_fall;  // by id
  const auto& t = trace.at("t");
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double vz = -0.5 - 9.81 * t[k];
    const bool falling = trace.at("vx")[k] == 0.0 && trace.at("vy")[k] == 0.0 &&
                         std::fabs(trace.at("vz")[k] - vz) < 1e-9;
    auto [at, fresh] = free_fall.insert({trace.at("id")[k], falling});
    if (!fresh) at->second = at->second && falling;
  }
  return free_fall;
}

// The spheres that stayed in free fall, and all of them.
std::pair<int, int> untouched_of(const std::string& config, const std::string& name,
                                 const std::vector<std::string>& sets = {}) {
  const std::map<double, bool> free_fall = free_fall_of(config, name, sets);
  int untouched = 0;
  for (const auto& [id, yes] : free_fall) untouched += yes;
  return {untouched, static_cast<int>(free_fall.size())};
}

TEST(Gaudin, UntouchedPassageOfTheSquareMesh) {
  const auto [untouched, all] = untouched_of("validation/G_square.toml", "G_square");
  ASSERT_EQ(all, 900);
  EXPECT_EQ(untouched, 100);  // ((10 - 6) / 12)^2 = 1/9
}

TEST(Gaudin, UntouchedPassageOfASlottedPanelBothWays) {
  const auto [untouched, all] = untouched_of("validation/G_slotted.toml", "G_slotted");
  ASSERT_EQ(all, 900);
  EXPECT_EQ(untouched, 200);  // ((20 - 4) / 24) ((8 - 4) / 12) = 2/9
  // the slots across the flow: pitches 24 mm across (16 in the width) and 12 along; the offsets
  // swap axes, the count does not
  const auto [across, all_across] =
      untouched_of("validation/G_slotted.toml", "G_slotted_across",
                   {"screen.slots=\"across_flow\"", "screen.width=0.384"});
  ASSERT_EQ(all_across, 900);
  EXPECT_EQ(across, 200);
}

// A deck of two panels, the second with a mesh of its own (13 mm openings, 2 mm square wires,
// pitch 15 mm, beside the deck's 10 mm between round wires): each panel passes by its own openings.
TEST(Gaudin, UntouchedPassageOnEachPanelByItsOwnMesh) {
  const std::map<double, bool> free_fall = free_fall_of("validation/G_panels.toml", "G_panels");
  ASSERT_EQ(free_fall.size(), 1800u);
  int untouched[2] = {0, 0}, seen = 0;  // the first lattice's 900 ids come first
  for (const auto& [id, yes] : free_fall) untouched[seen++ < 900 ? 0 : 1] += yes;
  EXPECT_EQ(untouched[0], 100);  // ((10 - 6) / 12)^2 = 1/9
  EXPECT_EQ(untouched[1], 196);  // ((13 - 6) / 15)^2 = 49/225
}

}  // namespace
}  // namespace screendem::testing
