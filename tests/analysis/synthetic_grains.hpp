#pragma once
// A synthetic grain field with known profiles, for the moving-frame, load and flux tests and
// the synthetic run directory: in every (X, y) bin, four grains whose volumes add up to a
// prescribed solid fraction eps(y) times the bin volume, all moving streamwise at F(X, y) /
// eps(y) so that the bin's flux eps_s u_p is F; two of them rise at w_up, two sink at w_down.
// eps is 0.55 in the bed (y < y1), falls linearly to 0.002 at y3 and is 0 above; F rises
// linearly from 0 at y = 0 to F0(X) y3 / y3 at y3 and is 0 above. Grains overlap freely: the
// analysis reads only centres, radii and velocities. y1 and y3 are bin edges.
#include <cmath>
#include <functional>

#include "analysis/moving_frame.hpp"
#include "dem/particles.hpp"

namespace sandflow::analysis::test {

struct GrainProfile {
  real y1 = 2e-3, y3 = 12e-3;
  real eps_bed = 0.55, eps_top = 0.002;
  real w_up = 0.02, w_down = -0.01;
  std::function<real(real)> f0 = [](real X) { return 0.05 * (1.2 + std::sin(2 * pi * X / 8e-3)); };
  real slope() const { return (eps_bed - eps_top) / (y3 - y1); }
  real eps(real y) const {
    return y < y1 ? eps_bed : (y < y3 ? eps_bed - slope() * (y - y1) : 0.0);
  }
  real flux(real X, real y) const { return y < y3 ? f0(X) * y / y3 : 0.0; }
  /// Height of the eps = c iso-surface (c in the ramp).
  real iso(real c) const { return y1 + (eps_bed - c) / slope(); }
};

/// The grains of `prof` on `bins`, at time t: bin-centred in X, so at x = X + U (t - t0).
inline dem::Particles synthetic_grains(const GrainProfile& prof, const FrameBins& bins, double t,
                                       std::int64_t first_id = 0) {
  dem::Particles p;
  std::int64_t id = first_id;
  for (int i = 0; i < bins.nx; ++i)
    for (int j = 0; j < bins.ny(); ++j) {
      const real X = (i + 0.5) * bins.dx();
      const real y = 0.5 * (bins.y_edges[j] + bins.y_edges[j + 1]);
      const real e = prof.eps(y);
      if (e <= 0) continue;
      const real vbin = bins.dx() * (bins.y_edges[j + 1] - bins.y_edges[j]) * bins.width;
      const real r = std::cbrt(3 * (e * vbin / 4) / (4 * pi));
      real x = std::fmod(X + bins.velocity * (t - bins.t0), bins.length);
      if (x < 0) x += bins.length;
      const real u = prof.flux(X, y) / e;
      for (int q = 0; q < 4; ++q) {
        const real vy = q < 2 ? prof.w_up : prof.w_down;
        p.add(id++, dem::Kind::mobile, 0, r, 2500, {x, y, (q + 0.5) * bins.width / 4}, {u, vy, 0});
      }
    }
  return p;
}

inline FrameBins synthetic_bins(real velocity = 1e-3, double t0 = 5.0) {
  FrameBins b;
  b.length = 8e-3;
  b.width = 2e-3;
  b.nx = 4;
  for (int j = 0; j <= 56; ++j) b.y_edges.push_back(j * 0.25e-3);
  b.velocity = velocity;
  b.t0 = t0;
  return b;
}

}  // namespace sandflow::analysis::test
