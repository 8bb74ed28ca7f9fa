#include "cases/flow_development.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sandflow::cases {

real bed_shear_velocity(const fluid::FlowSolver& flow, real h_b) {
  return std::sqrt(std::abs(flow.driving()) * h_b);
}

int reference_row(const grid::Grid& g, real h_b) {
  const real y = g.ly - h_b + 0.15 * h_b;
  int best = 0;
  for (int j = 1; j < g.ny; ++j)
    if (std::abs(g.yc(j) - y) < std::abs(g.yc(best) - y)) best = j;
  return best;
}

FlowIndicators flow_indicators(const fluid::FlowSolver& flow, real h_b, int row) {
  const grid::Grid& g = flow.grid();
  // Sums of q and q^2 over the row's plane, for u, v, w, summed over the slabs.
  std::vector<real> s(6, 0.0);
  const field::Field* f[3] = {&flow.u, &flow.v, &flow.w};
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      for (int a = 0; a < 3; ++a) {
        const real q = (*f[a])(i, row, k);
        s[2 * a] += q;
        s[2 * a + 1] += q * q;
      }
  flow.comm().sum(s);
  const real n = static_cast<real>(g.nx) * g.nz_global;
  const auto rms = [&](int a) {
    const real m = s[2 * a] / n;
    return std::sqrt(std::max(0.0, s[2 * a + 1] / n - m * m));
  };
  return {bed_shear_velocity(flow, h_b), rms(0), rms(1), rms(2)};
}

void DevelopmentMonitor::add(real dt, const FlowIndicators& i) {
  acc_t_ += dt;
  acc_u_ += dt * i.u_star;
  acc_v_ += dt * i.v_rms;
  if (acc_t_ < c_.window * (1 - 1e-9)) return;
  prev_u_ = last_u_;
  prev_v_ = last_v_;
  last_u_ = acc_u_ / acc_t_;
  last_v_ = acc_v_ / acc_t_;
  acc_t_ = acc_u_ = acc_v_ = 0;
  ++windows_;
  if (!met_ && developed()) met_ = windows_;
}

namespace {
real relative_change(int windows, double last, double prev) {
  return windows >= 2 && last > 0 ? std::abs(last - prev) / last : 1.0;
}
}  // namespace

real DevelopmentMonitor::change() const { return relative_change(windows_, last_u_, prev_u_); }
real DevelopmentMonitor::v_change() const { return relative_change(windows_, last_v_, prev_v_); }

bool DevelopmentMonitor::developed() const {
  return windows_ >= 2 && change() <= c_.tolerance && v_change() <= c_.tolerance &&
         v_ratio() >= c_.v_floor;
}

std::string DevelopmentMonitor::status() const {
  if (windows_ == 0) return "no window of the criterion closed yet";
  const std::string met =
      met_ ? fmt::format("; first met after window {} ({:.4g} s)", met_, met_ * c_.window) : "";
  return fmt::format("{} windows of {:.4g} s: u*' = {:.4g} m/s, v'/u*' = {:.3f} near the bed (at "
                     "least {:.3f}); changes {:.1f} % and {:.1f} % (at most {:.1f} %){}",
                     windows_, c_.window, last_u_, v_ratio(), c_.v_floor, 100 * change(),
                     100 * v_change(), 100 * c_.tolerance, met);
}

void DevelopmentMonitor::save(ArchiveWriter& w, const std::string& prefix) const {
  w.put(prefix + "acc",
        std::vector<double>{acc_t_, acc_u_, acc_v_, prev_u_, last_u_, prev_v_, last_v_});
  w.put(prefix + "windows", std::vector<int>{windows_, met_});
}

void DevelopmentMonitor::load(const ArchiveReader& r, const std::string& prefix) {
  const auto a = r.get_vector<double>(prefix + "acc", 7);
  acc_t_ = a[0], acc_u_ = a[1], acc_v_ = a[2];
  prev_u_ = a[3], last_u_ = a[4], prev_v_ = a[5], last_v_ = a[6];
  const auto n = r.get_vector<int>(prefix + "windows", 2);
  windows_ = n[0], met_ = n[1];
}

}  // namespace sandflow::cases
