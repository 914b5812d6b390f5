// Bad input through the executable (issue 16): the corpus of bad run configs in tests/configs/bad
// (each refused by `check` and by `run` before anything is written, with its message), a config
// path that is a directory, a key too deep for the TOML library, and `check` and `run` counting
// the same steps.

#include <gtest/gtest.h>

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
    const std::string fragment = m[2].str();
    const ProcessResult checked = run_screendem({"check", entry.path().string()});
    EXPECT_EQ(checked.exit_code, code) << entry.path() << "\n" << checked.output;
    EXPECT_NE(checked.output.find(fragment), std::string::npos)
        << entry.path() << ": expected \"" << fragment << "\" in\n"
        << checked.output;
    const fs::path out = fresh_output_dir("bad_config_run");
    const ProcessResult ran = run_screendem({"run", entry.path().string(), "--out", out.string()});
    EXPECT_EQ(ran.exit_code, code) << entry.path() << "\n" << ran.output;
    EXPECT_NE(ran.output.find(fragment), std::string::npos)
        << entry.path() << ": expected \"" << fragment << "\" in\n"
        << ran.output;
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
