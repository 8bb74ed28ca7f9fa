#include "analysis/column.hpp"

#include <algorithm>
#include <cmath>

namespace sandflow::analysis {

real iso_height(const real* c, std::ptrdiff_t stride, const real* y, int n, real level,
                real floor) {
  for (int j = n - 1; j >= 0; --j) {
    const real cj = c[j * stride];
    if (cj < level) continue;
    if (j == n - 1) return y[j];
    const real ca = c[(j + 1) * stride];  // below the level: the search came down through it
    return y[j] + (level - cj) * (y[j + 1] - y[j]) / (ca - cj);
  }
  return floor;
}

real value_at(const std::vector<real>& f, const std::vector<real>& y, real height) {
  if (height <= y.front()) return f.front();
  if (height >= y.back()) return f.back();
  const auto j =
      static_cast<std::size_t>(std::upper_bound(y.begin(), y.end(), height) - y.begin()) - 1;
  const real w = (height - y[j]) / (y[j + 1] - y[j]);
  return (1 - w) * f[j] + w * f[j + 1];
}

real integral_below(const std::vector<real>& f, const std::vector<real>& edges, real height) {
  const std::size_t n = f.size();
  if (n == 0) return 0;
  height = std::clamp(height, edges.front(), edges.back());
  auto centre = [&](std::size_t j) { return 0.5 * (edges[j] + edges[j + 1]); };
  real sum = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const real lo = edges[j], hi = edges[j + 1];
    if (height >= hi) {
      sum += f[j] * (hi - lo);
      continue;
    }
    if (height > lo) {
      // Minmod of the one-sided slopes: exact for a profile linear across the three bins, and
      // never past a neighbour's value, so a partial bin of a flux of one sign neither exceeds
      // the whole bin nor changes sign (a central slope made q_b exceed q_t beside a peak).
      const real gl = j == 0 ? 0 : (f[j] - f[j - 1]) / (centre(j) - centre(j - 1));
      const real gr = j + 1 < n ? (f[j + 1] - f[j]) / (centre(j + 1) - centre(j)) : 0;
      const real g = gl * gr <= 0 ? 0 : (std::abs(gl) < std::abs(gr) ? gl : gr);
      // Integral of f[j] + g (y - c) from lo to height.
      const real c = centre(j);
      sum += f[j] * (height - lo) + 0.5 * g * ((height - c) * (height - c) - (lo - c) * (lo - c));
    }
    break;
  }
  return sum;
}

}  // namespace sandflow::analysis
