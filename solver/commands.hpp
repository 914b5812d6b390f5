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

int run_command(const RunOptions& options);
// Exit code 0, or 2 on bad input (a message on stderr).
int fit_command(const FitOptions& options);
// analysis.fit = true: fits the finished run in `out` (fit.json, fit/*.csv) and says in one line
// which models came first (unless quiet), or why there was nothing to fit (the run itself has
// succeeded).
void fit_after_run(const std::string& out, bool quiet);
int check_command(const CheckOptions& options);

}  // namespace screendem
