#pragma once
// Running means over x, z and time of the channel flow: mean velocity, Reynolds stresses,
// subgrid viscosity and energy as wall-normal profiles at the cell centres, and the mean wall
// shear and driving force (two estimates of the friction velocity).
#include <filesystem>
#include <string>
#include <vector>

#include "fluid/flow_solver.hpp"
#include "core/archive.hpp"

namespace sandflow::cases {

using fluid::FlowSolver;

class ChannelStatistics {
 public:
  explicit ChannelStatistics(int ny);
  /// Adds one sample of the present state.
  void sample(const FlowSolver& s);
  long samples() const { return n_; }
  /// Mean of a profile quantity at row j (U, V, W, uu, vv, ww, uv, nut, k).
  real mean(int column, int j) const;
  /// Mean wall shear / rho: bottom wall, or the mean of both walls in a closed channel.
  real mean_wall_shear() const { return n_ ? tau_ / static_cast<real>(n_) : 0; }
  real mean_driving() const { return n_ ? drive_ / static_cast<real>(n_) : 0; }
  /// CSV profiles: y, y_plus, U, U_plus, u_rms, v_rms, w_rms, uv, nu_t, k (SI units; + in wall
  /// units of the mean bottom wall shear). Written atomically.
  void write_csv(const std::filesystem::path& path, const grid::Grid& g, real nu) const;
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

  enum Column { U, V, W, UU, VV, WW, UV, NUT, K, ncolumns };

 private:
  int ny_;
  std::vector<real> sums_;  // [column * ny + j]
  real tau_ = 0, drive_ = 0;
  long n_ = 0;
};

}  // namespace sandflow::cases
