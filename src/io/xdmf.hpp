#pragma once
// XDMF 3 side files: the light XML that tells ParaView (Xdmf3 reader) how to read the heavy
// HDF5 data of a snapshot, and the temporal collection that strings snapshots into a series.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace sandflow::io::xdmf {

enum class Number { float64, int64, int32, uint8 };

/// "name_000042.ext": snapshot files are numbered with at least six digits.
std::string numbered_name(const std::string& name, int index, const std::string& ext);

/// A DataItem that points into an HDF5 file beside the XDMF file ("file.h5:/dataset").
std::string data_item(const std::string& h5_file, const std::string& dataset,
                      const std::vector<std::size_t>& dims, Number type);

/// An Attribute (Scalar when `components` is 1, Vector when 3) centred on "Node" or "Cell".
/// `dims` are the dataset's dimensions (the trailing 3 included for vectors).
std::string attribute(const std::string& name, const std::string& center, int components,
                      const std::string& h5_file, const std::vector<std::size_t>& dims,
                      Number type);

/// Names used for datasets, grids and series: letters, digits and '_' only, not starting with
/// a digit (safe in XML, in HDF5 paths and in file names). Throws RunError otherwise.
void check_name(const std::string& name, const std::string& what);

/// One snapshot of a series as listed in its temporal collection.
struct SeriesEntry {
  int index;
  double time;
};

/// A series of snapshots `dir/NAME_NNNNNN.xmf` (one Uniform grid each) and the temporal
/// collection `dir/NAME.xmf` that lists them by XInclude (one short line per snapshot, so
/// rewriting it stays cheap on long runs; ParaView's Xdmf3 and XDMF readers both resolve it).
class TemporalSeries {
 public:
  /// Rebuilds the list from the snapshot files already in `dir` (restart, or a later run
  /// appending to the same folder); unreadable files are skipped with a warning.
  TemporalSeries(std::filesystem::path dir, std::string name);
  /// Writes `dir/NAME_NNNNNN.xmf` for snapshot `index` at `time` with `grid_body` (Topology,
  /// Geometry, Attributes) and rewrites `dir/NAME.xmf`, both atomically. Snapshots numbered
  /// `index` or higher are dropped from the list first: after a restart the run rewrites them.
  void add(int index, double time, const std::string& grid_body);
  const std::vector<SeriesEntry>& entries() const { return entries_; }
  const std::filesystem::path& dir() const { return dir_; }
  const std::string& name() const { return name_; }

 private:
  std::filesystem::path dir_;
  std::string name_;
  std::vector<SeriesEntry> entries_;  // increasing index
};

}  // namespace sandflow::io::xdmf
