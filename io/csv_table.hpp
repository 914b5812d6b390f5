#pragma once
// A CSV file of numbers under a header line (the results/*.csv a run writes), read strictly:
// every row as wide as the header, every field a number ("nan" is a number: not measured).

#include <filesystem>
#include <string>
#include <vector>

namespace screendem {

struct CsvTable {
  std::filesystem::path path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  // columns[c][row]

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  bool has(const std::string& name) const;
  // Throws ConfigError "path:1: no column 'name'; it has: ..." when there is none.
  const std::vector<double>& column(const std::string& name) const;
};

// A number as the results' CSV files write it: 17 significant digits (it reads back to the same
// double), "nan" where a value is undefined (an empty class or window).
std::string csv_number(double v);

// Throws ConfigError "path:line:column: what is wrong" (1-based) for a missing or empty file, a
// row of another width than the header, or a field that is not a number.
CsvTable read_csv_table(const std::filesystem::path& path);

}  // namespace screendem
