#include "study/study_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/hdf5_handle.hpp"

namespace screendem {
namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

std::size_t StudyTable::find(const std::string& name) const {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == name) return c;
  return names_.size();
}

std::size_t StudyTable::column(const std::string& name, bool text) {
  std::size_t c = find(name);
  if (c == names_.size()) {
    names_.push_back(name);
    text_.push_back(text);
    numbers_.emplace_back(text ? 0 : rows_, std::numeric_limits<double>::quiet_NaN());
    texts_.emplace_back(text ? rows_ : 0);
  }
  if (text_[c] != text)
    throw std::logic_error("study table: column " + name + " holds both text and numbers");
  return c;
}

void StudyTable::declare(const std::string& name, bool text) {
  column(name, text);
}

void StudyTable::add_row() {
  ++rows_;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (text_[c])
      texts_[c].emplace_back();
    else
      numbers_[c].push_back(std::numeric_limits<double>::quiet_NaN());
  }
}

void StudyTable::set(const std::string& name, double value) {
  numbers_[column(name, false)].back() = value;
}

void StudyTable::set(const std::string& name, const std::string& text) {
  texts_[column(name, true)].back() = text;
}

void StudyTable::write_csv(const std::filesystem::path& path) const {
  write_atomically(path, [&](std::ostream& out) {
    for (std::size_t c = 0; c < names_.size(); ++c) out << (c ? "," : "") << csv_field(names_[c]);
    out << "\n";
    for (std::size_t r = 0; r < rows_; ++r) {
      for (std::size_t c = 0; c < names_.size(); ++c) {
        if (c) out << ",";
        if (text_[c])
          out << csv_field(texts_[c][r]);
        else if (std::isnan(numbers_[c][r]))
          out << "nan";
        else
          out << fmt::format("{:.17g}", numbers_[c][r]);
      }
      out << "\n";
    }
  });
}

void StudyTable::write_h5(hid_t file, const std::string& name) const {
  Hdf5Handle group(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                   "create group " + name);
  const hsize_t size = rows_;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    Hdf5Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose, "make a dataspace");
    if (text_[c]) {
      Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "make a string type");
      H5Tset_size(type, H5T_VARIABLE);
      H5Tset_cset(type, H5T_CSET_UTF8);
      std::vector<const char*> cells;
      for (const auto& t : texts_[c]) cells.push_back(t.c_str());
      Hdf5Handle set(
          H5Dcreate2(group, names_[c].c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose, "create " + names_[c]);
      if (rows_ && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data()) < 0)
        throw std::runtime_error("HDF5: cannot write " + names_[c]);
    } else {
      Hdf5Handle set(H5Dcreate2(group, names_[c].c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose, "create " + names_[c]);
      if (rows_ &&
          H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, numbers_[c].data()) < 0)
        throw std::runtime_error("HDF5: cannot write " + names_[c]);
    }
  }
}

}  // namespace screendem
