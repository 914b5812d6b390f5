// `screendem accuracy` and `screendem tune` through the executable (issue 15 §2): the sweep of the
// test screen section that a ctest fixture ran (0.8 s, two seeds per case). Its cases are those
// the issue names with the settings it names, softening keeps the restitution and grows the
// automatic step as 1/sqrt(k), every error and noise in accuracy.csv is what the runs' own
// results give when recomputed here, and tune writes the cheapest config within the budget.

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

namespace fs = std::filesystem;

const fs::path sweep = SCREENDEM_ACCURACY_OUTPUT;
const std::string section = config_path("validation/screen_section.toml");

// accuracy.csv: the text of every cell by case and column
std::map<std::string, std::map<std::string, std::string>> accuracy_rows() {
  const std::vector<std::string> cases = read_csv_text(sweep / "accuracy.csv", "case");
  std::ifstream in(sweep / "accuracy.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream header(line);
    for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  }
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::map<std::string, std::string> row;
    std::size_t k = 0;
    for (std::string cell; std::getline(cells, cell, ',') && k < names.size(); ++k)
      row[names[k]] = cell;
    rows[row["case"]] = row;
  }
  EXPECT_EQ(rows.size(), cases.size());
  return rows;
}

double number(const std::string& cell) {
  return cell == "nan" ? NAN : std::stod(cell);
}

// The finished runs' summary.json of one case.
std::vector<nlohmann::json> summaries(const std::string& name) {
  std::vector<nlohmann::json> out;
  for (const auto& seed : fs::directory_iterator(sweep / "cases" / name))
    if (fs::exists(seed.path() / "summary.json")) {
      nlohmann::json s = read_json(seed.path() / "summary.json");
      if (s["status"] == "done" && s["steady_state_reached"] == true) out.push_back(s);
    }
  return out;
}

struct MeanAndError {
  double mean = 0.0, squared_error = 0.0;  // mean and variance / n
};

MeanAndError mean_of(const std::vector<double>& v) {
  MeanAndError m;
  for (double x : v) m.mean += x / double(v.size());
  if (v.size() > 1) {
    double squares = 0.0;
    for (double x : v) squares += (x - m.mean) * (x - m.mean);
    m.squared_error = squares / double(v.size() - 1) / double(v.size());
  }
  return m;
}

std::vector<double> partition_numbers(const std::vector<nlohmann::json>& runs, std::size_t k) {
  std::vector<double> v;
  for (const auto& s : runs) v.push_back(s["size_classes"][k]["partition_number"].get<double>());
  return v;
}

TEST(Accuracy, SweepsTheIssuesSettingsAroundAReferenceAtTcOver200) {
  const auto rows = accuracy_rows();
  ASSERT_TRUE(rows.count("reference"));
  EXPECT_EQ(number(rows.at("reference").at("time_step_fraction")), 1.0 / 200.0);
  EXPECT_EQ(number(rows.at("reference").at("stiffness_factor")), 1.0);
  for (double n : {10.0, 20.0, 30.0, 50.0, 100.0}) {
    bool found = false;
    for (const auto& [name, row] : rows)
      found = found || (number(row.at("time_step_fraction")) == 1.0 / n &&
                        number(row.at("stiffness_factor")) == 1.0);
    EXPECT_TRUE(found) << "no case at dt = T_c/" << n;
  }
  for (double soft : {0.3, 0.1, 0.03, 0.01}) {
    bool found = false;
    for (const auto& [name, row] : rows)
      found = found || number(row.at("stiffness_factor")) == soft;
    EXPECT_TRUE(found) << "no case with k_n x " << soft;
  }
  // the skin at half and twice the automatic one (half the smallest radius, 2 mm spheres here)
  EXPECT_TRUE(rows.count("skin=0.5mm") && rows.count("skin=2mm"));
  EXPECT_EQ(number(rows.at("dt=Tc_20").at("configured")), 1.0);  // the section's own settings
}

