// `screendem study STUDY.toml [--jobs N] [--ranks P] [--dry-run] [--slurm FILE] [--collect]`: a
// family of runs made from one base config (study/study_plan.hpp), every run's config checked
// before any runs, the runs as separate processes N at a time (resumable: a finished run is not
// run again, an interrupted one continues from its checkpoint), then the tables of the study and
// the benchmark of the process models across it.

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/commands.hpp"
#include "app/scene_estimate.hpp"
#include "app/scene_setup.hpp"
#include "io/atomic_file.hpp"
#include "io/config_error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/scene_config.hpp"
#include "partitioning/communicator.hpp"
#include "study/case_runner.hpp"
#include "study/model_benchmark.hpp"
#include "study/slurm_script.hpp"
#include "study/study_results.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

std::string toml_text(const toml::table& table) {
  std::ostringstream s;
  s << table << "\n";  // as `screendem run` writes config.toml
  return s.str();
}

std::string file_or_empty(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

enum class RunState { done, resume, fresh };

// One run, checked and ready: the config it runs, what it costs, and how far it got before.
struct PreparedRun {
  std::string input;      // case.toml
  std::string effective;  // the config.toml its run writes
  std::string seed;
  std::vector<std::string> values;  // of the varied keys
  SceneEstimate estimate;
  double time_step = 0.0;
  RunState state = RunState::fresh;
};

// The run's config checked as `screendem run` checks it; a message names the study file's line
// for a value from the study. Throws ConfigError or std::invalid_argument.
PreparedRun prepare_run(const StudyPlan& plan, const StudyRun& run) {
  PreparedRun p;
  toml::table config = case_config(plan, run);
  std::string input = toml_text(config);
  {
    LoadedScene loaded = read_scene(std::move(config), plan.base.string());
    const TimeStepReport step = plan_time_step(loaded.scene);
    require_stable(step);
    if (loaded.scene.checkpoint_interval == 0.0 && loaded.scene.end_time > 0.0) {
      // checkpoints, so that an interrupted run continues instead of starting again
      toml::table with = toml::parse(input);
      assign_value(with, "output.checkpoint_interval",
                   toml::value<double>(loaded.scene.end_time / 10.0), "study");
      input = toml_text(with);
    }
  }
  // read as the run will read it: the effective config its config.toml will hold
  const std::string input_path = (run.dir / "case.toml").string();
  LoadedScene loaded = read_scene(toml::parse(input, input_path), input_path);
  const TimeStepReport step = checked_time_step(loaded, input_path);  // as `run` checks it
  p.input = input;
  p.effective = toml_text(loaded.effective);
  p.estimate = estimate_scene(loaded.scene, step);
  p.time_step = step.time_step;
  if (const toml::node* seed = node_at(loaded.effective, "simulation.seed"))
    p.seed = value_text(*seed);
  for (const auto& key : plan.varied_keys) {
    const toml::node* v = node_at(loaded.effective, key);
    p.values.push_back(v ? value_text(*v) : "");
  }
  const bool same_config = file_or_empty(run.dir / "config.toml") == p.effective;
  const std::optional<nlohmann::json> summary = read_summary(run.dir);
  if (same_config && summary && summary->value("status", "") == "done")
    p.state = RunState::done;
  else if (same_config && !summary && fs::exists(run.dir / "checkpoint.h5"))
    p.state = RunState::resume;
  return p;
}

std::string state_text(RunState s) {
  return s == RunState::done ? "done" : s == RunState::resume ? "continues" : "to run";
}

void print_plan(const StudyPlan& plan, const std::vector<StudyRun>& runs,
                const std::vector<PreparedRun>& prepared) {
  std::printf("study %s: %zu cases, %zu runs, base %s, folder %s\n", plan.name.c_str(),
              plan.cases.size(), runs.size(), plan.base.c_str(), plan.out.c_str());
  std::string header = fmt::format("{:<40} {:>6}", "run", "seed");
  for (const auto& k : plan.varied_keys)
    header += fmt::format(" {:>14}", k.substr(k.rfind('.') + 1));
  header += fmt::format(" {:>11} {:>10} {:>10} {:>15} {:>10}", "dt (s)", "steps", "particles",
                        "particle-steps", "state");
  std::printf("%s\n", header.c_str());
  double total = 0.0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const PreparedRun& p = prepared[r];
    std::string line = fmt::format("{:<40} {:>6}", plan.cases[runs[r].case_index].name, p.seed);
    for (const auto& v : p.values)
      line += fmt::format(" {:>14}", v.size() > 14 ? v.substr(0, 11) + "..." : v);
    line += fmt::format(" {:>11.4g} {:>10.0f} {:>10.0f} {:>15.3g} {:>10}", p.time_step,
                        p.estimate.steps, p.estimate.particles, p.estimate.particle_steps,
                        state_text(p.state));
    std::printf("%s\n", line.c_str());
    total += p.estimate.particle_steps;
  }
  std::printf("estimated particle-steps in all: %.3g\n", total);
}

