// Bad input through the executable (issue 16): the corpus of bad run configs in tests/configs/bad
// (each refused by `check` and by `run` before anything is written, with its message), a config
// path that is a directory, a key too deep for the TOML library, and `check` and `run` counting
// the same steps.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <regex>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

namespace fs = std::filesystem;

const fs::path corpus = fs::path(SCREENDEM_SOURCE_DIR) / "tests" / "configs" / "bad";

TEST(BadConfigs, EveryFileOfTheCorpusIsRefusedByCheckAndByRunWithItsMessage) {
  // each file says on its first line: # expect: exit N, "message fragment"
  const std::regex expect(R"(# expect: exit (\d+), "(.*)\"$)");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(first, m, expect)) << entry.path() << ": " << first;
    const int code = std::stoi(m[1].str());
    const std::string fragment = std::regex_replace(m[2].str(), std::regex(R"(\\")"), "\"");
    auto expect_refused = [&](const ProcessResult& r, const std::string& how) {
      EXPECT_EQ(r.exit_code, code) << entry.path() << " (" << how << ")\n" << r.output;
      EXPECT_NE(r.output.find(fragment), std::string::npos)
          << entry.path() << " (" << how << "): expected \"" << fragment << "\" in\n"
          << r.output;
    };
    expect_refused(run_screendem({"check", entry.path().string()}), "check");
    // run, and run at 2 ranks (where the particle at fault may be another rank's)
    const fs::path out = fresh_output_dir("bad_config_run");
    const std::vector<std::string> run{"run", entry.path().string(), "--out", out.string()};
    expect_refused(run_screendem(run), "run");
    expect_refused(run_screendem_ranks(2, run), "run at 2 ranks");
    EXPECT_TRUE(fs::is_empty(out)) << entry.path() << ": something was written";
    ++files;
  }
  EXPECT_GE(files, 6);
}

