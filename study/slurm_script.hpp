#pragma once
// `screendem study --slurm FILE`: a Slurm job-array script, one array task per run of the study
// (srun -n P screendem run ...), so that a study runs on a cluster without screendem knowing the
// scheduler; `screendem study STUDY.toml --collect` gathers the finished runs afterwards.

#include <filesystem>
#include <string>
#include <vector>

namespace screendem {

struct SlurmJob {
  std::string name;                             // the study's
  std::filesystem::path executable;             // screendem, absolute
  std::filesystem::path out;                    // the study folder, absolute
  int ranks = 1;                                // per run
  std::vector<std::filesystem::path> run_dirs;  // absolute; each holds its case.toml
};

// The script's text. A task whose run is done exits at once; one with a checkpoint continues it.
std::string slurm_script(const SlurmJob& job);

}  // namespace screendem
