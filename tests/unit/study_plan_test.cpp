// The study file in-process (study/study_plan.hpp): grid and one-at-a-time expansion and their
// case names, explicit cases, replicate seeds and folders, and the run configs with the study's
// values moved in, so that a message about one names the study file's line.

#include "study/study_plan.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "io/config_error.hpp"
#include "io/scene_config.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

// In a folder of its own per study file: ctest runs the tests of this file at once, and one
// rewriting base.toml while another reads it made them flaky.
fs::path write_study(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("screendem_study_plan_test_" + fs::path(name).stem().string());
  fs::create_directories(dir);
  std::ofstream(dir / "base.toml") << "[simulation]\nend_time = 1.0\nseed = 3\n"
                                      "[[materials]]\nname = \"glass\"\ndensity = 2500.0\n"
                                      "[contact]\nnormal_stiffness = 1e5\nrestitution = 0.5\n"
                                      "[domain]\nlower = [0, 0, 0]\nupper = [1, 1, 1]\n"
                                      "[[particles]]\nposition = [0.5, 0.5, 0.5]\nradius = 0.01\n";
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::vector<std::string> names(const StudyPlan& plan) {
  std::vector<std::string> n;
  for (const auto& c : plan.cases) n.push_back(c.name);
  return n;
}

// replace = { "a.b" = { ... } } replaces the table a.b whole (a circular stroke has none of the
// linear stroke's keys), then the case's set changes keys inside it
TEST(StudyPlan, ACaseReplacesATableWhole) {
  const StudyPlan plan = read_study(write_study("replace.toml", R"(base = "base.toml"
[[cases]]
name = "soft"
replace = { "contact" = { normal_stiffness = 1e4 } }
set = { contact.friction = 0.3 }
)"),
                                    std::nullopt);
  const toml::table config = case_config(plan, study_runs(plan).at(0));
  EXPECT_EQ(config.at_path("contact.normal_stiffness").value<double>(), 1e4);
  EXPECT_EQ(config.at_path("contact.friction").value<double>(), 0.3);
  EXPECT_FALSE(config.at_path("contact.restitution"));  // the base's, gone with its table
  // a value that is not a table, named at its file:line:column
  try {
    read_study(write_study("replace_value.toml", R"(base = "base.toml"
[[cases]]
name = "bad"
replace = { "contact.restitution" = 0.3 }
)"),
               std::nullopt);
    ADD_FAILURE() << "replace = { key = value } was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("replace_value.toml:4:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be a table"), std::string::npos) << e.what();
  }
}

TEST(StudyPlan, AGridHasEveryCombinationTheLastKeyFastest) {
  const StudyPlan plan = read_study(write_study("grid.toml", R"(base = "base.toml"
[[vary]]
key = "contact.restitution"
values = [0.5, 0.7]
[[vary]]
key = "particles.0.radius"
values = [0.01, 0.02, 0.03]
)"),
                                    std::nullopt);
  EXPECT_EQ(names(plan), (std::vector<std::string>{
                             "restitution=0.5_radius=0.01", "restitution=0.5_radius=0.02",
                             "restitution=0.5_radius=0.03", "restitution=0.7_radius=0.01",
                             "restitution=0.7_radius=0.02", "restitution=0.7_radius=0.03"}));
  EXPECT_EQ(plan.out, fs::path("output") / "grid");
  const std::vector<StudyRun> runs = study_runs(plan);
  ASSERT_EQ(runs.size(), 6u);
  // the case's values are in its config, the rest is the base's
  const toml::table config = case_config(plan, runs[4]);
  EXPECT_EQ(config.at_path("contact.restitution").value<double>(), 0.7);
  EXPECT_EQ(config.at_path("particles[0].radius").value<double>(), 0.02);
  EXPECT_EQ(config.at_path("simulation.seed").value<std::int64_t>(), 3);
}

TEST(StudyPlan, OneAtATimeRunsTheBaseOnceAndEachValueAroundIt) {
  const StudyPlan plan = read_study(write_study("oat.toml", R"(base = "base.toml"
mode = "one_at_a_time"
replicates = 2
[set]
contact.restitution = 0.6
[[vary]]
key = "contact.restitution"
values = [0.6, 0.8]
[[vary]]
key = "contact.friction"
values = [0.0, 0.3]
[[cases]]
name = "heavy"
set = { "materials.0.density" = 5000.0 }
)"),
                                    std::nullopt);
  // 0.6 is the base's after [set]; friction 0 is not given in the base, so it is a case of its own
  EXPECT_EQ(names(plan), (std::vector<std::string>{"base", "restitution=0.8", "friction=0",
                                                   "friction=0.3", "heavy"}));
  EXPECT_EQ(plan.varied_keys, (std::vector<std::string>{"contact.restitution", "contact.friction",
                                                        "materials.0.density"}));
  const std::vector<StudyRun> runs = study_runs(plan);
  ASSERT_EQ(runs.size(), 10u);
  EXPECT_EQ(runs[3].label, "restitution=0.8 (seed 2)");
  EXPECT_EQ(runs[3].dir, plan.out / "cases" / "restitution=0.8" / "seed2");
  const toml::table config = case_config(plan, runs[3]);
  EXPECT_EQ(config.at_path("simulation.seed").value<std::int64_t>(), 2);
  EXPECT_EQ(config.at_path("contact.restitution").value<double>(), 0.8);
  EXPECT_EQ(case_config(plan, runs[9]).at_path("materials[0].density").value<double>(), 5000.0);
  EXPECT_EQ(case_config(plan, runs[9]).at_path("contact.restitution").value<double>(), 0.6);
}

TEST(StudyPlan, AValueTheRunConfigRefusesNamesTheStudyFilesLine) {
  const fs::path file = write_study("refused.toml", R"(base = "base.toml"
[[vary]]
key = "contact.restitution"
values = [0.5, 1.5]
)");
  const StudyPlan plan = read_study(file, std::nullopt);
  const std::vector<StudyRun> runs = study_runs(plan);
  EXPECT_NO_THROW(read_scene(case_config(plan, runs[0]), plan.base.string()));
  try {
    read_scene(case_config(plan, runs[1]), plan.base.string());
    FAIL() << "restitution 1.5 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":4:16: contact.restitution: is 1.5", 0),
              0u)
        << e.what();
  }
}

TEST(StudyPlan, ValueTextAndNodeAt) {
  const toml::table t = toml::parse(R"(a = { b = [1.5, "x", true] }
c = 0.1
)");
  EXPECT_EQ(value_text(*node_at(t, "a.b.0")), "1.5");
  EXPECT_EQ(value_text(*node_at(t, "a.b.1")), "x");
  EXPECT_EQ(value_text(*node_at(t, "a.b.2")), "true");
  EXPECT_EQ(value_text(*node_at(t, "c")), "0.1");
  EXPECT_EQ(node_at(t, "a.b.3"), nullptr);
  EXPECT_EQ(node_at(t, "a.z"), nullptr);
}

}  // namespace
}  // namespace screendem
