// `screendem study` through the executable (issue 14): the tiny 2 x 2 study that a ctest fixture
// ran (tests/studies/tiny.toml): its tables against the runs' own summary.json, a second call runs
// nothing, a study killed mid-run and called again finishes only what is missing with the same
// bits, the benchmark holds every model for every run, --slurm, --dry-run, a failing case, the
// replicate means, P = 2 ranks per run, and the corpus of bad study files (exit 2 before any run).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <thread>
#include <tuple>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

namespace fs = std::filesystem;

const fs::path tiny_output = SCREENDEM_STUDY_TINY_OUTPUT;

std::string study_file(const std::string& name) {
  return std::string(SCREENDEM_SOURCE_DIR) + "/tests/studies/" + name;
}

// A CSV file as rows of named text cells (quoted cells may hold commas).
std::vector<std::map<std::string, std::string>> read_rows(const fs::path& path) {
  std::ifstream in(path);
  auto split = [](const std::string& line) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t k = 0; k < line.size(); ++k) {
      const char c = line[k];
      if (quoted && c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cells.back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.emplace_back();
      } else {
        cells.back() += c;
      }
    }
    return cells;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    EXPECT_EQ(cells.size(), names.size()) << path << ": " << line;
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k) row[names[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

double number(const std::string& cell) {
  return cell == "nan" ? std::nan("") : std::stod(cell);
}

double json_number(const nlohmann::json& j) {
  return j.is_null() ? std::nan("") : j.get<double>();
}

void expect_same(double expected, double actual, const std::string& what) {
  if (std::isnan(expected))
    EXPECT_TRUE(std::isnan(actual)) << what;
  else
    EXPECT_EQ(expected, actual) << what;
}

// run folder of each (case, seed) from the study's manifest
std::map<std::pair<std::string, std::string>, fs::path> run_dirs(const fs::path& study) {
  std::map<std::pair<std::string, std::string>, fs::path> dirs;
  const nlohmann::json manifest = read_json(study / "study.json");
  for (const auto& r : manifest["runs"])
    dirs[{r["case"].get<std::string>(), r["seed"].get<std::string>()}] =
        study / r["dir"].get<std::string>();
  return dirs;
}

std::string class_label(double d) {
  // as the results name them: the diameter in mm, shortest form
  std::ostringstream s;
  s << d * 1000.0 << "mm";
  return s.str();
}

TEST(Study, TinyTableRowsAreTheRunsOwnSummaries) {
  const auto rows = read_rows(tiny_output / "study.csv");
  ASSERT_EQ(rows.size(), 4u);
  const auto dirs = run_dirs(tiny_output);
  std::set<std::pair<std::string, std::string>> values;
  for (const auto& row : rows) {
    SCOPED_TRACE(row.at("case"));
    EXPECT_EQ(row.at("status"), "done");
    const fs::path dir = dirs.at({row.at("case"), row.at("seed")});
    const nlohmann::json s = read_json(dir / "summary.json");
    EXPECT_EQ(s["status"], "done");
    EXPECT_EQ(row.at("seed"), "7");  // the base's seed: no replicates
    values.insert({row.at("screen.vibration.frequency"), row.at("feed.mass_flow_rate")});
    // the varied values are those the run ran with
    const std::string config = file_text(dir / "config.toml");
    EXPECT_NE(config.find("frequency = " + row.at("screen.vibration.frequency")),
              std::string::npos);
    EXPECT_EQ(number(row.at("steady_state_reached")),
              s["steady_state_reached"].get<bool>() ? 1 : 0);
    for (const char* key : {"cut_size_d50_m", "imperfection", "ecart_probable_m", "particles_final",
                            "steps", "wall_time_s", "particle_steps_per_second", "mass_fed_kg"})
      expect_same(json_number(s[key]), number(row.at(key)), key);
    ASSERT_EQ(s["size_classes"].size(), 3u);
    for (const auto& c : s["size_classes"]) {
      const std::string label = class_label(c["diameter_m"].get<double>());
      for (const char* key :
           {"partition_number", "partition_spread", "retained_at_end", "retained_at_end_spread",
            "transport_velocity_m_s", "transport_velocity_spread_m_s", "residence_time_s",
            "residence_underflow_s", "residence_underflow_spread_s", "residence_overflow_s",
            "residence_overflow_spread_s"})
        expect_same(json_number(c[key]), number(row.at(std::string(key) + "_" + label)),
                    std::string(key) + "_" + label);
    }
    // the physics under the table: 7.5 mm spheres cannot pass 6 mm apertures, 4 mm ones do
    EXPECT_EQ(number(row.at("underflow_kg_7.5mm")), 0.0);
    EXPECT_GT(number(row.at("underflow_kg_4mm")), 0.0);
  }
  // the grid: every combination once
  EXPECT_EQ(values, (std::set<std::pair<std::string, std::string>>{
                        {"15", "0.1"}, {"15", "0.15"}, {"18", "0.1"}, {"18", "0.15"}}));
}

TEST(Study, TinyBenchmarkHoldsEveryModelForEveryRun) {
  const auto scores = read_rows(tiny_output / "benchmark.csv");
  std::set<std::string> cases, models;
  std::map<std::string, int> per_model;
  for (const auto& r : scores) {
    cases.insert(r.at("case"));
    models.insert(r.at("family") + " " + r.at("model"));
    ++per_model[r.at("family") + " " + r.at("model")];
  }
  EXPECT_EQ(cases.size(), 4u);
  for (const char* m :
       {"spatial K1", "spatial K2", "spatial K3", "spatial K4", "spatial K7", "spatial K1s",
        "spatial K2s", "spatial K4s", "separation S1", "separation S2", "separation S3",
        "separation S4", "separation S6", "separation S8", "separation S9", "separation S10"}) {
    EXPECT_TRUE(models.count(m)) << m;
    EXPECT_EQ(per_model[m], 4) << m;
  }
  EXPECT_EQ(scores.size(), 4u * 16u);
  // each run's scores are those its own fit.json holds
  const auto dirs = run_dirs(tiny_output);
  for (const auto& r : scores) {
    if (r.at("family") != "spatial") continue;
    const nlohmann::json fit = read_json(dirs.at({r.at("case"), r.at("seed")}) / "fit.json");
    for (const auto& m : fit["spatial"])
      if (m["key"] == r.at("model") && m["fitted"].get<bool>()) {
        EXPECT_NEAR(json_number(m["rmse"]), number(r.at("rmse")),
                    1e-12 * std::max(1.0, number(r.at("rmse"))))
            << r.at("case") << " " << r.at("model");
      }
  }
  const auto summary = read_rows(tiny_output / "benchmark_summary.csv");
  ASSERT_EQ(summary.size(), 16u);
  double best_spatial = 0.0;
  for (const auto& s : summary) {
    EXPECT_EQ(number(s.at("runs")), 4.0) << s.at("model");
    if (s.at("family") == "spatial") best_spatial += number(s.at("best_by_rmse"));
    if (!std::isnan(number(s.at("median_rmse")))) {
      EXPECT_LE(number(s.at("median_rmse")), number(s.at("worst_rmse"))) << s.at("model");
    }
  }
  EXPECT_EQ(best_spatial, 4.0);  // one best spatial model per run
  // split by each varied key's two values
  EXPECT_EQ(read_rows(tiny_output / "benchmark_by_parameter.csv").size(), 2u * 2u * 16u);
}

TEST(Study, SecondCallRunsNothing) {
  std::map<fs::path, std::string> before;
  for (const auto& [key, dir] : run_dirs(tiny_output))
    before[dir] = file_text(dir / "summary.json");
  const ProcessResult r =
      run_screendem({"study", study_file("tiny.toml"), "--out", tiny_output.string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4 runs, 4 done before, 0 to run"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("started"), std::string::npos) << r.output;
  for (const auto& [dir, text] : before) EXPECT_EQ(file_text(dir / "summary.json"), text) << dir;
}

TEST(Study, KilledMidRunAndCalledAgainFinishesOnlyWhatIsMissing) {
  const fs::path out = fresh_output_dir("study_killed");
  const std::string file = study_file("tiny.toml");
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // its own group: the kill takes the study and its runs
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(SCREENDEM_EXECUTABLE, SCREENDEM_EXECUTABLE, "study", file.c_str(), "--out", out.c_str(),
          "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  // wait until the second run has a checkpoint but no summary: killed in the middle of a run
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  fs::path killed;
  while (killed.empty() && std::chrono::steady_clock::now() < deadline) {
    int finished = 0;
    fs::path candidate;
    if (fs::exists(out / "cases"))
      for (const auto& d : fs::directory_iterator(out / "cases")) {
        if (fs::exists(d.path() / "summary.json"))
          ++finished;
        else if (fs::exists(d.path() / "checkpoint.h5"))
          candidate = d.path();
      }
    if (finished >= 1 && !candidate.empty()) killed = candidate;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_FALSE(killed.empty()) << "the study never reached its second run";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the run itself is gone too
  ASSERT_FALSE(fs::exists(killed / "summary.json"));
  std::map<fs::path, std::string> finished_before;
  for (const auto& d : fs::directory_iterator(out / "cases"))
    if (fs::exists(d.path() / "summary.json"))
      finished_before[d.path()] = file_text(d.path() / "summary.json");

  const ProcessResult again = run_screendem({"study", file, "--out", out.string()});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find(killed.filename().string() + " continues from its checkpoint"),
            std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find(std::to_string(4 - finished_before.size()) + " to run"),
            std::string::npos)
      << again.output;
  // the finished runs were not run again; every run has the bits of the uninterrupted study
  for (const auto& [dir, text] : finished_before) EXPECT_EQ(file_text(dir / "summary.json"), text);
  EXPECT_FALSE(read_json(killed / "summary.json")["restarted_from"].is_null());
  for (const auto& d : fs::directory_iterator(out / "cases")) {
    const auto reference = read_json(tiny_output / "cases" / d.path().filename() / "summary.json");
    EXPECT_EQ(read_json(d.path() / "summary.json")["state_digest"], reference["state_digest"])
        << d.path();
  }
  const auto rows = read_rows(out / "study.csv"), reference = read_rows(tiny_output / "study.csv");
  ASSERT_EQ(rows.size(), reference.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (const char* key : {"case", "cut_size_d50_m", "partition_number_4mm",
                            "partition_number_5.5mm", "transport_velocity_m_s_4mm"})
      EXPECT_EQ(rows[k].at(key), reference[k].at(key)) << key;
}

TEST(Study, ReplicateMeansAFailingCaseAndOneAtATime) {
  const fs::path out = fresh_output_dir("study_replicates");
  const ProcessResult r =
      run_screendem({"study", study_file("replicates.toml"), "--out", out.string()});
  // one case fails (exit 3): it is reported, the others finish, the study says not all did
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("shot_into_the_plate (seed 1) failed (exit 3): screendem: numerical "
                          "failure at step"),
            std::string::npos)
      << r.output;
  const auto rows = read_rows(out / "study.csv");
  // one at a time: the base (15 Hz is the base's value, not run twice), 18 Hz, and the explicit
  // case
  std::map<std::string, std::vector<std::map<std::string, std::string>>> by_case;
  for (const auto& row : rows) by_case[row.at("case")].push_back(row);
  ASSERT_EQ(by_case.size(), 3u);
  ASSERT_EQ(by_case["base"].size(), 2u);
  ASSERT_EQ(by_case["frequency=18"].size(), 2u);
  for (const auto& row : by_case["shot_into_the_plate"])
    EXPECT_EQ(row.at("status").rfind("failed: numerical failure at step", 0), 0u)
        << row.at("status");
  EXPECT_EQ(by_case["base"][0].at("screen.vibration.frequency"), "15");
  EXPECT_EQ(by_case["frequency=18"][0].at("screen.vibration.frequency"), "18");
  // seeds 1 and 2 are different runs
  EXPECT_EQ(by_case["base"][0].at("seed"), "1");
  EXPECT_EQ(by_case["base"][1].at("seed"), "2");
  EXPECT_NE(by_case["base"][0].at("particles_final") + by_case["base"][0].at("mass_underflow_kg"),
            by_case["base"][1].at("particles_final") + by_case["base"][1].at("mass_underflow_kg"));
  // the case table: means and sample spreads of the two seeds
  for (const auto& c : read_rows(out / "study_cases.csv")) {
    SCOPED_TRACE(c.at("case"));
    if (c.at("case") == "shot_into_the_plate") {
      EXPECT_EQ(number(c.at("runs_done")), 0.0);
      EXPECT_TRUE(std::isnan(number(c.at("partition_number_4mm_mean"))));
      continue;
    }
    EXPECT_EQ(number(c.at("runs_steady")), 2.0);
    for (const char* key : {"partition_number_4mm", "partition_number_5.5mm", "cut_size_d50_m",
                            "transport_velocity_m_s_4mm", "residence_overflow_s_7.5mm"}) {
      const double a = number(by_case[c.at("case")][0].at(key)),
                   b = number(by_case[c.at("case")][1].at(key));
      if (std::isnan(a) || std::isnan(b)) continue;
      EXPECT_NEAR(number(c.at(std::string(key) + "_mean")), 0.5 * (a + b), 1e-12 * std::fabs(a + b))
          << key;
      EXPECT_NEAR(number(c.at(std::string(key) + "_spread")), std::fabs(a - b) / std::sqrt(2.0),
                  1e-12 * std::max(std::fabs(a - b), 1e-300))
          << key;
    }
  }
  // the benchmark leaves the failed runs out and says nothing of them as fitted
  for (const auto& b : read_rows(out / "benchmark.csv"))
    EXPECT_NE(b.at("case"), "shot_into_the_plate");
}

TEST(Study, ARunNotAtSteadyStateIsFlaggedInEveryTableAndLeftOutOfTheMeans) {
  const fs::path out = fresh_output_dir("study_unsteady");
  const ProcessResult r =
      run_screendem({"study", study_file("unsteady.toml"), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("filling: did not reach steady state"), std::string::npos) << r.output;
  const auto runs = read_rows(out / "study.csv");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].at("status"), "done");
  EXPECT_EQ(number(runs[0].at("steady_state_reached")), 0.0);
  EXPECT_FALSE(std::isnan(number(runs[0].at("partition_number_4mm"))));  // measured, but flagged
  const auto cases = read_rows(out / "study_cases.csv");
  EXPECT_EQ(number(cases[0].at("runs_done")), 1.0);
  EXPECT_EQ(number(cases[0].at("runs_steady")), 0.0);
  EXPECT_TRUE(std::isnan(number(cases[0].at("partition_number_4mm_mean"))));
  for (const auto& b : read_rows(out / "benchmark.csv")) EXPECT_EQ(number(b.at("steady")), 0.0);
  for (const auto& s : read_rows(out / "benchmark_summary.csv")) {
    EXPECT_EQ(number(s.at("runs")), 0.0) << s.at("model");
    EXPECT_TRUE(std::isnan(number(s.at("median_rmse")))) << s.at("model");
  }
  EXPECT_FALSE(read_json(out / "study.json")["runs"][0]["steady"].get<bool>());
}

TEST(Study, DryRunPrintsEveryRunAndItsCostAndWritesNothing) {
  const fs::path out = fs::path(SCREENDEM_TEST_OUTPUT_DIR) / "study_dry_run";
  fs::remove_all(out);
  const ProcessResult r =
      run_screendem({"study", study_file("replicates.toml"), "--out", out.string(), "--dry-run"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(r.output.find("3 cases, 6 runs"), std::string::npos) << r.output;
  for (const char* c : {"base", "frequency=18", "shot_into_the_plate"})
    EXPECT_NE(r.output.find(c), std::string::npos) << c;
  // the particle-steps of each run are those `check` estimates for its config
  const ProcessResult check =
      run_screendem({"check", config_path("validation/screen_section.toml"), "--json", "--set",
                     "simulation.end_time=0.6", "--set", "screen.vibration.frequency=18.0"});
  ASSERT_EQ(check.exit_code, 0) << check.output;
  const double estimate = nlohmann::json::parse(check.output)["particle_steps"].get<double>();
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", estimate);
  EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
}

TEST(Study, SlurmScriptNamesEveryRun) {
  const fs::path out = fresh_output_dir("study_slurm");
  const fs::path script = out / "study.sbatch";
  const ProcessResult r =
      run_screendem({"study", study_file("tiny.toml"), "--out", (out / "tiny").string(), "--slurm",
                     script.string(), "--ranks", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = file_text(script);
  EXPECT_NE(text.find("#SBATCH --array=0-3"), std::string::npos) << text;
  EXPECT_NE(text.find("srun -n 2 "), std::string::npos) << text;
  for (const char* c : {"frequency=15_mass_flow_rate=0.1", "frequency=15_mass_flow_rate=0.15",
                        "frequency=18_mass_flow_rate=0.1", "frequency=18_mass_flow_rate=0.15"}) {
    EXPECT_NE(text.find(fs::absolute(out / "tiny" / "cases" / c).string() + "'"), std::string::npos)
        << c;
    // every task's config is there to run
    EXPECT_TRUE(fs::exists(out / "tiny" / "cases" / c / "case.toml")) << c;
  }
  EXPECT_EQ(std::system(("bash -n '" + script.string() + "'").c_str()), 0);
  // nothing ran: --collect finds no finished run and says so in its exit code
  const ProcessResult collect = run_screendem(
      {"study", study_file("tiny.toml"), "--out", (out / "tiny").string(), "--collect"});
  EXPECT_EQ(collect.exit_code, 4) << collect.output;
  for (const auto& row : read_rows(out / "tiny" / "study.csv"))
    EXPECT_EQ(row.at("status"), "not run");
}

TEST(Study, TwoRanksPerRunGiveTheSameBits) {
  const fs::path out = fresh_output_dir("study_ranks");
  const ProcessResult r = run_screendem(
      {"study", study_file("ranks.toml"), "--out", out.string(), "--ranks", "2", "--jobs", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string name = "frequency=15_mass_flow_rate=0.1";
  const auto two = read_json(out / "cases" / name / "summary.json");
  EXPECT_EQ(two["ranks"], 2);
  EXPECT_EQ(two["state_digest"],
            read_json(tiny_output / "cases" / name / "summary.json")["state_digest"]);
}

TEST(Study, BadCommandLineValuesAreRefusedBeforeAnything) {
  const fs::path out = fs::path(SCREENDEM_TEST_OUTPUT_DIR) / "study_bad_options";
  fs::remove_all(out);
  for (const auto& [option, value, message] :
       {std::tuple{"--ranks", "0", "--ranks and --jobs must be >= 1"},
        std::tuple{"--jobs", "0", "--ranks and --jobs must be >= 1"},
        std::tuple{"--fit-length", "-0.1", "--fit-length must be a length in m > 0"},
        std::tuple{"--jobs", "two", "--jobs"}}) {
    const ProcessResult r =
        run_screendem({"study", study_file("tiny.toml"), "--out", out.string(), option, value});
    EXPECT_EQ(r.exit_code, 2) << option << " " << value << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << option;
  }
}

TEST(Study, BadStudyFilesFailBeforeAnyRunWithTheirLine) {
  // each file of the corpus says on its first line: # expect: exit N, "message fragment"
  const std::regex expect(R"(# expect: exit (\d+), "(.*)\"$)");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(study_file("bad"))) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(first, m, expect)) << entry.path() << ": " << first;
    std::string fragment = std::regex_replace(m[2].str(), std::regex(R"(\\")"), "\"");
    const fs::path out = fs::path(SCREENDEM_TEST_OUTPUT_DIR) / "study_bad";
    fs::remove_all(out);
    const ProcessResult r = run_screendem({"study", entry.path().string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, std::stoi(m[1].str())) << entry.path() << "\n" << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos)
        << entry.path() << ": expected \"" << fragment << "\" in\n"
        << r.output;
    EXPECT_FALSE(fs::exists(out)) << entry.path() << ": something was written";
    ++files;
  }
  EXPECT_GE(files, 10);
}

}  // namespace
}  // namespace screendem::testing
