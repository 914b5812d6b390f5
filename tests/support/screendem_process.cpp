#include "screendem_process.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace screendem::testing {

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

ProcessResult run_command_line(const std::string& command);

ProcessResult run_screendem(const std::vector<std::string>& arguments) {
  std::string command = quote(SCREENDEM_EXECUTABLE);
  for (const auto& a : arguments) command += " " + quote(a);
  return run_command_line(command + " 2>&1");
}

// Runs a shell command line and collects its output and exit code.
ProcessResult run_command_line(const std::string& command) {
  ProcessResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot start " + command);
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe))
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

ProcessResult run_screendem_ranks(int ranks, const std::vector<std::string>& arguments) {
  std::string command = quote(SCREENDEM_MPIEXEC) + " --oversubscribe";
  if (geteuid() == 0) command += " --allow-run-as-root";  // Open MPI refuses root otherwise
  command += " -n " + std::to_string(ranks) + " " + quote(SCREENDEM_EXECUTABLE);
  for (const auto& a : arguments) command += " " + quote(a);
  return run_command_line(command + " 2>&1");
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string config_path(const std::string& relative) {
  return std::string(SCREENDEM_SOURCE_DIR) + "/configs/" + relative;
}

std::filesystem::path fresh_output_dir(const std::string& name) {
  const auto dir = std::filesystem::path(SCREENDEM_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path run_config(const std::string& name, const std::string& config,
                                 const std::vector<std::string>& sets) {
  const auto out = fresh_output_dir(name);
  std::vector<std::string> args{"run", config_path(config), "--out", out.string(), "--quiet"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

std::map<std::string, std::vector<double>> expect_exact_balance_at_every_sample(
    const std::filesystem::path& out) {
  const auto b = read_csv(out / "results" / "mass_balance.csv");
  for (std::size_t i = 0; i < b.at("t_s").size(); ++i) {
    const double out_and_on =
        b.at("on_deck")[i] + b.at("underflow")[i] + b.at("overflow")[i] + b.at("escaped")[i];
    if (b.at("fed")[i] != out_and_on) {  // the first failing sample is enough
      ADD_FAILURE() << "sample " << i + 1 << ": fed " << b.at("fed")[i]
                    << " != on deck + underflow + overflow + escaped " << out_and_on;
      break;
    }
  }
  return b;
}

void expect_refused_at(const std::string& config, const std::string& at,
                       const std::string& message) {
  const std::string t = file_text(config);
  ASSERT_NE(t.find(at), std::string::npos) << at;
  const auto line = 1 + std::count(t.begin(), t.begin() + static_cast<long>(t.find(at)), '\n');
  const auto r = run_screendem({"check", config});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // config:line:column: (no std::regex here: GCC 12 warns inside it in the sanitizer build)
  const std::string prefix = config + ":" + std::to_string(line) + ":";
  bool located = false;
  for (auto found = r.output.find(prefix); found != std::string::npos && !located;
       found = r.output.find(prefix, found + 1)) {
    auto end = found + prefix.size();
    while (end < r.output.size() && std::isdigit(static_cast<unsigned char>(r.output[end]))) ++end;
    located = end > found + prefix.size() && r.output.compare(end, 2, ": ") == 0;
  }
  EXPECT_TRUE(located) << "no " << config << ":" << line << ":column in: " << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
}

std::string write_config(const std::string& name, const std::string& text) {
  const auto path = fresh_output_dir("config_" + name) / "scene.toml";
  std::ofstream(path) << text;
  return path.string();
}

namespace {

// A cell as a number ("nan" included); text (e.g. an event's kind) reads as NaN, see read_csv_text.
double number_or_nan(const std::string& cell) {
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    return used == cell.size() ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

}  // namespace

std::vector<std::string> read_csv_text(const std::filesystem::path& path,
                                       const std::string& column) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  std::size_t index = 0;
  bool found = false;
  for (std::string name; std::getline(header, name, ','); ++index)
    if (name == column) {
      found = true;
      break;
    }
  if (!found) throw std::runtime_error(path.string() + ": no column " + column);
  std::vector<std::string> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t k = 0; k <= index; ++k) std::getline(row, cell, ',');
    values.push_back(cell);
  }
  return values;
}

std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t k = 0;
    for (std::string cell; std::getline(row, cell, ',') && k < names.size(); ++k)
      columns[names[k]].push_back(number_or_nan(cell));
  }
  return columns;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return nlohmann::json::parse(in);
}

double automatic_time_step(const std::string& config, const std::vector<std::string>& overrides) {
  std::vector<std::string> args{"check", config, "--json"};
  for (const auto& o : overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  const ProcessResult r = run_screendem(args);
  if (r.exit_code != 0) throw std::runtime_error("check failed: " + r.output);
  return nlohmann::json::parse(r.output)["time_step_s"].get<double>();
}

}  // namespace screendem::testing