TEST(Accuracy, SofteningKeepsTheRestitutionAndGrowsTheStepAsOneOverRootK) {
  const toml::table base = toml::parse_file(section);
  const double k = base["contact"]["normal_stiffness"].value<double>().value();
  const double e = base["contact"]["restitution"].value<double>().value();
  const auto rows = accuracy_rows();
  const double configured_step = number(rows.at("dt=Tc_20").at("time_step_s"));
  for (const auto& [name, soft] : std::map<std::string, double>{
           {"soft=0.3", 0.3}, {"soft=0.1", 0.1}, {"soft=0.03", 0.03}, {"soft=0.01", 0.01}}) {
    // T_c = pi / sqrt(k/m* - (damping)^2) with the damping set from e: T_c scales as 1/sqrt(k)
    EXPECT_NEAR(number(rows.at(name).at("time_step_s")), configured_step / std::sqrt(soft),
                1e-12 * configured_step / std::sqrt(soft))
        << name;
    const toml::table run =
        toml::parse_file((sweep / "cases" / name / "seed1" / "config.toml").string());
    EXPECT_EQ(run["contact"]["normal_stiffness"].value<double>().value(), k * soft) << name;
    EXPECT_EQ(run["contact"]["restitution"].value<double>().value(), e) << name;
  }
}

// accuracy.csv's partition error and noise recomputed from the runs' summary.json: the largest
// difference over the classes of the replicate means, and the largest standard error of it.
TEST(Accuracy, PartitionErrorsAreTheDifferencesOfTheReplicateMeans) {
  const auto rows = accuracy_rows();
  const std::vector<nlohmann::json> reference = summaries("reference");
  ASSERT_EQ(reference.size(), 2u) << "both reference runs reach steady state";
  const std::size_t classes = reference[0]["size_classes"].size();
  int compared = 0;
  for (const auto& [name, row] : rows) {
    const std::vector<nlohmann::json> runs = summaries(name);
    if (runs.empty()) continue;
    double error = 0.0, noise = 0.0;
    for (std::size_t k = 0; k < classes; ++k) {
      const MeanAndError a = mean_of(partition_numbers(runs, k));
      const MeanAndError b = mean_of(partition_numbers(reference, k));
      error = std::max(error, std::abs(a.mean - b.mean));
      noise = std::max(noise, std::sqrt(a.squared_error + b.squared_error));
    }
    EXPECT_NEAR(number(row.at("partition_error")), error, 1e-12) << name;
    if (runs.size() > 1) {
      EXPECT_NEAR(number(row.at("partition_noise")), noise, 1e-12) << name;
    }
    EXPECT_EQ(number(row.at("runs_steady")), double(runs.size())) << name;
    ++compared;
  }
  EXPECT_GE(compared, 14);
  EXPECT_EQ(number(rows.at("reference").at("partition_error")), 0.0);
}

// R_i(x) against the reference's at every bin edge: the largest difference of the means.
TEST(Accuracy, RetainedErrorIsTheLargestDifferenceOfTheMeanCurves) {
  const auto rows = accuracy_rows();
  auto mean_curves = [](const std::string& name) {
    std::map<std::string, std::vector<double>> sum;
    int n = 0;
    for (const auto& seed : fs::directory_iterator(sweep / "cases" / name)) {
      if (!fs::exists(seed.path() / "summary.json")) continue;
      const nlohmann::json s = read_json(seed.path() / "summary.json");
      if (s["status"] != "done" || s["steady_state_reached"] != true) continue;
      ++n;
      for (const auto& [column, values] :
           read_csv(seed.path() / "results" / "residual_mass_flow.csv"))
        if (column.rfind("retained_", 0) == 0 && column != "retained_all") {
          auto& total = sum[column];
          total.resize(values.size(), 0.0);
          for (std::size_t i = 0; i < values.size(); ++i) total[i] += values[i];
        }
    }
    for (auto& [column, total] : sum)
      for (double& v : total) v /= n;
    return sum;
  };
  const auto reference = mean_curves("reference");
  for (const std::string name : {"dt=Tc_10", "soft=0.1", "skin=2mm"}) {
    const auto curves = mean_curves(name);
    double error = 0.0;
    for (const auto& [column, values] : curves)
      for (std::size_t i = 1; i < values.size(); ++i)  // R_i(0) = 1 by definition
        if (std::isfinite(values[i]) && std::isfinite(reference.at(column)[i]))
          error = std::max(error, std::abs(values[i] - reference.at(column)[i]));
    EXPECT_NEAR(number(rows.at(name).at("retained_error")), error, 1e-12) << name;
    EXPECT_GT(error, 0.0) << name << ": another time step or stiffness is another trajectory";
  }
}

