#pragma once
// Reads back a fluid snapshot (RUN/snapshots/fluid_NNNNNN.h5, io::write_field_snapshot: face
// coordinates x_faces, y_faces, z_faces and the cell-centred "velocity", root attribute time)
// for the moving-frame fluid averages of `analyze bedforms`.
#include <filesystem>
#include <vector>

#include "core/types.hpp"

namespace sandflow::analysis {

struct FluidSnapshot {
  double time = 0;
  std::vector<real> xc, yc;  // cell centres [m]
  int nz = 0;
  std::vector<real> velocity;  // (u, v, w) of cell (i, j, k) at ((k ny + j) nx + i) * 3 [m/s]
};

/// InputError naming the file and dataset when it cannot be read.
FluidSnapshot read_fluid_snapshot(const std::filesystem::path& file);

}  // namespace sandflow::analysis
