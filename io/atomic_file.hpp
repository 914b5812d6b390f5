#pragma once
// Files are written beside their final name and renamed into place, so no reader ever sees half a
// file, and a crash leaves the previous version intact.

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace screendem {

// Calls write(stream) on "path.tmp", flushes, then renames it to path. Throws on any I/O error,
// with the system's reason ("writing X failed: No space left on device"), and removes path.tmp.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);

// A file streamed during the run (e.g. trace.csv) that appears under its name only when closed.
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path path);
  ~StagedFile();  // removes path.tmp unless committed
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  std::ostream& stream() { return out_; }
  // flush, close and rename into place; earlier_error: the errno of a write that failed before
  void commit(int earlier_error = 0);

 private:
  std::filesystem::path path_, staging_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace screendem
