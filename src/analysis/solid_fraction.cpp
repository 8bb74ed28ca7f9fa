#include "analysis/solid_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sandflow::analysis {

real solid_fraction(const dem::Particles& p, const Box& probe, const Box& domain,
                    long samples_per_axis) {
  // Sample points are binned on a grid of the probe box; each grain marks the points it holds.
  // Grains whose periodic image reaches into the probe are included by shifting them.
  const long n = samples_per_axis;
  std::vector<char> inside(static_cast<std::size_t>(n * n * n), 0);
  real h[3];
  for (int a = 0; a < 3; ++a) h[a] = probe.length(a) / static_cast<real>(n);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const real r = p.radius[i];
    const Vec3 c0{p.x[i], p.y[i], p.z[i]};
    for (int sx = -1; sx <= 1; ++sx)
      for (int sz = -1; sz <= 1; ++sz) {
        if ((sx != 0 && !domain.periodic[0]) || (sz != 0 && !domain.periodic[2])) continue;
        const Vec3 c = c0 + Vec3{sx * domain.length(0), 0, sz * domain.length(2)};
        long lo[3], hi[3];
        bool reaches = true;
        for (int a = 0; a < 3; ++a) {
          // Sample k sits at probe.lo + (k + 1/2) h.
          lo[a] = std::max(0L, static_cast<long>(std::ceil((c[a] - r - probe.lo[a]) / h[a] - 0.5)));
          hi[a] = std::min(n - 1,
                           static_cast<long>(std::floor((c[a] + r - probe.lo[a]) / h[a] - 0.5)));
          if (lo[a] > hi[a]) reaches = false;
        }
        if (!reaches) continue;
        for (long ix = lo[0]; ix <= hi[0]; ++ix) {
          const real dx = probe.lo.x + (static_cast<real>(ix) + 0.5) * h[0] - c.x;
          for (long iy = lo[1]; iy <= hi[1]; ++iy) {
            const real dy = probe.lo.y + (static_cast<real>(iy) + 0.5) * h[1] - c.y;
            for (long iz = lo[2]; iz <= hi[2]; ++iz) {
              const real dz = probe.lo.z + (static_cast<real>(iz) + 0.5) * h[2] - c.z;
              if (dx * dx + dy * dy + dz * dz <= r * r)
                inside[static_cast<std::size_t>((ix * n + iy) * n + iz)] = 1;
            }
          }
        }
      }
  }
  const long count = std::count(inside.begin(), inside.end(), 1);
  return static_cast<real>(count) / static_cast<real>(inside.size());
}

}  // namespace sandflow::analysis
