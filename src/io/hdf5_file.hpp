#pragma once
// A thin layer over the HDF5 C API: one file per snapshot, one dataset per named component,
// written whole by one process. A parallel-HDF5 writer replaces the bodies (collective open,
// each rank writing its hyperslab of the same datasets), not the call sites or the file layout.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sandflow::io {

/// A new HDF5 file, truncated if present. Every failure is a RunError naming file and dataset.
class Hdf5Writer {
 public:
  explicit Hdf5Writer(const std::filesystem::path& path);
  ~Hdf5Writer();
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  /// A dataset of shape `dims` (slowest index first, C order) with a "units" string attribute
  /// (empty: none). `data` holds the product of `dims` values.
  void write(const std::string& name, const double* data, const std::vector<std::size_t>& dims,
             const std::string& units = "");
  void write(const std::string& name, const std::int64_t* data,
             const std::vector<std::size_t>& dims, const std::string& units = "");
  void write(const std::string& name, const std::int32_t* data,
             const std::vector<std::size_t>& dims, const std::string& units = "");
  void write(const std::string& name, const std::uint8_t* data,
             const std::vector<std::size_t>& dims, const std::string& units = "");
  /// A scalar attribute of the root group.
  void attribute(const std::string& name, double value);
  /// Flushes and closes the file; throws if HDF5 reports a failure.
  void close();

 private:
  void write_raw(const std::string& name, std::int64_t type, const void* data,
                 const std::vector<std::size_t>& dims, const std::string& units);
  std::string path_;
  std::int64_t file_ = -1;  // hid_t
};

}  // namespace sandflow::io
