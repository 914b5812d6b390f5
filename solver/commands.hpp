#pragma once
// The sub-commands of the screendem executable; each returns the process exit code.

#include <optional>
#include <string>
#include <vector>

namespace screendem {

struct RunOptions {
  std::string config;
  std::string out;  // empty: output/<config name>
  std::vector<std::string> overrides;
  std::optional<double> end_time;
  std::string restart;
  bool quiet = false;
};

struct CheckOptions {
  std::string config;
  std::vector<std::string> overrides;
  bool json = false;
};

struct FitOptions {
  std::string results_dir;
  bool json = false;
  std::optional<double> deck_length;  // predict for a deck of this length, m
  std::optional<double> fit_length;   // fit the spatial models on x <= this only, m
};

struct StudyOptions {
  std::string study;
  std::optional<int> jobs;  // runs at a time (default: cores / ranks)
  int ranks = 1;            // per run
  bool dry_run = false;
  std::string slurm;  // write a Slurm job-array script here instead of running
  bool collect = false;
  std::optional<std::string> out;
  std::optional<double> fit_length;
};

int run_command(const RunOptions& options);
// 0 every run done, 2 bad input (nothing run), 4 some runs failed or not run, 130 interrupted.
int study_command(const StudyOptions& options);
// Exit code 0, or 2 on bad input (a message on stderr).
int fit_command(const FitOptions& options);
// analysis.fit = true: fits the finished run in `out` (fit.json, fit/*.csv) and says in one line
// which models came first (unless quiet), or why there was nothing to fit (the run itself has
// succeeded).
void fit_after_run(const std::string& out, bool quiet);
int check_command(const CheckOptions& options);

}  // namespace screendem