TEST(Tune, WritesTheCheapestCompleteCaseWithinTheBudget) {
  const auto rows = accuracy_rows();
  std::string cheapest;
  double best = INFINITY;
  for (const auto& [name, row] : rows)
    if (number(row.at("runs_steady")) == number(row.at("runs")) &&
        number(row.at("partition_error")) <= 0.5 && number(row.at("wall_time_s")) < best) {
      best = number(row.at("wall_time_s"));
      cheapest = name;
    }
  const fs::path out = fresh_output_dir("tune_written");
  const ProcessResult r =
      run_screendem({"tune", section, "--from", sweep.string(), "--budget", "0.5", "--metrics",
                     "partition", "--write", (out / "tuned.toml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cheapest within 0.5: " + cheapest + " "), std::string::npos) << r.output;
  const toml::table tuned = toml::parse_file((out / "tuned.toml").string());
  const toml::table base = toml::parse_file(section);
  EXPECT_EQ(tuned["simulation"]["time_step_fraction"].value<double>().value(),
            number(rows.at(cheapest).at("time_step_fraction")));
  EXPECT_EQ(tuned["contact"]["normal_stiffness"].value<double>().value(),
            base["contact"]["normal_stiffness"].value<double>().value() *
                number(rows.at(cheapest).at("stiffness_factor")));
  // the sweep's shorter runs (--end-time, --set) are not the tuned config's
  EXPECT_EQ(tuned["simulation"]["end_time"].value<double>(),
            base["simulation"]["end_time"].value<double>());
  EXPECT_EQ(tuned["analysis"]["block_duration"].value<double>(),
            base["analysis"]["block_duration"].value<double>());
  EXPECT_EQ(run_screendem({"check", (out / "tuned.toml").string()}).exit_code, 0);
}

TEST(Tune, ABudgetNoCaseMeetsLeavesTheReference) {
  const fs::path out = fresh_output_dir("tune_tiny_budget");
  const ProcessResult r = run_screendem({"tune", section, "--from", sweep.string(), "--budget",
                                         "1e-9", "--write", (out / "t.toml").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("cheapest within 1e-09: reference "), std::string::npos) << r.output;
}

TEST(Tune, RefusesWhatItCannotAnswer) {
  const fs::path empty = fresh_output_dir("tune_no_sweep");
  ProcessResult r = run_screendem({"tune", section, "--from", empty.string(), "--budget", "0.02"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("holds no accuracy sweep; run screendem accuracy"), std::string::npos)
      << r.output;
  r = run_screendem({"tune", section, "--from", sweep.string(), "--budget", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_screendem(
      {"tune", section, "--from", sweep.string(), "--budget", "0.02", "--metrics", "speed"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("'speed' is not a result the sweep compares"), std::string::npos)
      << r.output;
  // a damaged accuracy_sweep.json (the sweep's own file format)
  {
    const fs::path damaged = empty / "damaged_sweep";
    fs::create_directories(damaged);
    fs::copy_file(sweep / "accuracy_study.toml", damaged / "accuracy_study.toml");
    std::ofstream(damaged / "accuracy_sweep.json") << "{\"config\": ";
    r = run_screendem({"tune", section, "--from", damaged.string(), "--budget", "0.02"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("parse error"), std::string::npos) << r.output;
  }
  // the config changed since the sweep: its cases are not this config's
  const fs::path changed = empty / "changed.toml";
  {
    toml::table t = toml::parse_file(section);
    t["contact"].as_table()->insert_or_assign("normal_stiffness", 3.0e4);
    std::ofstream(changed) << t;
  }
  r = run_screendem({"tune", changed.string(), "--from", sweep.string(), "--budget", "0.02"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("changed since the sweep"), std::string::npos) << r.output;
}

TEST(Accuracy, RefusesAConfigWithoutAScreenAndBadOptions) {
  const fs::path out = fresh_output_dir("accuracy_refused");
  ProcessResult r =
      run_screendem({"accuracy", config_path("validation/pile.toml"), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("compares a screen's results; this config has no [screen]"),
            std::string::npos)
      << r.output;
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--replicates", "0"}, {"--budget", "-1"}, {"--end-time", "0"}}) {
    std::vector<std::string> args{"accuracy", section, "--out", out.string()};
    args.insert(args.end(), bad.begin(), bad.end());
    r = run_screendem(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << ": " << r.output;
  }
  r = run_screendem(
      {"accuracy", section, "--out", out.string(), "--set", "screen.aperture=-1", "--dry-run"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("aperture"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace screendem::testing
