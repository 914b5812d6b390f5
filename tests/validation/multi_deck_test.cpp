// Multi-deck screens (issue 18): decks stacked on one vibrating body, the underflow of each falling
// onto the next. Through the real program: a top deck more open than every particle passes
// everything to the lower deck, which screens it; every deck keeps an exact mass balance and the
// products add up to the feed; a lower banana deck passes through each panel; decks that
// intersect, are too close for the feed and the stroke, end before the deck above, do not fit the
// width, are too many or give a length beside their panels are refused at their line. Clumps pass
// from deck to deck whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

namespace fs = std::filesystem;

const std::string double_section = "validation/double_section.toml";

// One run of the double section (1 s: the lower deck fills and screens), shared by the tests of one
// process; its folder named by the test, since ctest runs each test in a process of its own, in
// parallel (one shared folder made two runs write it at once).
const fs::path& double_section_run() {
  static const fs::path out =
      run_config(std::string("double_section_") +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name(),
                 double_section,
                 {"simulation.end_time=1.0", "analysis.steady_state=0.5", "analysis.interval=1",
                  "analysis.fit=true"});
  return out;
}

std::int64_t units(const nlohmann::json& deck, const char* what) {
  return deck["mass_units"][what].get<std::int64_t>();
}

// Per deck, exactly: fed = underflow + overflow + escaped + on deck; each deck's feed the
// underflow of the one above.
void expect_exact_balances(const nlohmann::json& decks) {
  for (const auto& d : decks)
    EXPECT_EQ(units(d, "fed"), units(d, "underflow") + units(d, "overflow") + units(d, "escaped") +
                                   units(d, "on_deck"))
        << "deck " << d["deck"];
  for (std::size_t k = 1; k < decks.size(); ++k)
    EXPECT_EQ(units(decks[k], "fed"), units(decks[k - 1], "underflow")) << "deck " << k + 1;
}

// Every pass through a deck (its results folder's events.csv) lies on its path, 0 to length.
void expect_passes_along(const fs::path& folder, double length) {
  const auto events = read_csv(folder / "events.csv");
  const auto kinds = read_csv_text(folder / "events.csv", "kind");
  for (std::size_t e = 0; e < kinds.size(); ++e)
    if (kinds[e] == "underflow") {
      EXPECT_GE(events.at("x_m")[e], 0.0);
      EXPECT_LE(events.at("x_m")[e], length + 1e-9);
    }
}

TEST(MultiDeck, AnOpenTopDeckPassesEverythingToTheLowerDeck) {
  const fs::path& out = double_section_run();
  const auto decks = read_json(out / "summary.json")["decks"];
  ASSERT_EQ(decks.size(), 2u);
  EXPECT_EQ(units(decks[0], "overflow"), 0);  // nothing reaches the top deck's discharge
  EXPECT_EQ(units(decks[0], "escaped"), 0);
  EXPECT_GT(units(decks[0], "underflow"), 0);
  EXPECT_EQ(units(decks[1], "fed"), units(decks[0], "underflow"));
  // the lower deck screens what it gets: fines and an overflow, no 7.5 mm grain through 6 mm
  EXPECT_GT(units(decks[1], "underflow"), 0);
  EXPECT_GT(units(decks[1], "overflow"), 0);
  const auto partition = read_csv(out / "results" / "deck_2" / "partition.csv");
  ASSERT_EQ(partition.at("diameter_m").size(), 3u);
  EXPECT_GT(partition.at("feed_kg")[2], 0.0);
  EXPECT_EQ(partition.at("underflow_kg")[2], 0.0);
  // every pass of the lower deck is on it, along its 0.15 m
  expect_passes_along(out / "results" / "deck_2", 0.15);
}

