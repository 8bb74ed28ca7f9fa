#pragma once
// The bed surface eta(x, t): the height of the eps_s = 0.1 iso-surface (the paper's bed
// surface, after Kidanemariam & Uhlmann 2014), searched from the top of each (x, z) column of a
// cell-centred solid fraction, interpolated linearly between the two cells that straddle the
// level, then averaged over z. The recorder appends one row per call to RUN/bed_surface.csv,
// one column per x cell centre named "x=<metres>" (docs/analysis.md).
#include <filesystem>
#include <string>
#include <vector>

#include "core/comm.hpp"
#include "core/types.hpp"
#include "field/field.hpp"
#include "grid/grid.hpp"
#include "io/time_series.hpp"

namespace sandflow::analysis {

inline constexpr real bed_level = 0.1;

/// eta(x) at the `level` iso-surface of the cell-centred `eps_s` on `g`, one value per x cell
/// centre; a column that never reaches the level counts as the bottom face yf(0). On a slab of
/// a decomposed grid (g.nz < g.nz_global) the average over z takes every rank's columns through
/// `comm` (collective).
std::vector<real> bed_surface(const field::Field& eps_s, const grid::Grid& g,
                              real level = bed_level, const Comm& comm = Comm::self());

/// Appends eta(x, t) to RUN/bed_surface.csv through io::TimeSeries.
class BedSurfaceRecorder {
 public:
  /// g: the grid of the eps_s fields to record (a rank's slab: record is then collective and
  /// the root alone creates or opens the file and writes).
  explicit BedSurfaceRecorder(const grid::Grid& g, const Comm& comm = Comm::self(),
                              real level = bed_level);
  /// A new run: starts RUN/bed_surface.csv empty.
  void create(const std::filesystem::path& run_dir);
  /// A restarted run: keeps the rows up to the checkpoint's time (io::TimeSeries::open).
  void open(const std::filesystem::path& run_dir, double resume_after_time);
  void record(double time, const field::Field& eps_s);

 private:
  const grid::Grid* grid_;
  const Comm* comm_;
  real level_;
  std::vector<std::string> names_;
  io::TimeSeries series_;
};

/// The name of the column of x cell centre `x` [m].
std::string bed_column_name(real x);

/// eta(x, t) read back from a bed_surface.csv.
struct BedSurfaceSeries {
  std::vector<real> x;                 // cell centres [m], ascending
  std::vector<real> time;              // [s]
  std::vector<std::vector<real>> eta;  // eta[row][i] [m]
  /// The periodic length: n times the uniform spacing.
  real length() const;
};

/// InputError naming the file (and line) when it is missing, empty or malformed.
BedSurfaceSeries read_bed_surface(const std::filesystem::path& file);

}  // namespace sandflow::analysis
