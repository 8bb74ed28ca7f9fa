#include "cases/statistics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace sandflow::cases {

ChannelStatistics::ChannelStatistics(int ny) : ny_(ny), sums_(static_cast<std::size_t>(ncolumns) * ny, 0.0) {}

void ChannelStatistics::sample(const FlowSolver& s) {
  const grid::Grid& g = s.grid();
  const real inv = 1.0 / (static_cast<real>(g.nx) * g.nz_global);
  // One row per thread, each summed in a fixed order: reproducible for any thread count; then
  // summed over the ranks' slabs.
  std::vector<real> rows(static_cast<std::size_t>(ncolumns) * ny_);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < g.ny; ++j) {
    real a[ncolumns] = {};
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        // Velocity interpolated to the cell centre.
        const real uc = 0.5 * (s.u(i, j, k) + s.u(i - 1, j, k));
        const real vc = 0.5 * (s.v(i, j, k) + s.v(i, j - 1, k));
        const real wc = 0.5 * (s.w(i, j, k) + s.w(i, j, k - 1));
        a[U] += uc;
        a[V] += vc;
        a[W] += wc;
        a[UU] += uc * uc;
        a[VV] += vc * vc;
        a[WW] += wc * wc;
        a[UV] += uc * vc;
        a[NUT] += s.nut(i, j, k);
        a[K] += s.k(i, j, k);
      }
    for (int c = 0; c < ncolumns; ++c) rows[static_cast<std::size_t>(c) * ny_ + j] = a[c];
  }
  s.comm().sum(rows);
  for (std::size_t q = 0; q < rows.size(); ++q) sums_[q] += rows[q] * inv;
  // Closed channel: both walls (the top wall's shear is the same statistic by symmetry).
  tau_ += s.params().walls.top == fluid::Wall::no_slip
              ? 0.5 * (s.wall_shear_bottom() + s.wall_shear_top())
              : s.wall_shear_bottom();
  drive_ += s.driving();
  ++n_;
}

real ChannelStatistics::mean(int column, int j) const {
  return n_ ? sums_[static_cast<std::size_t>(column) * ny_ + j] / static_cast<real>(n_) : 0.0;
}

void ChannelStatistics::write_csv(const std::filesystem::path& path, const grid::Grid& g,
                                  real nu) const {
  const real utau = std::sqrt(std::abs(mean_wall_shear()));
  std::string out = fmt::format("# samples {}, u_tau (bottom wall shear) {:.6g} m/s\n", n_, utau);
  out += "y,y_plus,U,U_plus,u_rms,v_rms,w_rms,uv,nu_t,k\n";
  auto var = [&](int sq, int m, int j) { return std::max(0.0, mean(sq, j) - mean(m, j) * mean(m, j)); };
  for (int j = 0; j < g.ny; ++j) {
    const real um = mean(U, j);
    out += fmt::format("{:.9g},{:.6g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
                       g.yc(j), utau > 0 ? g.yc(j) * utau / nu : 0.0, um,
                       utau > 0 ? um / utau : 0.0, std::sqrt(var(UU, U, j)),
                       std::sqrt(var(VV, V, j)), std::sqrt(var(WW, W, j)),
                       mean(UV, j) - um * mean(V, j), mean(NUT, j), mean(K, j));
  }
  write_file_atomic(path, out);
}

void ChannelStatistics::save(ArchiveWriter& w, const std::string& pre) const {
  w.put(pre + "sums", sums_);
  w.put(pre + "tau", tau_);
  w.put(pre + "drive", drive_);
  w.put(pre + "n", n_);
}

void ChannelStatistics::load(const ArchiveReader& r, const std::string& pre) {
  auto s = r.get_vector<real>(pre + "sums");
  if (s.size() != sums_.size())
    throw InputError(r.source() + ": statistics for another grid");
  sums_ = std::move(s);
  tau_ = r.get<real>(pre + "tau");
  drive_ = r.get<real>(pre + "drive");
  n_ = r.get<long>(pre + "n");
}

}  // namespace sandflow::cases
