#include "study/slurm_script.hpp"

#include <fmt/format.h>

namespace screendem {
namespace {

// A path in single quotes for bash (a quote inside closes, escapes and reopens).
std::string quoted(const std::filesystem::path& path) {
  std::string q = "'";
  for (char c : path.string()) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string slurm_script(const SlurmJob& job) {
  std::string s = fmt::format(
      "#!/bin/bash\n"
      "# screendem study {0}: one array task per run, written by `screendem study --slurm`.\n"
      "# Submit with `sbatch` (add the partition, account and time your site needs), then gather\n"
      "# the finished runs with `screendem study STUDY.toml --collect`.\n"
      "#SBATCH --job-name={0}\n"
      "#SBATCH --array=0-{1}\n"
      "#SBATCH --ntasks={2}\n"
      "#SBATCH --output={3}/slurm-%A_%a.log\n"
      "set -euo pipefail\n"
      "runs=(\n",
      job.name, job.run_dirs.size() - 1, job.ranks, job.out.string());
  for (const auto& d : job.run_dirs) s += "  " + quoted(d) + "\n";
  s += fmt::format(
      ")\n"
      "dir=${{runs[$SLURM_ARRAY_TASK_ID]}}\n"
      "if grep -q '\"status\": \"done\"' \"$dir/summary.json\" 2>/dev/null; then\n"
      "  echo \"$dir: done already\"\n"
      "  exit 0\n"
      "fi\n"
      "restart=()\n"
      "if [ -f \"$dir/checkpoint.h5\" ]; then restart=(--restart \"$dir/checkpoint.h5\"); fi\n"
      "srun -n {} {} run \"$dir/case.toml\" --out \"$dir\" --quiet \"${{restart[@]}}\" "
      ">\"$dir/run.log\" 2>&1\n",
      job.ranks, quoted(job.executable));
  return s;
}

}  // namespace screendem