// Empties a run's folder of another config's files (it belongs to the study).
void clear_run_dir(const fs::path& dir) {
  if (fs::exists(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (!entry.is_directory() || entry.path().filename().string().rfind("seed", 0) != 0)
        fs::remove_all(entry.path());
  fs::create_directories(dir);
}

fs::path own_executable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path("screendem") : self;
}

void write_study_files(const StudyPlan& plan, const std::vector<StudyRun>& runs,
                       const std::vector<RunRecord>& records, std::optional<double> fit_length,
                       bool print_benchmark) {
  const StudyTable run_rows = run_table(plan, records);
  const StudyTable case_rows = case_table(plan, records, run_rows);
  const ModelBenchmark benchmark = benchmark_models(plan, records, fit_length);
  run_rows.write_csv(plan.out / "study.csv");
  case_rows.write_csv(plan.out / "study_cases.csv");
  benchmark.scores.write_csv(plan.out / "benchmark.csv");
  benchmark.summary.write_csv(plan.out / "benchmark_summary.csv");
  benchmark.by_parameter.write_csv(plan.out / "benchmark_by_parameter.csv");
  write_atomically(plan.out / "benchmark.json",
                   [&](std::ostream& s) { s << benchmark.json().dump(2) << "\n"; });
  {
    const fs::path staging = plan.out / "study.h5.tmp";
    {
      Hdf5Handle file(H5Fcreate(staging.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                      "create " + staging.string());
      run_rows.write_h5(file, "runs");
      case_rows.write_h5(file, "cases");
      benchmark.scores.write_h5(file, "benchmark");
      benchmark.summary.write_h5(file, "benchmark_summary");
    }
    fs::rename(staging, plan.out / "study.h5");
  }
  // the manifest the pictures (scripts/plot_study) and other tools read
  nlohmann::json manifest;
  manifest["name"] = plan.name;
  manifest["study_file"] = fs::absolute(plan.file).string();
  manifest["base"] = fs::absolute(plan.base).string();
  manifest["mode"] = plan.one_at_a_time ? "one_at_a_time" : "grid";
  manifest["varied_keys"] = plan.varied_keys;
  manifest["replicates"] = plan.replicates;
  for (std::size_t r = 0; r < runs.size(); ++r)
    manifest["runs"].push_back({{"case", records[r].case_name},
                                {"seed", records[r].seed},
                                {"dir", fs::relative(runs[r].dir, plan.out).string()},
                                {"status", records[r].status},
                                {"steady", records[r].steady()}});
  write_atomically(plan.out / "study.json",
                   [&](std::ostream& s) { s << manifest.dump(2) << "\n"; });
  if (print_benchmark) std::printf("%s", benchmark.table.c_str());
}

}  // namespace

int study_command(const StudyOptions& options) {
  if (Communicator::world_size() > 1) {
    std::fprintf(stderr,
                 "screendem study: run it without mpirun; --ranks P runs each case on P ranks\n");
    return 2;
  }
  if (options.runs.ranks < 1 || (options.runs.jobs && *options.runs.jobs < 1)) {
    std::fprintf(stderr, "screendem study: --ranks and --jobs must be >= 1\n");
    return 2;
  }
  if (options.fit_length && !(*options.fit_length > 0.0)) {
    std::fprintf(stderr, "screendem study: --fit-length must be a length in m > 0\n");
    return 2;
  }
  StudyPlan plan;
  std::vector<StudyRun> runs;
  std::vector<PreparedRun> prepared;
  try {
    plan = read_study(options.study, options.out);
    runs = study_runs(plan);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "screendem study: %s\n", e.what());
    return 2;
  }
  // every run's config is checked before any runs
  int bad = 0;
  for (const StudyRun& run : runs) {
    try {
      prepared.push_back(prepare_run(plan, run));
    } catch (const std::exception& e) {
      // ConfigError names the line; std::invalid_argument (the time step) the case only
      if (bad++ < 10)
        std::fprintf(stderr, "screendem study: %s: case %s: %s\n", plan.file.c_str(),
                     run.label.c_str(), e.what());
      prepared.emplace_back();
    }
  }
  if (bad) {
    std::fprintf(stderr, "screendem study: %d of %zu runs are not valid; nothing was run\n", bad,
                 runs.size());
    return 2;
  }
  if (options.runs.dry_run) {
    print_plan(plan, runs, prepared);
    return 0;
  }

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  LaunchSettings launch{own_executable(), options.runs.ranks,
                        options.runs.jobs.value_or(std::max(1, cores / options.runs.ranks)),
                        plan.name};
  std::vector<CaseJob> jobs;
  std::vector<std::size_t> job_run;
  try {
    fs::create_directories(plan.out);
    write_atomically(plan.out / "study.toml",
                     [&](std::ostream& s) { s << file_or_empty(plan.file); });
    if (!options.runs.collect)
      for (std::size_t r = 0; r < runs.size(); ++r) {
        if (prepared[r].state == RunState::done) continue;
        if (prepared[r].state == RunState::fresh) clear_run_dir(runs[r].dir);
        write_atomically(runs[r].dir / "case.toml",
                         [&](std::ostream& s) { s << prepared[r].input; });
        jobs.push_back({runs[r].label, runs[r].dir / "case.toml", runs[r].dir,
                        prepared[r].state == RunState::resume,
                        prepared[r].estimate.particle_steps});
        job_run.push_back(r);
      }
    if (!options.runs.slurm.empty()) {
      SlurmJob slurm{plan.name,
                     fs::absolute(launch.executable),
                     fs::absolute(plan.out),
                     options.runs.ranks,
                     {}};
      for (const auto& run : runs) slurm.run_dirs.push_back(fs::absolute(run.dir));
      write_atomically(options.runs.slurm, [&](std::ostream& s) { s << slurm_script(slurm); });
      fs::permissions(options.runs.slurm, fs::perms::owner_exec | fs::perms::group_exec,
                      fs::perm_options::add);
      std::printf(
          "study %s: %zu array tasks in %s (sbatch %s); then screendem study %s --collect\n",
          plan.name.c_str(), runs.size(), options.runs.slurm.c_str(), options.runs.slurm.c_str(),
          plan.file.c_str());
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem study: cannot write to %s: %s\n", plan.out.c_str(), e.what());
    return 2;
  }

  std::vector<CaseOutcome> outcomes;
  bool interrupted = false;
  const auto start = std::chrono::steady_clock::now();
  if (!options.runs.collect) {
    std::fprintf(
        stderr, "study %s: %zu runs, %zu done before, %zu to run, %d at a time%s\n",
        plan.name.c_str(), runs.size(), runs.size() - jobs.size(), jobs.size(), launch.jobs,
        options.runs.ranks > 1 ? fmt::format(" on {} ranks each", options.runs.ranks).c_str() : "");
    outcomes = run_cases(launch, jobs, interrupted);
  }
  const double running_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // what became of every run
  std::vector<RunRecord> records(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    RunRecord& record = records[r];
    record.run = &runs[r];
    record.case_name = plan.cases[runs[r].case_index].name;
    record.seed = prepared[r].seed;
    record.values = prepared[r].values;
    const std::optional<nlohmann::json> summary = read_summary(runs[r].dir);
    const bool same = file_or_empty(runs[r].dir / "config.toml") == prepared[r].effective;
    if (same && summary && summary->value("status", "") == "done") {
      record.status = "done";
      record.summary = summary;
    } else {
      record.status = same && summary ? "failed" : "not run";
      if (summary && same) record.message = summary->value("status", "");
    }
  }
  for (std::size_t j = 0; j < outcomes.size(); ++j)
    if (outcomes[j].exit_code != 0 && records[job_run[j]].status != "done") {
      records[job_run[j]].status = interrupted ? "interrupted" : "failed";
      // the run's own word (summary.json) where it wrote one, else its log's last message
      if (!interrupted && records[job_run[j]].message.empty())
        records[job_run[j]].message = outcomes[j].message;
    }
  const auto collect_start = std::chrono::steady_clock::now();
  try {
    write_study_files(plan, runs, records,
                      options.fit_length ? options.fit_length : plan.fit_length,
                      options.print_benchmark);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem study: writing the tables into %s failed: %s\n",
                 plan.out.c_str(), e.what());
    return 1;
  }
  const double collect_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - collect_start).count();
  std::size_t done = 0;
  for (const auto& r : records) done += r.status == "done";
  std::fprintf(stderr,
               "study %s: %zu of %zu runs done; tables in %s (study.csv, study_cases.csv, "
               "benchmark_summary.csv, study.h5), pictures: scripts/plot_study %s; running %.1f s, "
               "collecting and fitting %.1f s\n",
               plan.name.c_str(), done, runs.size(), plan.out.c_str(), plan.out.c_str(),
               running_seconds, collect_seconds);
  if (interrupted) return 130;
  return done == runs.size() ? 0 : 4;
}

}  // namespace screendem
