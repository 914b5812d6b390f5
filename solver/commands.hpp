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

int run_command(const RunOptions& options);
int check_command(const CheckOptions& options);

}  // namespace screendem
