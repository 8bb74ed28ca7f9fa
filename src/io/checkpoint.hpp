#pragma once
// Checkpoints: the archive of named arrays (core/archive.hpp) as a file, written atomically
// with a CRC-32C of its contents, and read back checked.
#include <filesystem>

#include "core/archive.hpp"

namespace sandflow::io {

class CheckpointWriter : public ArchiveWriter {
 public:
  /// Writes the archive to `path` atomically.
  void write(const std::filesystem::path& path) const;
};

class CheckpointReader : public ArchiveReader {
 public:
  /// Reads and checks the file (RunError naming it when it is not a complete, intact checkpoint).
  explicit CheckpointReader(const std::filesystem::path& path);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace sandflow::io
