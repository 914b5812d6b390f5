#pragma once
// Runs the real screendem executable and reads what it wrote, for the validation tests.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace screendem::testing {

struct ProcessResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// screendem with these arguments (config paths relative to the source tree's configs/).
ProcessResult run_screendem(const std::vector<std::string>& arguments);

// screendem under `mpiexec --oversubscribe -n ranks` (with --allow-run-as-root as root).
ProcessResult run_screendem_ranks(int ranks, const std::vector<std::string>& arguments);

// A whole file as bytes.
std::string file_text(const std::filesystem::path& path);

// Absolute path of a file under configs/.
std::string config_path(const std::string& relative);

// A fresh, empty directory for one run's output.
std::filesystem::path fresh_output_dir(const std::string& name);

// `screendem run CONFIG --set ...` into fresh_output_dir(name), expected to succeed; its folder.
std::filesystem::path run_config(const std::string& name, const std::string& config,
                                 const std::vector<std::string>& sets = {});

// `screendem check CONFIG` refuses it with exit 2 and "CONFIG:line:column: ...message...", the
// line the one holding the first `at` of the file.
void expect_refused_at(const std::string& config, const std::string& at,
                       const std::string& message);

// A config file with this text in fresh_output_dir(name); its path.
std::string write_config(const std::string& name, const std::string& text);

// One column of a CSV file as text.
std::vector<std::string> read_csv_text(const std::filesystem::path& path,
                                       const std::string& column);

// A CSV file as columns of numbers keyed by header name (text cells read as NaN).
std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& path);

nlohmann::json read_json(const std::filesystem::path& path);

// results/mass_balance.csv of a run's output directory: fed = on deck + underflow + overflow +
// escaped in the exact integer mass units at every sample (the failing one named). Its columns.
std::map<std::string, std::vector<double>> expect_exact_balance_at_every_sample(
    const std::filesystem::path& out);

// The automatic time step of a scene, from `screendem check --json`.
double automatic_time_step(const std::string& config, const std::vector<std::string>& overrides);

}  // namespace screendem::testing
