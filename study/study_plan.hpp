#pragma once
// A parameter study (`screendem study STUDY.toml`) as read from its file: the base run config,
// overrides for every case ([set]), the varied keys ([[vary]]: a grid, or one at a time around
// the base) and explicit [[cases]], and the replicate seeds. Each case's run config is the base
// file with the study's values moved in, so that a message about one of them names the study
// file's line.

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace screendem {

// Where a value stands in the study file: table keys and array indices from the root.
using StudyNodePath = std::vector<std::variant<std::string, std::size_t>>;

// One key of the run config set to a value of the study file.
struct StudyAssignment {
  std::string key;  // dotted, e.g. "screen.vibration.frequency" or "particles.0.radius"
  StudyNodePath value;
};

struct StudyCase {
  std::string name;                          // also its folder name under cases/
  std::vector<StudyAssignment> assignments;  // applied after the study's [set]
};

struct StudyPlan {
  std::filesystem::path file;            // the study file
  std::string name;                      // `name`, default the file's stem
  std::filesystem::path base;            // the base run config (relative to the study file)
  std::filesystem::path out;             // the study folder
  bool one_at_a_time = false;            // mode = "one_at_a_time" (default "grid")
  std::vector<std::string> varied_keys;  // the [[vary]] keys, then those of [[cases]]
  std::vector<StudyAssignment> common;   // [set]
  std::vector<StudyCase> cases;
  int replicates = 0;                // 0: one run with the base's seed; R: seeds 1..R
  std::optional<double> fit_length;  // the scale-up check fits on x <= this (default L / 2)
};

// One run of a study: a case with one seed.
struct StudyRun {
  std::size_t case_index = 0;
  std::optional<std::int64_t> seed;  // set by the study (replicates), else the base's
  std::filesystem::path dir;         // out/cases/<case>[/seed<k>]
  std::string label;                 // "<case>" or "<case> (seed k)"
};

// Reads and checks the study file (types, unknown keys, names; not yet the run configs: see
// case_config). out: --out, replacing the file's `out`. Throws ConfigError "file:line:column:".
StudyPlan read_study(const std::filesystem::path& file, const std::optional<std::string>& out);

// Every run of the study, case by case, seed by seed.
std::vector<StudyRun> study_runs(const StudyPlan& plan);

// A run's config: the base file, the study's [set], the case's values and the seed, as a table
// (not yet checked: read_scene does that and names the study file's line for a value from it).
toml::table case_config(const StudyPlan& plan, const StudyRun& run);

// A value as a person writes it in a table or a folder name: strings without quotes, numbers in
// their shortest exact form, anything else as TOML.
std::string value_text(const toml::node& node);

}  // namespace screendem
