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
  bool overwrite = false;  // replace a run of another configuration in --out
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
  int deck = 1;                       // which deck of a multi-deck screen, from 1 at the top
};

// How a study's runs are run: `study` and `accuracy` (whose sweep is a study) share these options.
struct RunsOptions {
  std::optional<int> jobs;  // runs at a time (default: cores / ranks)
  int ranks = 1;            // per run
  bool dry_run = false;
  std::string slurm;  // write a Slurm job-array script here instead of running
  bool collect = false;
};

struct StudyOptions {
  std::string study;
  RunsOptions runs;
  std::optional<std::string> out;
  std::optional<double> fit_length;
  bool print_benchmark = true;  // the process models' table at the end
};

struct AccuracyOptions {
  std::string config;
  std::optional<double> budget;  // also say which case is the cheapest within it
  RunsOptions runs;
  int replicates = 3;
  std::optional<double> end_time;
  std::vector<std::string> overrides;  // --set: every run of the sweep, not the tuned config
  std::optional<std::string> out;      // default output/<config stem>_accuracy
};

struct TuneOptions {
  std::string config;
  double budget = 0.0;
  std::optional<std::string> from;   // the sweep's folder (default as accuracy's)
  std::vector<std::string> metrics;  // the results held to the budget (default all)
  std::optional<std::string> write;  // the tuned config (default <sweep>/tuned.toml)
};

int run_command(const RunOptions& options);
// 0 every run done, 2 bad input (nothing run), 4 some runs failed or not run, 130 interrupted.
int study_command(const StudyOptions& options);
// Exit code 0, or 2 on bad input (a message on stderr).
int fit_command(const FitOptions& options);
// analysis.fit = true: fits every deck of the finished run in `out` (fit.json, fit/*.csv; a lower
// deck's in its results folder) and says in one line per deck which models came first (unless
// quiet), or why there was nothing to fit (the run itself has succeeded).
void fit_after_run(const std::string& out, bool quiet, std::size_t decks);
int check_command(const CheckOptions& options);
// The accuracy sweep run as a study (its exit codes), then accuracy.csv and the table.
int accuracy_command(const AccuracyOptions& options);
// 0 the tuned config written, 2 bad input or no sweep, 4 no case within the budget (yet).
int tune_command(const TuneOptions& options);

}  // namespace screendem
