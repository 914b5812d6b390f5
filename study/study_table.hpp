#pragma once
// A table of a study (one row per run, per case, or per model and run): named columns of text or
// numbers, written as CSV (17 digits, "nan" where there is no value) and as a group of an HDF5 file
// (one dataset per column).

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

namespace screendem {

class StudyTable {
 public:
  // Starts a new row; the cells not set stay empty (text) or NaN (numbers).
  void add_row();
  void set(const std::string& column, double value);
  void set(const std::string& column, const std::string& text);
  // Adds the column now, so that columns come in this order whatever the rows set first.
  void declare(const std::string& column, bool text);

  std::size_t rows() const { return rows_; }
  const std::vector<std::string>& names() const { return names_; }
  bool is_text(std::size_t column) const { return text_[column]; }
  double number(std::size_t column, std::size_t row) const { return numbers_[column][row]; }
  const std::string& text(std::size_t column, std::size_t row) const { return texts_[column][row]; }
  // The column's index, or rows() columns when there is none.
  std::size_t find(const std::string& column) const;

  // Written to path.tmp and renamed into place.
  void write_csv(const std::filesystem::path& path) const;
  // One dataset per column in a new group of an open file.
  void write_h5(hid_t file, const std::string& group) const;

 private:
  std::size_t column(const std::string& name, bool text);
  std::vector<std::string> names_;
  std::vector<bool> text_;
  std::vector<std::vector<double>> numbers_;
  std::vector<std::vector<std::string>> texts_;
  std::size_t rows_ = 0;
};

}  // namespace screendem
