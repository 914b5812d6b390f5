// Banana decks (issue 18): panels of falling inclination joined without steps, x the path length
// along them. Through the real program: one panel is the flat deck to the bit, a three-panel deck
// (wire mesh or slotted panels) keeps the exact mass balance at every step, passes through every
// panel and reports each one.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

const std::string section = "validation/screen_section.toml";

// A config (screen_section.toml's text, or another's) with its flat deck's length line replaced by
// [[screen.panels]] (length, inclination_deg each).
std::string with_panels(const std::string& name,
                        const std::vector<std::pair<double, double>>& panels,
                        const std::string& text = file_text(config_path(section)),
                        const std::string& flat = "length = 0.15\n") {
  std::string config = text;
  config.erase(config.find(flat), flat.size());
  for (const auto& [length, inclination] : panels)
    config += "\n[[screen.panels]]\nlength = " + std::to_string(length) +
              "\ninclination_deg = " + std::to_string(inclination) + "\n";
  return write_config(name, config);
}

// screen_section.toml with a slotted panel for its wire mesh: 6 x 20 mm slots along the flow
// between 1.5 mm side bars and 3 mm cross bars, 3 mm thick (23 mm along, 7.5 mm across: four
// across the periodic 30 mm)
std::string slotted_section() {
  std::string text = file_text(config_path(section));
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("aperture = 0.006\n",
          "mesh = \"slotted\"\naperture = 0.006\nslot_length = 0.02\nside_bar = 0.0015\n"
          "cross_bar = 0.003\nthickness = 0.003\n");
  replace("wire_diameter = 0.0015\n", "");
  replace("wire_shape = \"round\"\n", "");
  return text;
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
  const std::vector<std::string> flat{"simulation.end_time=0.3", "screen.inclination_deg=12.0"};
  EXPECT_EQ(digest_of("banana_one", with_panels("banana_one", {{0.15, 12.0}}), sets),
            digest_of("banana_flat", config_path(section), flat));
  // a slotted panel too
  EXPECT_EQ(
      digest_of("banana_one_slotted",
                with_panels("banana_one_slotted", {{0.15, 12.0}}, slotted_section()), sets),
      digest_of("banana_flat_slotted", write_config("flat_slotted", slotted_section()), flat));
}

// A banana deck run over the plate and its first panel: the exact mass balance at every step,
// every underflow along the path (0 to path_length), every panel passing some, and panels.csv
// sharing the window's underflow, none of the largest class through.
void expect_balanced_and_passing_through_each(const std::string& name, const std::string& config,
                                              double path_length) {
  const auto out = fresh_output_dir(name);
  const auto r = run_screendem(
      {"run", config, "--out", out.string(), "--quiet", "--set", "simulation.end_time=0.8", "--set",
       "feed.inlet_length=0.09", "--set", "analysis.interval=1", "--set",
       "analysis.steady_state=0.2", "--set", "analysis.block_duration=0.2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto b = expect_exact_balance_at_every_sample(out);
  EXPECT_GT(b.at("underflow").back(), 0);
  EXPECT_GT(b.at("overflow").back(), 0);
  EXPECT_EQ(b.at("escaped").back(), 0);
  const auto events = read_csv(out / "results" / "events.csv");
  const auto kinds = read_csv_text(out / "results" / "events.csv", "kind");
  for (std::size_t e = 0; e < kinds.size(); ++e)
    if (kinds[e] == "underflow") {
      EXPECT_GE(events.at("x_m")[e], 0.0);
      EXPECT_LE(events.at("x_m")[e], path_length + 1e-9);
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
  // no 7.5 mm grain through the 6 mm openings, at the joints neither
  EXPECT_EQ(summary["size_classes"][2]["diameter_m"].get<double>(), 0.0075);
  EXPECT_EQ(summary["size_classes"][2]["underflow_kg"].get<double>(), 0.0);
}

TEST(Banana, ThreePanelsKeepTheMassBalanceAndPassThroughEach) {
  // three 4-pitch panels at 20, 15 and 10 deg, fed over the plate and the first panel
  expect_balanced_and_passing_through_each(
      "banana_balance", with_panels("banana_balance", {{0.03, 20.0}, {0.03, 15.0}, {0.03, 10.0}}),
      0.09);
}

// slotted panels (two slots along each) joined at their end bars
TEST(Banana, ThreeSlottedPanelsKeepTheMassBalanceAndPassThroughEach) {
  expect_balanced_and_passing_through_each(
      "banana_slotted",
      with_panels("banana_slotted", {{0.046, 20.0}, {0.046, 15.0}, {0.046, 10.0}},
                  slotted_section()),
      0.138);
}

// A panel with openings of its own: the middle one of three has 13.5 mm openings (pitch 15 mm,
// two across the 30 mm width) between the deck's 6 mm ones. The 7.5 mm grains pass there and only
// there (within a grain's size of its ends: the pass is recorded where the centre is once it is
// through), the smaller ones through every panel, and the balance stays exact.
TEST(Banana, EachPanelPassesByItsOwnOpenings) {
  std::string config = file_text(config_path(section));
  config.erase(config.find("length = 0.15\n"), 14);
  config +=
      "\n[[screen.panels]]\nlength = 0.03\ninclination_deg = 20.0\n"
      "\n[[screen.panels]]\nlength = 0.03\ninclination_deg = 15.0\naperture = 0.0135\n"
      "\n[[screen.panels]]\nlength = 0.03\ninclination_deg = 10.0\n";
  const auto out = fresh_output_dir("banana_own_openings");
  const auto r = run_screendem({"run", write_config("banana_own_openings", config), "--out",
                                out.string(), "--quiet", "--set", "simulation.end_time=0.8",
                                "--set", "feed.inlet_length=0.09", "--set", "analysis.interval=1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_exact_balance_at_every_sample(out);
  const auto events = read_csv(out / "results" / "events.csv");
  const auto kinds = read_csv_text(out / "results" / "events.csv", "kind");
  int largest_through = 0, smaller_on_first = 0, smaller_on_last = 0;
  for (std::size_t e = 0; e < kinds.size(); ++e) {
    if (kinds[e] != "underflow") continue;
    const double x = events.at("x_m")[e];
    if (events.at("class")[e] == 2) {  // 7.5 mm
      ++largest_through;
      EXPECT_GT(x, 0.03 - 0.0075) << "a 7.5 mm grain through the first panel's 6 mm openings";
      EXPECT_LT(x, 0.06 + 0.0075) << "a 7.5 mm grain through the last panel's 6 mm openings";
    } else {
      smaller_on_first += x < 0.03;
      smaller_on_last += x > 0.06;
    }
  }
  EXPECT_GT(largest_through, 0);
  EXPECT_GT(smaller_on_first, 0);
  EXPECT_GT(smaller_on_last, 0);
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
  // more than 8 panels: at the panels' first table
  refused(with_panels("banana_nine", std::vector<std::pair<double, double>>(9, {0.03, 10.0})),
          "[[screen.panels]]", "screen.panels: has 9 panels; allowed: 1 to 8");
}

}  // namespace
}  // namespace screendem::testing
