#pragma once
// The results of a study's runs, collected from their summary.json: study.csv (a row per case and
// replicate), study_cases.csv (a row per case: replicate means and spreads over the runs that
// reached steady state) and the same in study.h5.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "study/study_plan.hpp"
#include "study/study_table.hpp"

namespace screendem {

// What became of one run.
struct RunRecord {
  const StudyRun* run = nullptr;
  std::string case_name;
  std::string seed;                       // the seed it ran with
  std::vector<std::string> values;        // of the plan's varied keys, as run
  std::string status;                     // "done", "failed", "not run"
  std::string message;                    // why it failed
  std::optional<nlohmann::json> summary;  // a finished run's summary.json
  bool steady() const { return summary && summary->value("steady_state_reached", false); }
};

// A run's summary.json (done, or failed with exit 2 or 3); none when the run has not finished
// or the file is not JSON.
std::optional<nlohmann::json> read_summary(const std::filesystem::path& dir);

// One row per run: the varied values, status, steady-state flag, cost, the curve summaries and per
// size class (labelled by diameter, e.g. partition_number_6mm) the partition number, R_i(L),
// transport velocity and residence times with their block-to-block spreads.
StudyTable run_table(const StudyPlan& plan, const std::vector<RunRecord>& records);

// One row per case: every number of run_table as <column>_mean and <column>_spread (sample
// standard deviation) over the case's runs that reached steady state; runs, runs_done and
// runs_steady say how many there were.
StudyTable case_table(const StudyPlan& plan, const std::vector<RunRecord>& records,
                      const StudyTable& runs);

}  // namespace screendem