TEST(BadConfigs, ADirectoryIsNotAConfig) {
  const fs::path dir = fresh_output_dir("config_is_a_directory");
  const ProcessResult r = run_screendem({"check", dir.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(dir.string() + ": is a directory; a TOML file is needed"),
            std::string::npos)
      << r.output;
}

// The TOML library recurses per part of a dotted key: 50,000 parts overflowed its stack (SIGSEGV).
TEST(BadConfigs, AKeyOfFiftyThousandPartsIsRefusedNotACrash) {
  const fs::path dir = fresh_output_dir("deep_key");
  for (const char* form : {"key", "header"}) {
    std::string key = "a";
    for (int k = 1; k < 50000; ++k) key += ".a";
    const fs::path file = dir / (std::string(form) + ".toml");
    std::ofstream(file) << "[simulation]\nend_time = 1.0\n"
                        << (std::string(form) == "key" ? key + " = 1\n" : "[" + key + "]\n");
    const ProcessResult r = run_screendem({"check", file.string()});
    EXPECT_EQ(r.exit_code, 2) << form << ": " << r.output.substr(0, 300);
    EXPECT_NE(r.output.find(":3:1: a key of 50000 dotted parts; allowed: at most 1000"),
              std::string::npos)
        << r.output.substr(0, 300);
  }
}

// An overlap at the start was an internal error (exit 1) after `check` called the config valid:
// the corpus has two at one point, one behind a wall and a lattice cut by a wall; here a sphere
// placed on a wire of the deck.
TEST(InitialOverlap, ASphereOnAWireIsRefusedByCheckAndByRunBeforeTheFirstStep) {
  const std::string on_wire =
      "particles=[{position=[0.05, 0.0, 0.0], radius=0.002, material=\"glass\"}]";
  const std::string config = config_path("validation/screen_section.toml");
  const ProcessResult checked = run_screendem({"check", config, "--set", on_wire});
  EXPECT_EQ(checked.exit_code, 2) << checked.output;
  const fs::path out = fresh_output_dir("sphere_on_wire");
  const ProcessResult ran = run_screendem({"run", config, "--out", out.string(), "--set", on_wire});
  EXPECT_EQ(ran.exit_code, 2) << ran.output;
  for (const ProcessResult* r : {&checked, &ran})
    EXPECT_NE(r->output.find("at the start, before the first step: particle 0 ([[particles]] "
                             "entry 0) overlaps the deck's wires or feed plate"),
              std::string::npos)
        << r->output;
  EXPECT_TRUE(fs::is_empty(out));
}

// Values that made a run meaningless ran anyway (issue 16 item 4): each is refused now.
TEST(MeaninglessValues, AreRefusedBeforeTheFirstStep) {
  const std::string n3 = config_path("validation/N3.toml");
  const std::string section = config_path("validation/screen_section.toml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{n3, "--end-time", "inf"}, "--end-time inf: must be a finite time >= 0 s"},
      {{n3, "--set", "simulation.time_step=1e-21"},
       "simulation.time_step = 1e-21 s would take 3e+17 steps to simulation.end_time = 0.0003 s; "
       "allowed: at most 1e+15 steps"},
      {{n3, "--set", "contact.normal_stiffness=1e-308"},
       "is longer than simulation.end_time = 0.0003 s: the run would be one step"},
      {{section, "--set", "contact.normal_stiffness=0.01"},
       "resolves a period of the deck's vibration (15 Hz) by"},
      {{section, "--set", "analysis.steady_state=5.0"},
       "analysis.steady_state: 5 s is not before simulation.end_time = 4 s"},
      {{section, "--set", "screen.periodic_width=false", "--set", "screen.width=0.006"},
       "screen.width: is 0.006 m, narrower than one pitch"},
  };
  for (const auto& [args, message] : cases) {
    const fs::path out = fresh_output_dir("meaningless");
    std::vector<std::string> run{"run"};
    run.insert(run.end(), args.begin(), args.end());
    run.insert(run.end(), {"--out", out.string()});
    const ProcessResult r = run_screendem(run);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_TRUE(fs::is_empty(out)) << args.back();
  }
}

TEST(MeaninglessValues, ARestartThatWouldEndBeforeItsCheckpointIsRefused) {
  const std::string n3 = config_path("validation/N3.toml");
  const fs::path first = fresh_output_dir("restart_before_first");
  ASSERT_EQ(run_screendem({"run", n3, "--out", first.string(), "--quiet"}).exit_code, 0);
  const fs::path again = fresh_output_dir("restart_before_again");
  const ProcessResult r = run_screendem({"run", n3, "--out", again.string(), "--end-time", "1e-4",
                                         "--restart", (first / "checkpoint.h5").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("after simulation.end_time = 0.0001 s; give a later --end-time"),
            std::string::npos)
      << r.output;
}

// 8 bytes flipped inside the particle data of a checkpoint gave exit 0 and another final state
// (issue 16 item 6): every dataset carries a checksum and a damaged one is refused, naming it.
TEST(DamagedCheckpoint, IsRefusedNamingTheDataset) {
  const std::string n3 = config_path("validation/N3.toml");
  const fs::path first = fresh_output_dir("damaged_checkpoint");
  // zero steps: the checkpoint holds the particle as placed, z = r = 0.0025 m, in binary
  ASSERT_EQ(
      run_screendem({"run", n3, "--out", first.string(), "--end-time", "0", "--quiet"}).exit_code,
      0);
  std::string bytes = file_text(first / "checkpoint.h5");
  const double placed = 0.0025;
  const std::string pattern(reinterpret_cast<const char*>(&placed), sizeof placed);
  const std::size_t at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos) << "the particle's position is not in the checkpoint";
  for (std::size_t k = 0; k < 8; ++k) bytes[at + k] = static_cast<char>(~bytes[at + k]);
  const fs::path damaged = first / "damaged.h5";
  std::ofstream(damaged, std::ios::binary) << bytes;

  const fs::path good_out = fresh_output_dir("damaged_checkpoint_good");
  EXPECT_EQ(run_screendem({"run", n3, "--out", good_out.string(), "--quiet", "--restart",
                           (first / "checkpoint.h5").string()})
                .exit_code,
            0);
  const fs::path out = fresh_output_dir("damaged_checkpoint_restart");
  const ProcessResult r =
      run_screendem({"run", n3, "--out", out.string(), "--restart", damaged.string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("damaged.h5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fails its checksum: the file is damaged"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "final_state.csv"));
}

// A second run into the same --out left the first run's files beside its own (issue 16 item 8).
TEST(OutputFolder, ARunOwnsItsFolder) {
  const std::string n3 = config_path("validation/N3.toml");
  const fs::path out = fresh_output_dir("output_folder_owned");
  ASSERT_EQ(run_screendem({"run", n3, "--out", out.string(), "--quiet"}).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "trace.csv"));
  // the same scene again, shorter and without a trace: nothing of the first run stays
  ASSERT_EQ(run_screendem({"run", n3, "--out", out.string(), "--quiet", "--end-time", "1e-4",
                           "--set", "output.trace_interval=0"})
                .exit_code,
            0);
  EXPECT_FALSE(fs::exists(out / "trace.csv"));
  EXPECT_NEAR(read_json(out / "summary.json")["sim_time_s"].get<double>(), 1e-4, 1e-5);
  // another scene: refused, unless --overwrite
  const std::string p4 = config_path("validation/P4.toml");
  const ProcessResult refused = run_screendem({"run", p4, "--out", out.string(), "--quiet"});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("holds the results of a run of another configuration"),
            std::string::npos)
      << refused.output;
  EXPECT_EQ(run_screendem(
                {"run", p4, "--out", out.string(), "--quiet", "--overwrite", "--end-time", "0.01"})
                .exit_code,
            0);
}

