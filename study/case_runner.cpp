#include "study/case_runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

extern char** environ;

namespace screendem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t stop_requested = 0;
void request_stop(int) {
  stop_requested = 1;
}

std::string duration_text(double seconds) {
  if (!(seconds >= 0.0) || seconds > 1e8) return "?";
  const long s = std::lround(seconds);
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {} s", s / 60, s % 60);
  return fmt::format("{} h {} min", s / 3600, s % 3600 / 60);
}

// The last line of the run's log that screendem wrote about itself (its error or failure).
std::string last_message(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("screendem", 0) == 0 || line.find("error") != std::string::npos) last = line;
  return last.empty() ? "no message; see " + log.string() : last;
}

pid_t launch(const std::vector<std::string>& command, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const auto& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

}  // namespace

std::vector<std::string> run_command_line(const LaunchSettings& settings, const CaseJob& job) {
  std::vector<std::string> command;
  if (settings.ranks > 1) {
    // several runs share the machine: no binding to cores, or they would all take the first ones
    command = {"mpiexec",   "-n",   std::to_string(settings.ranks),
               "--bind-to", "none", "--oversubscribe"};
    if (geteuid() == 0) command.push_back("--allow-run-as-root");
  }
  for (const std::string& a : {settings.executable.string(), std::string("run"), job.input.string(),
                               std::string("--out"), job.dir.string(), std::string("--quiet")})
    command.push_back(a);
  if (job.restart) {
    command.push_back("--restart");
    command.push_back((job.dir / "checkpoint.h5").string());
  }
  return command;
}

std::vector<CaseOutcome> run_cases(const LaunchSettings& settings, const std::vector<CaseJob>& jobs,
                                   bool& interrupted) {
  std::vector<CaseOutcome> outcomes(jobs.size());
  struct Running {
    pid_t pid;
    std::size_t job;
    Clock::time_point start;
  };
  std::vector<Running> running;
  std::size_t next = 0, done = 0, failed = 0;
  double work_total = 0.0, work_done = 0.0;
  for (const auto& j : jobs) work_total += j.estimated_particle_steps;
  stop_requested = 0;
  auto previous_int = std::signal(SIGINT, request_stop);
  auto previous_term = std::signal(SIGTERM, request_stop);
  const auto start = Clock::now();
  auto last_report = start;
  auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  auto report = [&] {
    const double elapsed = seconds_since(start);
    const double eta = work_done > 0.0 ? elapsed * (work_total - work_done) / work_done : -1.0;
    std::fprintf(stderr,
                 "study %s: %zu done, %zu failed, %zu running, %zu left, %s elapsed, ETA %s\n",
                 settings.study.c_str(), done, failed, running.size(), jobs.size() - next,
                 duration_text(elapsed).c_str(), duration_text(eta).c_str());
    last_report = Clock::now();
  };
  interrupted = false;
  bool changed = false;  // a run ended: say so once the next ones have started
  while (next < jobs.size() || !running.empty()) {
    if (stop_requested && !interrupted) {
      interrupted = true;
      for (const auto& r : running) kill(r.pid, SIGTERM);
    }
    while (!interrupted && next < jobs.size() &&
           running.size() < static_cast<std::size_t>(settings.jobs)) {
      const CaseJob& job = jobs[next];
      const std::vector<std::string> command = run_command_line(settings, job);
      const pid_t pid = launch(command, job.dir / "run.log");
      if (pid < 0) {
        outcomes[next] = {127, 0.0, "cannot start " + command.front()};
        ++failed;
      } else {
        running.push_back({pid, next, Clock::now()});
        std::fprintf(stderr, "study %s: %s %s\n", settings.study.c_str(), job.label.c_str(),
                     job.restart ? "continues from its checkpoint" : "started");
      }
      ++next;
    }
    if (changed || seconds_since(last_report) > 30.0) report();
    changed = false;
    if (interrupted && running.empty()) break;
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      const pid_t r = waitpid(running[k].pid, &status, WNOHANG);
      if (r == 0) {
        ++k;
        continue;
      }
      CaseOutcome& o = outcomes[running[k].job];
      const CaseJob& job = jobs[running[k].job];
      o.wall_seconds = seconds_since(running[k].start);
      o.exit_code = r < 0 ? 1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (o.exit_code == 0) {
        ++done;
        work_done += job.estimated_particle_steps;
        std::fprintf(stderr, "study %s: %s done in %s\n", settings.study.c_str(), job.label.c_str(),
                     duration_text(o.wall_seconds).c_str());
      } else {
        ++failed;
        o.message = last_message(job.dir / "run.log");
        if (!interrupted)
          std::fprintf(stderr, "study %s: %s failed (exit %d): %s\n", settings.study.c_str(),
                       job.label.c_str(), o.exit_code, o.message.c_str());
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      changed = true;
    }
    if (!changed) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (changed) report();
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  return outcomes;
}

}  // namespace screendem
