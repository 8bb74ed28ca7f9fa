#pragma once
// Cell-centred field snapshots on a rectilinear grid (any spacing in each direction, e.g.
// stretched in y): dir/NAME_NNNNNN.h5, dir/NAME_NNNNNN.xmf and the time series dir/NAME.xmf.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "io/xdmf.hpp"

namespace sandflow::io {

/// One field to write. `data` holds nx*ny*nz*components values, cell (i,j,k) at
/// ((k*ny + j)*nx + i)*components + c: x fastest, then y, then z, and the components of a
/// vector interleaved (u,v,w of one cell side by side). Stored in that layout as a dataset of
/// shape (nz, ny, nx) or (nz, ny, nx, 3), which is what XDMF's Vector attribute reads.
struct FieldOutput {
  std::string name;  // dataset name: letters, digits, '_'
  int components;    // 1 (Scalar) or 3 (Vector)
  const double* data;
  std::string units = "";
};

/// The grid of a field snapshot: face coordinates, nx+1, ny+1 and nz+1 of them, increasing.
struct RectilinearGrid {
  std::vector<double> xfaces, yfaces, zfaces;
  std::size_t nx() const { return xfaces.size() - 1; }
  std::size_t ny() const { return yfaces.size() - 1; }
  std::size_t nz() const { return zfaces.size() - 1; }
};

/// Writes field snapshots of one series (NAME) into one folder, keeping NAME.xmf up to date;
/// like ParticleSnapshotWriter, it rebuilds the list from the folder on construction.
class FieldSnapshotWriter {
 public:
  FieldSnapshotWriter(const std::filesystem::path& dir, const std::string& name);
  /// Datasets x_faces, y_faces, z_faces [m] and one per field; root attribute "time" [s].
  void write(int index, double time, const RectilinearGrid& grid,
             const std::vector<FieldOutput>& fields);
  const xdmf::TemporalSeries& series() const { return series_; }

 private:
  xdmf::TemporalSeries series_;
};

/// One-off form: rebuilds the series from the files in `dir`, then writes snapshot `index`.
/// The face arrays must have nx+1, ny+1, nz+1 entries.
void write_field_snapshot(const std::filesystem::path& dir, const std::string& name, int index,
                          double time, const std::vector<double>& xfaces,
                          const std::vector<double>& yfaces, const std::vector<double>& zfaces,
                          std::size_t nx, std::size_t ny, std::size_t nz,
                          const std::vector<FieldOutput>& fields);

/// A fluid snapshot read back (face coordinates x_faces, y_faces, z_faces and the cell-centred
/// "velocity", root attribute time), for the moving-frame fluid averages of `analyze bedforms`.
struct FluidSnapshot {
  double time = 0;
  std::vector<real> xc, yc;  // cell centres [m]
  int nz = 0;
  std::vector<real> velocity;  // (u, v, w) of cell (i, j, k) at ((k ny + j) nx + i) * 3 [m/s]
};

/// InputError naming the file and dataset when it cannot be read.
FluidSnapshot read_fluid_snapshot(const std::filesystem::path& file);

}  // namespace sandflow::io
