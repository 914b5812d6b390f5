#pragma once
// Files are written beside their final name and renamed into place, so no reader ever sees half a
// file, and a crash leaves the previous version intact.

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace screendem {

// Calls write(stream) on "path.tmp", flushes, then renames it to path. Throws on any I/O error.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);

// A file streamed during the run (e.g. trace.csv) that appears under its name only when closed.
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path path);
  std::ostream& stream() { return out_; }
  void commit();  // flush, close and rename into place

 private:
  std::filesystem::path path_, staging_;
  std::ofstream out_;
};

}  // namespace screendem
