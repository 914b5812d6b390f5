#pragma once
// The runs of a study as separate `screendem run` processes (under `mpiexec -n P` when P > 1),
// N at a time, each writing its output and its log (run.log) into its own folder; a progress line
// per run and one for the study.

#include <filesystem>
#include <string>
#include <vector>

namespace screendem {

struct CaseJob {
  std::string label;                      // for the progress lines
  std::filesystem::path input;            // the run config
  std::filesystem::path dir;              // --out
  bool restart = false;                   // continue from dir/checkpoint.h5
  double estimated_particle_steps = 0.0;  // weighs the study's ETA
};

struct CaseOutcome {
  int exit_code = -1;  // of screendem run (128 + signal when killed)
  double wall_seconds = 0.0;
  std::string message;  // the run's last "screendem: ..." line when it failed
};

struct LaunchSettings {
  std::filesystem::path executable;  // screendem
  int ranks = 1;                     // P
  int jobs = 1;                      // N
  std::string study;                 // the study's name, first in every progress line
};

// The command line of one run (mpiexec ... screendem run INPUT --out DIR --quiet [--restart]).
std::vector<std::string> run_command_line(const LaunchSettings& settings, const CaseJob& job);

// Runs every job, N at a time; returns their outcomes in the order of jobs. A SIGINT or SIGTERM
// stops the running cases (they keep their checkpoints) and returns with interrupted = true.
std::vector<CaseOutcome> run_cases(const LaunchSettings& settings, const std::vector<CaseJob>& jobs,
                                   bool& interrupted);

}  // namespace screendem
