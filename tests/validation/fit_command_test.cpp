// `screendem fit` through the executable (issue 7): the prediction mechanics on synthetic results
// (fitted on the first half of the deck, exact at the full length), bad inputs (exit 2 with the
// file and what is wrong), and the quickstart's run, which fitted itself (analysis.fit = true).

#include <gtest/gtest.h>

#include <fstream>

#include "analysis/spatial_models.hpp"
#include "io/results_output.hpp"
#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

namespace fs = std::filesystem;

// A results directory as a run of this screen would leave it, with R_i(x) from the given spatial
// model and T_i = R_i(L)
struct SyntheticRun {
  ScreenClasses screen;
  std::vector<double> x;  // bin edges, 0 .. L
};

SyntheticRun five_classes() {
  SyntheticRun run;
  run.screen.aperture = 0.01;
  run.screen.wire_diameter = 0.002;
  run.screen.deck_length = 0.3;
  run.screen.diameters = {0.003, 0.0045, 0.006, 0.0075, 0.009};
  run.screen.feed_fractions = {0.15, 0.2, 0.3, 0.2, 0.15};
  for (int k = 0; k <= 25; ++k) run.x.push_back(0.3 * k / 25);
  return run;
}

// One deck's residual_mass_flow.csv and partition.csv in its results folder: R_i(x) from the
// given spatial model (NaN for a class the deck received none of), T_i = R_i(L)
void write_results(const fs::path& folder, const SyntheticRun& run, const std::string& key,
                   const std::vector<double>& truth, const std::vector<double>& feed_kg) {
  fs::create_directories(folder);
  const ScreenClasses& s = run.screen;
  const ProcessModel model = spatial_model(key, s, {});
  const Eigen::VectorXd p = Eigen::Map<const Eigen::VectorXd>(truth.data(), truth.size());
  auto retained = [&](std::size_t c, double x) {
    if (feed_kg[c] == 0.0) return std::nan("");
    return x == 0.0 ? 1.0 : model.value(p, {static_cast<int>(c), x});
  };
  std::ofstream r(folder / "residual_mass_flow.csv");
  r << "x_m,retained_all";
  for (double d : s.diameters) r << ",retained_" << class_label(d);
  r << "\n";
  r.precision(17);
  for (double x : run.x) {
    r << x << ",nan";
    for (std::size_t c = 0; c < s.classes(); ++c) r << "," << retained(c, x);
    r << "\n";
  }
  std::ofstream t(folder / "partition.csv");
  t.precision(17);
  t << "diameter_m,feed_kg,overflow_kg,underflow_kg,partition_number,spread\n";
  for (std::size_t c = 0; c < s.classes(); ++c)
    t << s.diameters[c] << "," << feed_kg[c] << ",0,0," << retained(c, s.deck_length) << ",nan\n";
}

// A run's folder: its config.toml (the top deck's keys, a lower deck's as [[decks]] if given) and
// the top deck's results
fs::path write_run(const std::string& name, const SyntheticRun& run, const std::string& key,
                   const std::vector<double>& truth, const ScreenClasses* lower = nullptr) {
  const fs::path dir = fresh_output_dir(name);
  const ScreenClasses& s = run.screen;
  {
    std::ofstream c(dir / "config.toml");
    c << "[screen]\nlength = " << s.deck_length << "\naperture = " << s.aperture
      << "\nwire_diameter = " << s.wire_diameter << "\n";
    if (lower)
      c << "[[decks]]\nspacing = 0.08\nlength = " << lower->deck_length
        << "\naperture = " << lower->aperture << "\nwire_diameter = " << lower->wire_diameter
        << "\n";
    for (std::size_t k = 0; k < s.classes(); ++k)
      c << "[[feed.size_classes]]\ndiameter = " << s.diameters[k]
        << "\nmass_fraction = " << s.feed_fractions[k] << "\n";
  }
  write_results(dir / "results", run, key, truth, std::vector<double>(s.classes(), 1.0));
  return dir;
}

const std::vector<double> k2s_truth{40, 1.5, 0.8};  // k0, a, n

