// Banana decks (issue 18): panels of falling inclination joined without steps, x the path length
// along them. Through the real program: one panel is the flat deck to the bit, a three-panel deck
// keeps the exact mass balance at every step, passes through every panel and reports each one.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

const std::string section = "validation/screen_section.toml";

// A config (screen_section.toml) with its flat deck's length line replaced by [[screen.panels]]
// (length, inclination_deg each).
std::string with_panels(const std::string& name,
                        const std::vector<std::pair<double, double>>& panels,
                        const std::string& base = section,
                        const std::string& flat = "length = 0.15\n") {
  std::ifstream in(config_path(base));
  std::stringstream text;
  text << in.rdbuf();
  std::string config = text.str();
  config.erase(config.find(flat), flat.size());
  for (const auto& [length, inclination] : panels)
    config += "\n[[screen.panels]]\nlength = " + std::to_string(length) +
              "\ninclination_deg = " + std::to_string(inclination) + "\n";
  return write_config(name, config);
}

std::string digest_of(const std::string& name, const std::string& config,
                      const std::vector<std::string>& sets) {
  const auto out = fresh_output_dir(name);
  std::vector<std::string> args{"run", config, "--out", out.string(), "--quiet"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_json(out / "summary.json")["state_digest"].get<std::string>();
}

TEST(Banana, OnePanelIsTheFlatDeckToTheBit) {
  const std::vector<std::string> sets{"simulation.end_time=0.3"};
  EXPECT_EQ(digest_of("banana_one", with_panels("banana_one", {{0.15, 12.0}}), sets),
            digest_of("banana_flat", config_path(section),
                      {"simulation.end_time=0.3", "screen.inclination_deg=12.0"}));
}

TEST(Banana, ThreePanelsKeepTheMassBalanceAndPassThroughEach) {
  // three 4-pitch panels at 20, 15 and 10 deg, fed over the plate and the first panel
  const auto out = fresh_output_dir("banana_balance");
  const auto r = run_screendem(
      {"run", with_panels("banana_balance", {{0.03, 20.0}, {0.03, 15.0}, {0.03, 10.0}}), "--out",
       out.string(), "--quiet", "--set", "simulation.end_time=0.8", "--set",
       "feed.inlet_length=0.09", "--set", "analysis.interval=1", "--set",
       "analysis.steady_state=0.2", "--set", "analysis.block_duration=0.2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto b = read_csv(out / "results" / "mass_balance.csv");
  for (std::size_t i = 0; i < b.at("t_s").size(); ++i)
    ASSERT_EQ(b.at("fed")[i],
              b.at("on_deck")[i] + b.at("underflow")[i] + b.at("overflow")[i] + b.at("escaped")[i])
        << "step " << i + 1;
  EXPECT_GT(b.at("underflow").back(), 0);
  EXPECT_GT(b.at("overflow").back(), 0);
  EXPECT_EQ(b.at("escaped").back(), 0);
  // every underflow passed somewhere along the 0.09 m path, and every panel passed some
  const auto events = read_csv(out / "results" / "events.csv");
  const auto kinds = read_csv_text(out / "results" / "events.csv", "kind");
  for (std::size_t e = 0; e < kinds.size(); ++e)
    if (kinds[e] == "underflow") {
      EXPECT_GE(events.at("x_m")[e], 0.0);
      EXPECT_LE(events.at("x_m")[e], 0.09 + 1e-9);
    }
  const auto panels = read_csv(out / "results" / "panels.csv");
  const auto summary = read_json(out / "summary.json");
  double passed[3] = {0, 0, 0}, all = 0.0;
  for (std::size_t row = 0; row < panels.at("panel").size(); ++row) {
    passed[static_cast<int>(panels.at("panel")[row])] += panels.at("passed_kg")[row];
    all += panels.at("passed_kg")[row];
  }
  for (double kg : passed) EXPECT_GT(kg, 0.0);
  double underflow = 0.0;
  for (const auto& c : summary["size_classes"]) underflow += c["underflow_kg"].get<double>();
  EXPECT_NEAR(all, underflow, 1e-9 * underflow);  // the panels share the window's underflow
}

// A later panel steeper than the one before (a ridge), a length beside the panels and a panel
// shorter than a pitch are refused at their line (exit 2).
TEST(Banana, PanelsThatDoNotMakeABananaDeckAreRefused) {
  const auto refused = expect_refused_at;
  refused(with_panels("banana_ridge", {{0.06, 20.0}, {0.06, 25.0}}), "inclination_deg = 25",
          "screen.panels.inclination_deg: is 25 deg, steeper than the panel before (20 deg)");
  refused(with_panels("banana_short", {{0.06, 20.0}, {0.005, 10.0}}), "length = 0.005",
          "screen.panels.length: is 0.005 m, shorter than one pitch");
  std::string both = with_panels("banana_both", {{0.06, 20.0}});
  {
    std::ifstream in(both);
    std::stringstream text;
    text << in.rdbuf();
    std::ofstream(both)
        << std::string(text.str()).replace(text.str().find("width"), 5, "length = 0.06\nwidth");
  }
  refused(both, "length = 0.06\nwidth", "screen.length: is given by [[screen.panels]]");
  refused(with_panels("banana_slotted", {{0.06, 20.0}, {0.06, 10.0}}, "validation/G_slotted.toml",
                      "length = 0.408              # 17 pitches along\n"),
          "mesh = \"slotted\"", "screen.mesh: \"slotted\" on a banana deck");
  // more than 8 panels: at the panels' first table
  refused(with_panels("banana_nine", std::vector<std::pair<double, double>>(9, {0.03, 10.0})),
          "[[screen.panels]]", "screen.panels: has 9 panels; allowed: 1 to 8");
}

}  // namespace
}  // namespace screendem::testing
