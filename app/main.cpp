// screendem: DEM of continuous vibrating screens. The command line of DESIGN.md §4.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "app/commands.hpp"
#include "partitioning/communicator.hpp"

namespace {

// The options of how a study's runs are run, for `study` and `accuracy`.
void add_runs_options(CLI::App& command, screendem::RunsOptions& runs) {
  command.add_option("--jobs", runs.jobs, "runs at a time (default: cores / ranks)");
  command.add_option("--ranks", runs.ranks, "MPI ranks per run (mpiexec -n P)");
  command.add_flag("--dry-run", runs.dry_run,
                   "check every run's config, print the runs and their estimated cost");
  command.add_option("--slurm", runs.slurm,
                     "write a Slurm job-array script (one task per run) instead of running");
  command.add_flag("--collect", runs.collect,
                   "run nothing: collect the finished runs into the tables");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace screendem;
  // MPI only under mpirun/mpiexec (Open MPI sets OMPI_COMM_WORLD_SIZE, PMIx launchers PMIX_RANK):
  // a plain `screendem` is one rank and never initialises MPI
  std::optional<MpiSession> mpi;
  if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE"))
    mpi.emplace(argc, argv);
  CLI::App app{"screendem: DEM of continuous vibrating screens"};
  app.set_version_flag("--version", std::string("screendem ") + SCREENDEM_VERSION);
  app.require_subcommand(1);

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scene and write its results");
  run_cmd->add_option("config", run.config, "scene file (TOML)")->required();
  run_cmd->add_option("--out", run.out, "output directory (default output/<config name>)");
  run_cmd->add_option("--set", run.overrides, "override a config key: KEY=VALUE (repeatable)");
  run_cmd->add_option("--end-time", run.end_time, "simulated end time, s (overrides the config)");
  run_cmd->add_option("--restart", run.restart, "continue from a checkpoint file");
  run_cmd->add_flag("--quiet", run.quiet, "no progress line");
  run_cmd->add_flag("--overwrite", run.overwrite,
                    "replace the results of a run of another configuration in --out");

  CheckOptions check;
  auto* check_cmd = app.add_subcommand("check", "validate a scene and print derived quantities");
  check_cmd->add_option("config", check.config, "scene file (TOML)")->required();
  check_cmd->add_option("--set", check.overrides, "override a config key: KEY=VALUE (repeatable)");
  check_cmd->add_flag("--json", check.json, "print JSON");

  FitOptions fit;
  auto* fit_cmd = app.add_subcommand(
      "fit",
      "fit the process models to a finished run's results; print the table, write fit.json "
      "and fit/*.csv");
  fit_cmd->add_option("results_dir", fit.results_dir, "the run's output directory")->required();
  fit_cmd->add_flag("--json", fit.json, "print fit.json instead of the table");
  fit_cmd->add_option("--deck-length", fit.deck_length,
                      "predict R_i and the partition numbers for a deck of this length, m");
  fit_cmd->add_option("--fit-length", fit.fit_length,
                      "fit the spatial models on x <= this only, m (default: the whole deck)");
  fit_cmd->add_option("--deck", fit.deck,
                      "the deck of a multi-deck screen, from 1 at the top (default 1); a lower "
                      "deck's fit goes into its results folder, results/deck_K");

  StudyOptions study;
  auto* study_cmd = app.add_subcommand(
      "study",
      "run a family of screens made from one base config, collect their results and "
      "benchmark the process models across them");
  study_cmd->add_option("study", study.study, "study file (TOML)")->required();
  add_runs_options(*study_cmd, study.runs);
  study_cmd->add_option("--out", study.out, "the study folder (default: the file's out)");
  study_cmd->add_option("--fit-length", study.fit_length,
                        "the scale-up check fits the spatial models on x <= this, m (default L/2)");

  AccuracyOptions accuracy;
  auto* accuracy_cmd = app.add_subcommand(
      "accuracy",
      "run time against error: the config's time step, stiffness and skin varied "
      "around a reference run at T_c/200 (a study), each case's errors and cost in "
      "accuracy.csv");
  accuracy_cmd->add_option("config", accuracy.config, "scene file (TOML) with a [screen]")
      ->required();
  accuracy_cmd->add_option("--budget", accuracy.budget,
                           "also name the cheapest case whose every error is within this");
  add_runs_options(*accuracy_cmd, accuracy.runs);
  accuracy_cmd->add_option("--replicates", accuracy.replicates,
                           "seeds per case, to tell an error from the noise (default 3)");
  accuracy_cmd->add_option("--end-time", accuracy.end_time,
                           "simulated end time of every run, s (default: the config's)");
  accuracy_cmd->add_option("--set", accuracy.overrides,
                           "override a config key in every run of the sweep: KEY=VALUE");
  accuracy_cmd->add_option("--out", accuracy.out,
                           "the sweep's folder (default output/<config name>_accuracy)");

  TuneOptions tune;
  auto* tune_cmd = app.add_subcommand(
      "tune",
      "from an accuracy sweep (finished or running), write the cheapest config whose "
      "every error is within the budget");
  tune_cmd->add_option("config", tune.config, "the scene file the sweep was made for")->required();
  tune_cmd->add_option("--budget", tune.budget, "the largest error allowed, e.g. 0.02")->required();
  tune_cmd->add_option("--from", tune.from,
                       "the sweep's folder (default output/<config name>_accuracy)");
  tune_cmd
      ->add_option("--metrics", tune.metrics,
                   "the results held to the budget: partition, retained, d50, transport, "
                   "residence (default all)")
      ->delimiter(',');
  tune_cmd->add_option("--write", tune.write, "the tuned config (default <sweep>/tuned.toml)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // --help and --version exit 0; every bad command line exits 2
  }
  try {
    if (*run_cmd) return run_command(run);
    if (*check_cmd) return check_command(check);
    if (*fit_cmd) return fit_command(fit);
    if (*study_cmd) return study_command(study);
    if (*accuracy_cmd) return accuracy_command(accuracy);
    if (*tune_cmd) return tune_command(tune);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem: internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
