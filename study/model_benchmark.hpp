#pragma once
// The benchmark of the process models across a study (PHYSICS.md §5, Elskamp & Kruggel-Emden
// 2015): every spatial and separation model fitted to every finished run, scored by RMSE, AICc and
// max |error|, and a scale-up check (each spatial model fitted on the first part of the deck
// predicts R_i(L) at the end). The headline is the summary per model over the runs that reached
// steady state: median and worst RMSE, how often it is best by AICc (and by RMSE), the scale-up
// error; and the same split by each varied parameter's value.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "study/study_results.hpp"
#include "study/study_table.hpp"

namespace screendem {

struct ModelBenchmark {
  StudyTable scores;        // benchmark.csv: one row per model and run
  StudyTable summary;       // benchmark_summary.csv: one row per model
  StudyTable by_parameter;  // benchmark_by_parameter.csv: per varied key and value, per model
  std::vector<std::string> notes;  // runs left out and why
  std::string table;               // the summary as text, for the terminal
  nlohmann::json json() const;
};

// Fits every run that finished (writing its fit.json and fit/*.csv, as `screendem fit` does).
// fit_length: the scale-up check fits on x <= this (default: half of each run's deck).
ModelBenchmark benchmark_models(const StudyPlan& plan, const std::vector<RunRecord>& records,
                                std::optional<double> fit_length);

}  // namespace screendem