// Sizes were allocated before they were checked: std::bad_alloc after seconds (issue 16 item 3).
TEST(TooLarge, IsRefusedBeforeAllocatingNamingTheKey) {
  const std::string pile = config_path("validation/pile.toml");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{pile, "--set", "lattices.0.counts=[1000, 1000, 1000]", "--set",
        "domain.upper=[5.0, 5.0, 5.0]"},
       "pile.toml:44:1: the scene needs about"},
      {{config_path("shapes/rod.toml"), "--set", "shapes.0.count=1000000000"},
       "shapes.count: is 1000000000; allowed: 2 to 1000 spheres"},
      {{config_path("validation/screen_section.toml"), "--set", "analysis.bins=1000000000"},
       "analysis.bins: is 1000000000; allowed: 0 (one per pitch) to 1000000"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> check{"check"};
    check.insert(check.end(), args.begin(), args.end());
    const ProcessResult r = run_screendem(check);
    EXPECT_EQ(r.exit_code, 2) << args[2] << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
}

// "auto" with a documented time_step_fraction (0.6, 1) or an extreme restitution picked a step
// it then refused, blaming time_step (issue 16 item 5): "auto" is always stable now.
TEST(AutomaticStep, AboveTheStabilityLimitIsCappedAndSaysSo) {
  const std::string n3 = config_path("validation/N3.toml");
  for (const char* set : {"simulation.time_step_fraction=0.6", "simulation.time_step_fraction=1",
                          "contact.restitution=0.001"}) {
    const std::vector<std::string> more =
        std::string(set).find("restitution") != std::string::npos
            ? std::vector<std::string>{"--set", "simulation.time_step_fraction=0.5"}
            : std::vector<std::string>{};
    std::vector<std::string> check{"check", n3, "--json", "--set", set};
    check.insert(check.end(), more.begin(), more.end());
    const ProcessResult checked = run_screendem(check);
    ASSERT_EQ(checked.exit_code, 0) << set << ": " << checked.output;
    const auto j = nlohmann::json::parse(checked.output);
    EXPECT_TRUE(j["time_step_capped"].get<bool>()) << set;
    EXPECT_EQ(j["time_step_s"].get<double>(), 0.9 * j["stability_limit_s"].get<double>()) << set;
    const fs::path out = fresh_output_dir("auto_capped");
    std::vector<std::string> run{"run", n3, "--out", out.string(), "--quiet", "--set", set};
    run.insert(run.end(), more.begin(), more.end());
    const ProcessResult ran = run_screendem(run);
    EXPECT_EQ(ran.exit_code, 0) << set << ": " << ran.output;
    EXPECT_NE(ran.output.find("it is capped at 0.9 of it"), std::string::npos) << ran.output;
  }
}

