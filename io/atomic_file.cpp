#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace screendem {
namespace {

// "writing FILE failed: No space left on device" (errno as the failed write left it)
std::runtime_error write_failure(const std::filesystem::path& path, int error) {
  return std::runtime_error("writing " + path.string() + " failed" +
                            (error ? std::string(": ") + std::strerror(error) : std::string()));
}

}  // namespace

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write) {
  StagedFile file(path);
  errno = 0;
  write(file.stream());
  // the reason of a write that failed on the way (commit's flush has nothing left to try)
  file.commit(file.stream() ? 0 : errno);
}

StagedFile::StagedFile(std::filesystem::path path)
    : path_(std::move(path)), staging_(path_.string() + ".tmp") {
  errno = 0;
  out_.open(staging_, std::ios::binary);
  if (!out_) throw write_failure(staging_, errno);
}

StagedFile::~StagedFile() {
  // not committed (an exception, or a failed write): no half-written file is left behind
  if (!committed_) {
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(staging_, ignored);
  }
}

void StagedFile::commit(int earlier_error) {
  errno = 0;
  out_.flush();
  const int error = earlier_error ? earlier_error : errno;
  if (!out_) throw write_failure(path_, error);
  out_.close();
  if (!out_) throw write_failure(path_, errno);
  std::filesystem::rename(staging_, path_);
  committed_ = true;
}

}  // namespace screendem
