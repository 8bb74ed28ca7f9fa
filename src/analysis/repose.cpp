#include "analysis/repose.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace sandflow::analysis {

SurfaceProfile surface_profile(const dem::Particles& p, real x_lo, real x_hi, real z_lo,
                               real z_hi, real bin, real strip, real floor) {
  const long nx = std::max(1L, static_cast<long>(std::round((x_hi - x_lo) / bin)));
  const long nz = std::max(1L, static_cast<long>(std::round((z_hi - z_lo) / strip)));
  const real bx = (x_hi - x_lo) / static_cast<real>(nx), bz = (z_hi - z_lo) / static_cast<real>(nz);
  std::vector<real> top(static_cast<std::size_t>(nx * nz), floor);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    const long ix = std::clamp(static_cast<long>(std::floor((p.x[i] - x_lo) / bx)), 0L, nx - 1);
    const long iz = std::clamp(static_cast<long>(std::floor((p.z[i] - z_lo) / bz)), 0L, nz - 1);
    real& t = top[static_cast<std::size_t>(ix * nz + iz)];
    t = std::max(t, p.y[i] + p.radius[i]);
  }
  SurfaceProfile s;
  for (long ix = 0; ix < nx; ++ix) {
    real sum = 0;
    for (long iz = 0; iz < nz; ++iz) sum += top[static_cast<std::size_t>(ix * nz + iz)];
    s.x.push_back(x_lo + (static_cast<real>(ix) + 0.5) * bx);
    s.h.push_back(sum / static_cast<real>(nz));
  }
  return s;
}

ReposeResult repose_angle(const dem::Particles& p, const ReposeParams& prm) {
  real x_lo = std::numeric_limits<real>::max(), x_hi = -x_lo, z_lo = x_lo, z_hi = -x_lo;
  real dsum = 0, fixed_top = -std::numeric_limits<real>::max();
  real mobile_bottom = std::numeric_limits<real>::max();
  long n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // The extent includes fixed grains: they span the floor the heap rests on.
    x_lo = std::min(x_lo, p.x[i] - p.radius[i]);
    x_hi = std::max(x_hi, p.x[i] + p.radius[i]);
    z_lo = std::min(z_lo, p.z[i] - p.radius[i]);
    z_hi = std::max(z_hi, p.z[i] + p.radius[i]);
    if (p.is_fixed(i)) {
      fixed_top = std::max(fixed_top, p.y[i] + p.radius[i]);
    } else {
      dsum += 2 * p.radius[i];
      mobile_bottom = std::min(mobile_bottom, p.y[i] - p.radius[i]);
      ++n;
    }
  }
  if (n == 0) throw InputError("repose angle: there are no mobile grains");
  ReposeResult res;
  res.diameter = dsum / static_cast<real>(n);
  const real d = res.diameter;
  const real floor = !std::isnan(prm.floor)              ? prm.floor
                     : fixed_top > -std::numeric_limits<real>::max() ? fixed_top
                                                                     : mobile_bottom;
  res.profile = surface_profile(p, x_lo, x_hi, z_lo, z_hi, prm.bin_width * d,
                                prm.lateral_width * d, floor);
  const auto& xs = res.profile.x;
  const auto& hs = res.profile.h;
  const real bx = xs.size() > 1 ? xs[1] - xs[0] : x_hi - x_lo;
  const long m = std::max(2L, static_cast<long>(std::round(prm.window * d / bx)));
  const long nb = static_cast<long>(xs.size());
  if (nb < m)
    throw InputError("repose angle: the heap is shorter than one fit window; lower the window");
  for (long s = 0; s + m <= nb; ++s) {
    real sx = 0, sh = 0, sxx = 0, sxh = 0;
    for (long k = s; k < s + m; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      sx += xs[kk];
      sh += hs[kk];
      sxx += xs[kk] * xs[kk];
      sxh += xs[kk] * hs[kk];
    }
    const real mm = static_cast<real>(m);
    const real slope = (mm * sxh - sx * sh) / (mm * sxx - sx * sx);
    const real intercept = (sh - slope * sx) / mm;
    const real angle = std::atan(std::abs(slope)) * 180.0 / pi;
    const real centre = sx / mm;
    if (slope > 0 && angle > res.rising_deg) {
      res.rising_deg = angle;
      res.rising_x = centre;
      res.rising_slope = slope;
      res.rising_intercept = intercept;
    } else if (slope < 0 && angle > res.falling_deg) {
      res.falling_deg = angle;
      res.falling_x = centre;
      res.falling_slope = slope;
      res.falling_intercept = intercept;
    }
  }
  res.steepest_deg = std::max(res.rising_deg, res.falling_deg);
  return res;
}

}  // namespace sandflow::analysis