// A full disk crashed the program (SIGSEGV closing the HDF5 file after a failed flush), left
// .tmp files and said "failed" without the reason (issue 16 item 1). Injected here with a file
// size limit (ulimit -f, SIGXFSZ ignored: a write past it fails with EFBIG), set in each rank's
// process (under mpiexec, whose own files must not hit it).
ProcessResult run_with_file_size_limit(int kilobytes, int ranks,
                                       const std::vector<std::string>& arguments) {
  std::string command;
  if (ranks > 1)
    command = std::string(SCREENDEM_MPIEXEC) + " --oversubscribe" +
              (geteuid() == 0 ? " --allow-run-as-root" : "") + " -n " + std::to_string(ranks) + " ";
  command += "bash -c 'trap \"\" XFSZ; ulimit -f " + std::to_string(kilobytes) +
             "; exec \"$0\" \"$@\"' '" + std::string(SCREENDEM_EXECUTABLE) + "'";
  for (const auto& a : arguments) command += " '" + a + "'";
  command += " 2>&1";
  ProcessResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

// The section's checkpoints grow with the bed: 84 kB at 0.05 s, 137 kB at 0.1 s, 215 kB at
// 0.15 s, so that under a 200 kB limit the third fails and the second is kept, at any rank count.
void expect_full_disk_survived(int ranks) {
  const fs::path out = fresh_output_dir("full_disk_" + std::to_string(ranks));
  const std::string section = config_path("validation/screen_section.toml");
  const ProcessResult r =
      run_with_file_size_limit(200, ranks,
                               {"run", section, "--out", out.string(), "--quiet", "--end-time",
                                "0.6", "--set", "output.checkpoint_interval=0.05"});
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("checkpoint.h5 failed: File too large; the run stops at step"),
            std::string::npos)
      << r.output;
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path() << " was left behind";
  EXPECT_NE(read_json(out / "summary.json")["status"].get<std::string>().find("output failed"),
            std::string::npos);
  // the last checkpoint that fitted is whole: the run continues from it
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  const fs::path again = fresh_output_dir("full_disk_continued_" + std::to_string(ranks));
  const std::vector<std::string> restart{
      "run",          section,     "--out",
      again.string(), "--quiet",   "--end-time",
      "0.6",          "--restart", (out / "checkpoint.h5").string()};
  const ProcessResult continued =
      ranks > 1 ? run_screendem_ranks(ranks, restart) : run_screendem(restart);
  EXPECT_EQ(continued.exit_code, 0) << continued.output;
}

TEST(FullDisk, AFailedWriteStopsTheRunWithItsReasonKeepingTheLastCheckpoint) {
  expect_full_disk_survived(1);
}

TEST(FullDisk, AFailedWriteStopsEveryRankWithExit5) {
  expect_full_disk_survived(2);
}

// `check` said one step fewer than `run` takes where the end time is not a whole number of steps.
TEST(CheckAndRun, CountTheSameSteps) {
  for (const char* end : {"3.0e-4", "3.01e-4", "1e-3"}) {
    const std::string config = config_path("validation/N3.toml");
    const ProcessResult checked = run_screendem(
        {"check", config, "--json", "--set", std::string("simulation.end_time=") + end});
    ASSERT_EQ(checked.exit_code, 0) << checked.output;
    const fs::path out = fresh_output_dir("check_and_run_steps");
    const ProcessResult ran = run_screendem({"run", config, "--out", out.string(), "--quiet",
                                             "--set", std::string("simulation.end_time=") + end,
                                             "--set", "output.trace_interval=0"});
    ASSERT_EQ(ran.exit_code, 0) << ran.output;
    EXPECT_EQ(nlohmann::json::parse(checked.output)["steps"].get<double>(),
              read_json(out / "summary.json")["steps"].get<double>())
        << "end time " << end;
  }
}

}  // namespace
}  // namespace screendem::testing