TEST(FitCommand, PredictsTheFullDeckExactlyFromItsFirstHalfOnSyntheticData) {
  const fs::path dir = write_run("fit_synthetic", five_classes(), "K2s", k2s_truth);
  const auto r = run_screendem(
      {"fit", dir.string(), "--json", "--fit-length", "0.15", "--deck-length", "0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(dir / "fit.json");
  EXPECT_EQ(j["fit_length_m"].get<double>(), 0.15);
  ASSERT_EQ(j["spatial"].size(), 8u);
  ASSERT_EQ(j["separation"].size(), 8u);  // S1 .. S9 and S10
  const auto& prediction = j["prediction"];
  ASSERT_FALSE(prediction.is_null());
  int checked = 0;
  for (const auto& m : prediction["models"]) {
    // the generating law and the per-class model that contains it predict the unseen half exactly
    if (m["key"] != "K2s" && m["key"] != "K2") continue;
    for (const auto& d : m["difference_from_simulated"])
      EXPECT_LT(std::abs(d.get<double>()), 1e-6) << m["key"];
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  for (const char* file :
       {"K2s.csv", "S1.csv", "S10.csv", "prediction.csv", "prediction_partition.csv"})
    EXPECT_TRUE(fs::exists(dir / "fit" / file)) << file;
  // the shared law's partition curve at L passes through the classes' partition numbers
  const auto curve = read_csv(dir / "fit" / "prediction_partition.csv");
  ASSERT_EQ(curve.at("K2s").size(), curve.at("diameter_m").size());
  for (double t : curve.at("K2s")) EXPECT_TRUE(t >= 0.0 && t <= 1.0);
}

TEST(FitCommand, PrintsTheTableRankedByRmseAndAicc) {
  const fs::path dir = write_run("fit_table", five_classes(), "K2s", k2s_truth);
  const auto r = run_screendem({"fit", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"spatial models", "separation curves", "ranked by RMSE: ",
                           "ranked by AICc: ", "K4 ", "S10 ", "degrees of freedom"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

void expect_refused(const fs::path& dir, const std::vector<std::string>& texts,
                    std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"fit", dir.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const auto& text : texts)
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

TEST(FitCommand, BadInputsGiveTheFileWhatIsWrongAndExit2) {
  const SyntheticRun run = five_classes();
  // no results at all
  expect_refused(fresh_output_dir("fit_empty"), {"config.toml", "no such file"});
  // a config but no CSVs
  fs::path dir = write_run("fit_no_csv", run, "K1", {30, 20, 12, 6, 2});
  fs::remove_all(dir / "results");
  expect_refused(dir, {"partition.csv", "cannot be read"});
  // a column missing
  dir = write_run("fit_no_column", run, "K1", {30, 20, 12, 6, 2});
  {
    std::ofstream r(dir / "results" / "residual_mass_flow.csv");
    r << "x_m,retained_all,retained_3mm\n0,1,1\n0.1,0.5,0.5\n";
  }
  expect_refused(dir, {"residual_mass_flow.csv:1: no column 'retained_4.5mm'"});
  // a value that is not a number: line 3, column 7
  dir = write_run("fit_not_a_number", run, "K1", {30, 20, 12, 6, 2});
  {
    std::ofstream t(dir / "results" / "partition.csv");
    t << "diameter_m,feed_kg,overflow_kg,underflow_kg,partition_number,spread\n"
      << "0.003,1,0,0,0.1,nan\n0.0045,abc,0,0,0.2,nan\n0.006,1,0,0,0.3,nan\n0.0075,1,0,0,0.5,nan\n"
      << "0.009,1,0,0,0.8,nan\n";
  }
  expect_refused(dir, {"partition.csv:3:8: 'abc' in column 'feed_kg' is not a number"});
  // fewer points than parameters: one point of R(x)
  SyntheticRun short_run = run;
  short_run.x = {0.0, 0.3};
  short_run.screen.diameters = {0.005};
  short_run.screen.feed_fractions = {1.0};
  dir = write_run("fit_few_points", short_run, "K1", {10});
  expect_refused(dir, {"only 1 measured points", "more points than parameters"});
  // a length that is not one
  dir = write_run("fit_bad_length", run, "K1", {30, 20, 12, 6, 2});
  expect_refused(dir, {"--deck-length"}, {"--deck-length", "-1"});
}

// A lower deck of a multi-deck screen (issue 18): `fit --deck 2` fits that deck's results with its
// own openings and length ([[decks]]) and the feed it received (the shares of its partition.csv's
// feed_kg, not the machine's feed), and writes beside them; the top deck's fit is untouched.
TEST(FitCommand, FitsALowerDeckWithItsOwnOpeningsLengthAndFeed) {
  const SyntheticRun top = five_classes();
  SyntheticRun lower = five_classes();
  lower.screen.aperture = 0.0055;
  lower.screen.wire_diameter = 0.0015;
  lower.screen.deck_length = 0.4;
  lower.x.clear();
  for (int k = 0; k <= 20; ++k) lower.x.push_back(0.4 * k / 20);
  const std::vector<double> fed_kg{3.0, 2.0, 1.0, 0.0, 0.0};  // the coarse stayed on the top deck
  lower.screen.feed_fractions = {0.5, 1.0 / 3.0, 1.0 / 6.0, 0.0, 0.0};
  const std::vector<double> lower_truth{25, 2.0, 0.6};  // k0, a, n of K2s
  const fs::path dir = write_run("fit_lower_deck", top, "K2s", k2s_truth, &lower.screen);
  write_results(dir / "results" / "deck_2", lower, "K2s", lower_truth, fed_kg);

  const auto r = run_screendem({"fit", dir.string(), "--deck", "2", "--json", "--fit-length", "0.2",
                                "--deck-length", "0.4"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "fit.json"));
  const auto j = read_json(dir / "results" / "deck_2" / "fit.json");
  EXPECT_TRUE(fs::exists(dir / "results" / "deck_2" / "fit" / "K2s.csv"));
  // its feed: what it received
  ASSERT_EQ(j["classes"].size(), 5u);
  for (std::size_t c = 0; c < 5; ++c)
    EXPECT_NEAR(j["classes"][c]["feed_fraction"].get<double>(), lower.screen.feed_fractions[c],
                1e-12);
  // its law at its aperture predicts its unseen half exactly (the top deck's aperture or results
  // would not); the classes it never received are not predicted
  bool checked = false;
  for (const auto& m : j["prediction"]["models"]) {
    if (m["key"] != "K2s") continue;
    const auto& d = m["difference_from_simulated"];
    ASSERT_EQ(d.size(), 5u);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_LT(std::abs(d[c].get<double>()), 1e-6) << c;
    checked = true;
  }
  EXPECT_TRUE(checked);
  // a deck the run does not have
  expect_refused(dir, {"--deck 3", "the run has 2 decks", "allowed: 1 (the top) to 2"},
                 {"--deck", "3"});
  expect_refused(dir, {"--deck 0", "from 1 (the top)"}, {"--deck", "0"});
}

#ifdef SCREENDEM_QUICKSTART_OUTPUT
TEST(FitCommand, TheQuickstartRunFittedItselfAndFitsTheSameAgain) {
  const fs::path dir = SCREENDEM_QUICKSTART_OUTPUT;
  // analysis.fit = true in that run
  ASSERT_TRUE(fs::exists(dir / "fit.json"));
  const std::string from_run = file_text(dir / "fit.json");
  const auto j = read_json(dir / "fit.json");
  ASSERT_EQ(j["spatial"].size(), 8u);
  for (const auto& m : j["spatial"])
    EXPECT_TRUE(m["fitted"].get<bool>()) << m["key"] << ": " << m["note"];
  EXPECT_FALSE(j["ranking"]["spatial"]["by_aicc"].empty());
  EXPECT_FALSE(j["ranking"]["separation"]["by_rmse"].empty());
  // and `screendem fit` on its output, end to end, writes the same fit.json
  const auto r = run_screendem({"fit", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(file_text(dir / "fit.json"), from_run);
  EXPECT_TRUE(fs::exists(dir / "fit" / "K4.csv"));
}

// A results CSV opened and saved in a spreadsheet (Windows line ends) reads as before (issue 16).
TEST(FitCommand, ResultsWithWindowsLineEndsFitTheSame) {
  const fs::path dir = SCREENDEM_QUICKSTART_OUTPUT;
  const fs::path copy = fresh_output_dir("fit_crlf");
  fs::create_directories(copy / "results");
  fs::copy_file(dir / "config.toml", copy / "config.toml");
  for (const char* name : {"residual_mass_flow.csv", "partition.csv"}) {
    std::string text = file_text(dir / "results" / name), crlf;
    for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    std::ofstream(copy / "results" / name, std::ios::binary) << crlf;
  }
  const auto lf = run_screendem({"fit", dir.string(), "--json"});
  const auto r = run_screendem({"fit", copy.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, lf.output);
}
#endif

}  // namespace
}  // namespace screendem::testing
