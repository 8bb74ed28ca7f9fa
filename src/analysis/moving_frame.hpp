#pragma once
// Averages in the frame moving with the bedforms (paper section 6): over z and over the output
// times of a window, on bins of (X, y) with X = x - U_frame (t - t0) wrapped into [0, L_x).
// Per bin, from the grains: the solid fraction eps_s (grain volume / bin volume, a grain
// counted in the bin of its centre), the grain velocity (volume weighted), the streamwise flux
// eps_s u_p, and the vertical fluxes eps_s u_p,y of grains moving up (entrainment) and down
// (deposition); from the fluid, the mean velocity of the cells whose centres fall in the bin.
// These are also the flux profiles of the vertical exchange and the loads (loads.hpp derives
// them). Accumulated in place during a run (add per output time, save/load with the
// checkpoint, write at the end) or from the snapshots afterwards: both give the same sums.
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "dem/particles.hpp"
#include "field/field.hpp"
#include "grid/grid.hpp"
#include "core/archive.hpp"

namespace sandflow::analysis {

struct FrameBins {
  real length = 0;            // L_x: the periodic length [m]
  real width = 0;             // L_z: the lateral extent averaged over [m]
  int nx = 0;                 // X bins
  std::vector<real> y_edges;  // ascending bin edges in y [m]
  real velocity = 0;          // U_frame [m/s]
  double t0 = 0;              // time at which X = x [s]
  int ny() const { return static_cast<int>(y_edges.size()) - 1; }
  real dx() const { return length / nx; }
  /// X of a point at x, time t, in [0, length).
  real frame_x(real x, double t) const;
};

/// The averages, bin (i, j) at index i * ny + j (each X column contiguous in y).
struct FrameFields {
  FrameBins bins;
  long samples = 0, fluid_samples = 0;
  std::vector<real> eps, u_p, v_p, flux_x, flux_up, flux_down, u_f, v_f;
  std::vector<real> y_centres() const;
  std::vector<real> x_centres() const;
  std::size_t at(int i, int j) const { return static_cast<std::size_t>(i * bins.ny() + j); }
};

class MovingFrameAverage {
 public:
  explicit MovingFrameAverage(FrameBins bins);
  /// One output time: every grain (fixed ones count in eps_s, at rest).
  void add(double time, const dem::Particles& p);
  /// One output time of the fluid: x-face u and y-face v, interpolated to cell centres.
  void add_fluid(double time, const field::Field& u, const field::Field& v, const grid::Grid& g);
  /// The same from cell-centred velocities (a fluid snapshot): `vel` holds (u, v, w) of cell
  /// (i, j, k) at ((k ny + j) nx + i) * 3, with centres xc (nx) and yc (ny).
  void add_fluid_centres(double time, const std::vector<real>& xc, const std::vector<real>& yc,
                         int nz, const std::vector<real>& vel);
  void save(ArchiveWriter& w, const std::string& prefix) const;
  /// InputError when the checkpoint's bins differ from this accumulator's.
  void load(const ArchiveReader& r, const std::string& prefix);
  FrameFields fields() const;
  /// dir/moving_frame.csv and dir/moving_frame_meta.csv (write_frame_fields); a run writes
  /// them into RUN/analysis/accumulated/.
  void write(const std::filesystem::path& dir) const;
  const FrameBins& bins() const { return bins_; }
  long samples() const { return samples_; }

 private:
  FrameBins bins_;
  long samples_ = 0, fluid_samples_ = 0;
  std::vector<real> vol_, mx_, my_, up_, down_, uf_, vf_, nf_;
};

/// dir/moving_frame.csv (one row per bin) and dir/moving_frame_meta.csv (bins, frame, counts).
void write_frame_fields(const std::filesystem::path& dir, const FrameFields& f);
/// Reads what write_frame_fields wrote; InputError naming the file when it cannot.
FrameFields read_frame_fields(const std::filesystem::path& dir);

}  // namespace sandflow::analysis