// analysis.fit = true fits every deck: the lower deck's fit lies beside its results, with the feed
// that deck received; `screendem fit --deck 2` prints its table with its own aperture.
TEST(MultiDeck, AFitRunFitsEveryDeckWithTheFeedEachReceived) {
  const fs::path& out = double_section_run();
  const fs::path lower = out / "results" / "deck_2";
  ASSERT_TRUE(fs::exists(lower / "fit.json"));
  const auto fit = read_json(lower / "fit.json");
  const auto fed = read_csv(lower / "partition.csv").at("feed_kg");
  const double total = fed[0] + fed[1] + fed[2];
  ASSERT_GT(total, 0.0);
  ASSERT_EQ(fit["classes"].size(), 3u);
  for (std::size_t c = 0; c < 3; ++c)
    EXPECT_NEAR(fit["classes"][c]["feed_fraction"].get<double>(), fed[c] / total, 1e-12);
  const auto r = run_screendem({"fit", out.string(), "--deck", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("deck_2: 3 size classes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("aperture 6 mm, wire 1.5 mm, deck 0.15 m"), std::string::npos)
      << r.output;
}

// Clumps on a double deck: each passes the top deck whole (one event with the whole clump's mass,
// not one per member), the lower deck screens them (no cube8, larger than the 6 mm aperture
// whichever way it turns, through it), and every deck keeps its exact balance.
TEST(MultiDeck, ClumpsPassFromDeckToDeckWholeAndEveryDeckKeepsItsBalance) {
  const fs::path out = run_config("double_clumps", "validation/double_clumps.toml",
                                  {"simulation.end_time=1.0", "analysis.steady_state=0.5"});
  const auto decks = read_json(out / "summary.json")["decks"];
  ASSERT_EQ(decks.size(), 2u);
  expect_exact_balances(decks);
  EXPECT_EQ(units(decks[0], "overflow"), 0);
  // the top deck's passes: each the mass of one whole particle of its class (volume-equivalent
  // diameters 4, 5, 5.5 and 7.5 mm, glass)
  const fs::path top = out / "results" / "events.csv";
  const auto events = read_csv(top);
  const auto kinds = read_csv_text(top, "kind");
  const double diameters[4] = {0.004, 0.005, 0.0055, 0.0075};
  int passes[4] = {0, 0, 0, 0};
  for (std::size_t e = 0; e < kinds.size(); ++e) {
    if (kinds[e] != "underflow") continue;
    const auto c = static_cast<std::size_t>(events.at("class")[e]);
    ASSERT_LT(c, 4u);
    const double whole = 2500.0 * std::numbers::pi / 6.0 * std::pow(diameters[c], 3);
    // (the members' union volume comes from a numerical integration, within 1e-4 of the
    // volume-equivalent sphere's; a member's share would be half the clump's or less)
    EXPECT_NEAR(events.at("mass_kg")[e], whole, 1e-3 * whole) << "class " << c;
    ++passes[c];
  }
  for (int c = 0; c < 4; ++c) EXPECT_GT(passes[c], 0) << "class " << c;
  const auto partition = read_csv(out / "results" / "deck_2" / "partition.csv");
  EXPECT_GT(partition.at("feed_kg")[3], 0.0);
  EXPECT_EQ(partition.at("underflow_kg")[3], 0.0);
  EXPECT_GT(partition.at("underflow_kg")[0], 0.0);
  expect_passes_along(out / "results" / "deck_2", 0.15);
}

TEST(MultiDeck, EveryDeckKeepsAnExactMassBalanceAndTheProductsAddUpToTheFeed) {
  const fs::path& out = double_section_run();
  const auto summary = read_json(out / "summary.json");
  const auto decks = summary["decks"];
  ASSERT_EQ(decks.size(), 2u);
  expect_exact_balances(decks);
  // the machine: its feed the top deck's, its underflow the last deck's, its overflow the decks'
  EXPECT_EQ(summary["mass_fed_kg"].get<double>(), decks[0]["mass_fed_kg"].get<double>());
  EXPECT_EQ(summary["mass_underflow_kg"].get<double>(),
            decks[1]["mass_underflow_kg"].get<double>());
  const double overflow =
      decks[0]["mass_overflow_kg"].get<double>() + decks[1]["mass_overflow_kg"].get<double>();
  EXPECT_NEAR(summary["mass_overflow_kg"].get<double>(), overflow, 1e-12);
  // and the machine's balance at every step (analysis.interval = 1)
  const auto b = expect_exact_balance_at_every_sample(out);
  ASSERT_GT(b.at("t_s").size(), 1000u);
  // the products: both overflows and the fines, which with what is on the decks make the feed
  const auto products = read_csv(out / "results" / "products.csv");
  const auto names = read_csv_text(out / "results" / "products.csv", "product");
  ASSERT_EQ(names, (std::vector<std::string>{"overflow of deck 1", "overflow of deck 2", "fines"}));
  const double on_decks =
      decks[0]["mass_on_deck_kg"].get<double>() + decks[1]["mass_on_deck_kg"].get<double>();
  EXPECT_NEAR(
      products.at("mass_kg")[0] + products.at("mass_kg")[1] + products.at("mass_kg")[2] + on_decks,
      summary["mass_fed_kg"].get<double>(), 1e-12);
  EXPECT_NEAR(on_decks, summary["mass_on_deck_kg"].get<double>(), 1e-12);
  // the fines hold only what passes 6 mm
  EXPECT_EQ(products.at("fraction_7.5mm")[2], 0.0);
}

// The double section with its lower deck as a banana deck of two 8 cm panels at 10 and 5 deg.
std::string with_banana_lower_deck(const std::string& name, bool keep_length) {
  std::string text = file_text(config_path(double_section));
  const std::string lower = "length = 0.15\naperture = 0.006";
  EXPECT_NE(text.find(lower), std::string::npos);
  if (!keep_length) text.replace(text.find(lower), lower.size(), "aperture = 0.006");
  const std::string at = "[screen.vibration]";
  text.insert(text.find(at),
              "[[decks.panels]]\nlength = 0.08\ninclination_deg = 10.0\n"
              "[[decks.panels]]\nlength = 0.08\ninclination_deg = 5.0\n\n");
  return write_config(name, text);
}

TEST(MultiDeck, ALowerBananaDeckPassesThroughEachPanelAndKeepsItsBalance) {
  const auto out = fresh_output_dir("double_banana");
  const auto r = run_screendem({"run", with_banana_lower_deck("double_banana", false), "--out",
                                out.string(), "--quiet", "--set", "simulation.end_time=1.0",
                                "--set", "analysis.steady_state=0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto decks = read_json(out / "summary.json")["decks"];
  ASSERT_EQ(decks.size(), 2u);
  expect_exact_balances(decks);
  // both panels of the lower deck pass, and share its window's underflow
  const auto panels = read_csv(out / "results" / "deck_2" / "panels.csv");
  double passed[2] = {0, 0}, all = 0.0;
  for (std::size_t row = 0; row < panels.at("panel").size(); ++row) {
    passed[static_cast<int>(panels.at("panel")[row])] += panels.at("passed_kg")[row];
    all += panels.at("passed_kg")[row];
  }
  for (double kg : passed) EXPECT_GT(kg, 0.0);
  double underflow = 0.0;
  for (const auto& c : decks[1]["size_classes"]) underflow += c["underflow_kg"].get<double>();
  EXPECT_NEAR(all, underflow, 1e-9 * underflow);
  // every pass of the lower deck lies on its 0.16 m path
  expect_passes_along(out / "results" / "deck_2", 0.16);
}

// double_underside.toml: two spheres on the lower deck (they start below the top deck by more than
// its sink depth), shot up at 1 m/s, one at the top deck's feed plate and one at a wire along it,
// head-on from below. Each stops at the deck above (its centre within a tenth of its radius past
// the contact: the plate's top face at the wire radius, the wire's axis at 0) and falls back with
// the wall's restitution e = 0.6 (within 2e-3: the head-on error at T_c/50 is 1.1e-3, README,
// Numerical choices), its speed in and out read where the centre crosses the contact height.
TEST(MultiDeck, ASphereOnTheLowerDeckBouncesOffTheUndersideOfTheDeckAbove) {
  const auto out = run_config("double_underside", "validation/double_underside.toml", {});
  const auto events = read_csv(out / "results" / "events.csv");
  ASSERT_EQ(events.at("id").size(), 2u);  // both passed the top deck, at the first step
  for (double t : events.at("t_s")) EXPECT_LT(t, 1e-5);
  const auto trace = read_csv(out / "trace.csv");
  const double radius = 0.004, wire_radius = 0.001, e = 0.6;
  const double contact_z[2] = {wire_radius - radius, -wire_radius - radius};  // plate, wire
  for (int sphere = 0; sphere < 2; ++sphere) {
    std::vector<double> z, vz;
    for (std::size_t k = 0; k < trace.at("id").size(); ++k)
      if (static_cast<int>(trace.at("id")[k]) == sphere)
        z.push_back(trace.at("z")[k]), vz.push_back(trace.at("vz")[k]);
    const auto top = static_cast<std::size_t>(std::max_element(z.begin(), z.end()) - z.begin());
    const double at = contact_z[sphere];
    EXPECT_GT(z[top], at) << "sphere " << sphere << " never reached the deck above";
    EXPECT_LT(z[top], at + 0.1 * radius) << "sphere " << sphere << " went into the deck above";
    double in = std::nan(""), back = std::nan("");
    for (std::size_t k = 0; k + 1 < z.size(); ++k) {
      if (k < top && z[k] < at && z[k + 1] >= at) in = vz[k];
      if (k >= top && z[k] >= at && z[k + 1] < at) back = vz[k + 1];
    }
    ASSERT_TRUE(std::isfinite(in) && std::isfinite(back)) << "sphere " << sphere;
    EXPECT_NEAR(-back / in, e, 2e-3) << "sphere " << sphere;
  }
  const auto decks = read_json(out / "summary.json")["decks"];
  ASSERT_EQ(decks.size(), 2u);
  // both still on the lower deck, none on the top one
  EXPECT_EQ(units(decks[0], "on_deck"), 0);
  EXPECT_GT(units(decks[1], "on_deck"), 0);
  EXPECT_EQ(units(decks[1], "underflow") + units(decks[1], "overflow"), 0);
}

TEST(MultiDeck, DecksThatDoNotStackAreRefused) {
  const std::string base = file_text(config_path(double_section));
  auto with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = base;
    EXPECT_NE(text.find(from), std::string::npos) << from;
    return write_config(name, text.replace(text.find(from), from.size(), to));
  };
  // intersecting, and too close for two 7.5 mm grains and the 4 mm stroke
  expect_refused_at(with("decks_intersect", "spacing = 0.04", "spacing = 0.001"), "spacing = 0.001",
                    "decks.spacing: leaves -0.0005 m between deck 1 and deck 2");
  expect_refused_at(
      with("decks_close", "spacing = 0.04", "spacing = 0.02"), "spacing = 0.02",
      "allowed: at least two of the largest feed particle's size and two stroke reaches, "
      "0.023 m");
  // the room counts a clump's size (twice its reach): 0.026 m leaves room for the spheres'
  // 7.5 mm, not for the 7.5 mm cube8s of double_clumps.toml, 9.0 mm across
  const std::string clumps = file_text(config_path("validation/double_clumps.toml"));
  auto spaced = [](std::string text) {
    return text.replace(text.find("spacing = 0.04"), 14, "spacing = 0.026");
  };
  const auto fine = run_screendem({"check", write_config("decks_room_spheres", spaced(base))});
  EXPECT_EQ(fine.exit_code, 0) << fine.output;
  expect_refused_at(write_config("decks_room_clumps", spaced(clumps)), "spacing = 0.026",
                    "decks.spacing: leaves 0.0245 m between deck 1 and deck 2 at x = 0 m (the "
                    "decks intersect where it is below 0); allowed: at least two of the largest "
                    "feed particle's size and two stroke reaches, 0.02605 m");
  // ending before the deck above
  expect_refused_at(
      with("decks_short", "length = 0.15\naperture = 0.006", "length = 0.12\naperture = 0.006"),
      "length = 0.12", "decks.length: deck 2 ends 0.12 m");
  // a lower deck whose openings do not fit the periodic width
  expect_refused_at(with("decks_width", "aperture = 0.006\n", "aperture = 0.0065\n"),
                    "aperture = 0.0065", "decks.aperture: the width is 0.03 m");
  // four decks below the top one
  std::string five = base;
  const std::string lower =
      five.substr(five.find("[[decks]]"), five.find("[screen.vibration]") - five.find("[[decks]]"));
  for (int k = 0; k < 3; ++k) five.insert(five.find("[screen.vibration]"), lower);
  expect_refused_at(write_config("decks_five", five), "[[decks]]",
                    "decks: has 4 decks; allowed: 1 to 3 below the top one");
  // a lower deck's length beside its panels
  expect_refused_at(with_banana_lower_deck("decks_both", true), "length = 0.15\naperture = 0.006",
                    "decks.length: is given by [[decks.panels]]");
  // decks without a screen
  expect_refused_at(write_config("decks_no_screen", file_text(config_path("validation/P1.toml")) +
                                                        "\n[[decks]]\nspacing = 0.1\n"),
                    "[[decks]]", "decks: needs a [screen]");
}

}  // namespace
}  // namespace screendem::testing
