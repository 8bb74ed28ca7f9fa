#pragma once
// Every output file is written to a temporary name and renamed into place, so a run that dies
// never leaves a half-written file under the final name.
#include <filesystem>
#include <string>
#include <string_view>

namespace sandflow {

/// Writes `content` to `path` atomically (temporary file in the same folder, fsync, rename).
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// For writers that need a file name (HDF5): write to tmp(), then commit() renames it to the
/// final path. Destroyed without commit(), the temporary file is removed.
class AtomicPath {
 public:
  explicit AtomicPath(std::filesystem::path final_path);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  const std::filesystem::path& tmp() const { return tmp_; }
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path tmp_;
  bool committed_ = false;
};

/// Reads a whole file; throws InputError naming the file when it cannot.
std::string read_file(const std::filesystem::path& path);

}  // namespace sandflow
