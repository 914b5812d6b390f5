// A rocking deck (issue 18): the deck turning about a y-parallel axis on top of its stroke, through
// `screendem run` and `check` and their output files.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double g = 9.81, frequency = 15.0, omega = 2.0 * std::numbers::pi * frequency;

nlohmann::json check_json(const std::string& config) {
  const auto c = run_screendem({"check", config_path(config), "--json"});
  EXPECT_EQ(c.exit_code, 0) << c.output;
  return nlohmann::json::parse(c.output);
}

// V_rocking_lift_off.toml: the feed plate turning theta = 0.1 deg sin(w t) about its upstream end
// (x = -1.2 m, z = 0), no stroke. Its normal acceleration theta w^2 (x + 1.2) passes g at
// x = -1.2 + g / (theta w^2); spheres before that point stay on the deck, moving with its point
// under them (the contact's velocity is that point's, v + omega x r), and spheres after it fly.
TEST(Rocking, SpheresBeforeTheLiftOffPointMoveWithTheDeckAndThoseAfterItFly) {
  const std::string config = "validation/V_rocking_lift_off.toml";
  const double amplitude = 0.1 * std::numbers::pi / 180.0, pivot_x = -1.2, pivot_z = 0.0;
  const double lift_off_x = pivot_x + g / (amplitude * omega * omega);
  const auto j = check_json(config);
  EXPECT_NEAR(j["lift_off_from_x_m"].get<double>(), lift_off_x, 2e-3);

  const auto out = run_config("V_rocking_lift_off", config, {});
  const auto trace = read_csv(out / "trace.csv");
  const auto &t = trace.at("t"), &id = trace.at("id"), &x = trace.at("x"), &z = trace.at("z");
  // each sphere's centre in the deck frame: at the start, its largest departure from there, and
  // after five periods (the trace's sample nearest them: the deck back at angle 0)
  std::map<int, std::array<double, 2>> start, end;
  std::map<int, double> along, normal;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const int i = static_cast<int>(id[k]);
    const double angle = amplitude * std::sin(omega * t[k]);
    const double rx = x[k] - pivot_x, rz = z[k] - pivot_z;
    const double xd = std::cos(angle) * rx - std::sin(angle) * rz + pivot_x;
    const double zd = std::sin(angle) * rx + std::cos(angle) * rz + pivot_z;
    if (!start.count(i)) start[i] = {xd, zd};
    if (std::fabs(t[k] - 5.0 / frequency) < 0.5e-4) end[i] = {xd, zd};
    along[i] = std::max(along[i], std::fabs(xd - start[i][0]));
    normal[i] = std::max(normal[i], std::fabs(zd - start[i][1]));
  }
  ASSERT_EQ(start.size(), 4u);
  ASSERT_EQ(end.size(), 4u);
  const double radius = 0.005;
  for (int i = 0; i < 4; ++i) {
    const bool before = start[i][0] < lift_off_x;
    EXPECT_EQ(before, i < 2) << "sphere " << i;
    if (before) {
      // on the deck: its springs deflect a fraction of a micrometre under the varying load; the
      // sphere's rotation is locked, so the deck turns under it by theta r along, and it comes
      // back where it started
      EXPECT_LT(normal[i], 5e-7) << "sphere " << i << " at x = " << start[i][0];
      EXPECT_LT(along[i], amplitude * radius + 5e-7) << "sphere " << i << " at x = " << start[i][0];
      EXPECT_NEAR(end[i][0], start[i][0], 1e-6) << "sphere " << i;
    } else {
      EXPECT_GT(normal[i], 1e-4) << "sphere " << i << " at x = " << start[i][0];
    }
  }
}

// V_rocking.toml: V_deck.toml's sphere on a deck that also rocks, so that its stroke changes along
// the plate. The time it takes from where it is after 9 periods to where it is at the end against
// the point-mass model's, integrated over the velocities `check` gives along the deck (10 %, as
// V_deck's transport against the throw theory: a bouncing sphere is not the plastic point mass;
// README, Deck motion).
TEST(Rocking, SphereTravelsAlongTheDeckAtThePointMassVelocityOfEachPoint) {
  const std::string config = "validation/V_rocking.toml";
  const auto j = check_json(config);
  std::vector<double> xs, vs;
  for (const auto& a : j["along_deck"]) {
    xs.push_back(a["x_m"].get<double>());
    vs.push_back(a["point_mass_transport_velocity_m_s"].get<double>());
  }
  ASSERT_EQ(xs.size(), 11u);
  // the stroke does vary along the deck: the throw number falls by a tenth over the plate
  EXPECT_LT(j["along_deck"][10]["throw_number"].get<double>(),
            0.9 * j["along_deck"][0]["throw_number"].get<double>());
  auto velocity = [&](double q) {  // linear between the points
    std::size_t k = 0;
    while (k + 2 < xs.size() && q > xs[k + 1]) ++k;
    return vs[k] + (vs[k + 1] - vs[k]) * (q - xs[k]) / (xs[k + 1] - xs[k]);
  };

  const auto out = run_config("V_rocking", config, {});
  const auto trace = read_csv(out / "trace.csv");
  const auto &t = trace.at("t"), &x = trace.at("x");
  std::size_t first = 0;
  while (t[first] < 9 / frequency) ++first;
  const std::size_t last = t.size() - 1;
  const double from = x[first], to = x[last];
  ASSERT_GT(to - from, 0.5) << "the sphere hardly moved";
  double expected = 0.0;
  constexpr int pieces = 2000;
  for (int k = 0; k < pieces; ++k)
    expected += (to - from) / pieces / velocity(from + (k + 0.5) * (to - from) / pieces);
  EXPECT_NEAR(t[last] - t[first], expected, 0.1 * expected);
}

}  // namespace
}  // namespace screendem::testing
