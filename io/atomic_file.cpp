#include "io/atomic_file.hpp"

#include <stdexcept>

namespace screendem {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write) {
  StagedFile file(path);
  write(file.stream());
  file.commit();
}

StagedFile::StagedFile(std::filesystem::path path)
    : path_(std::move(path)), staging_(path_.string() + ".tmp"), out_(staging_) {
  if (!out_) throw std::runtime_error("cannot write " + staging_.string());
}

void StagedFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("writing " + staging_.string() + " failed");
  out_.close();
  std::filesystem::rename(staging_, path_);
}

}  // namespace screendem
