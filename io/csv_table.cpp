#include "io/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include "io/config_error.hpp"

namespace screendem {
namespace {

// The fields of a line and the 1-based column where each starts.
std::vector<std::pair<std::string, std::size_t>> fields_of(const std::string& line) {
  std::vector<std::pair<std::string, std::size_t>> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    fields.emplace_back(line.substr(start, end - start), start + 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

// A line without its end: "\n", or "\r\n" as a CSV saved on Windows or by a spreadsheet ends.
std::istream& next_line(std::istream& in, std::string& line) {
  if (std::getline(in, line) && !line.empty() && line.back() == '\r') line.pop_back();
  return in;
}

}  // namespace

bool CsvTable::has(const std::string& name) const {
  return std::find(header.begin(), header.end(), name) != header.end();
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end())
    throw ConfigError(fmt::format("{}:1: no column '{}'; it has: {}", path.string(), name,
                                  fmt::join(header, ", ")));
  return columns[static_cast<std::size_t>(it - header.begin())];
}

std::string csv_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.17g}", v) : "nan";
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw ConfigError(
        fmt::format("{}: cannot be read (no such file?); `screendem fit` needs the "
                    "results directory of a screen run",
                    path.string()));
  CsvTable table;
  table.path = path;
  std::string line;
  if (!next_line(in, line) || line.empty())
    throw ConfigError(
        fmt::format("{}:1:1: empty file: a header line of column names is needed", path.string()));
  for (auto& [name, column] : fields_of(line)) table.header.push_back(name);
  table.columns.resize(table.header.size());
  for (std::size_t number = 2; next_line(in, line); ++number) {
    if (line.empty()) continue;
    const auto fields = fields_of(line);
    if (fields.size() != table.header.size())
      throw ConfigError(fmt::format("{}:{}:1: {} fields, the header has {}", path.string(), number,
                                    fields.size(), table.header.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const auto& [text, column] = fields[c];
      double value = 0.0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (text.empty() || error != std::errc() || end != text.data() + text.size())
        throw ConfigError(
            fmt::format("{}:{}:{}: '{}' in column '{}' is not a number (nan "
                        "marks a value not measured)",
                        path.string(), number, column, text, table.header[c]));
      table.columns[c].push_back(value);
    }
  }
  return table;
}

}  // namespace screendem
