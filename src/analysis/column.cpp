#include "analysis/column.hpp"

#include <algorithm>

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
      const std::size_t a = j == 0 ? 0 : j - 1, b = j + 1 < n ? j + 1 : j;
      const real g = a == b ? 0 : (f[b] - f[a]) / (centre(b) - centre(a));
      // Integral of f[j] + g (y - c) from lo to height.
      const real c = centre(j);
      sum += f[j] * (height - lo) + 0.5 * g * ((height - c) * (height - c) - (lo - c) * (lo - c));
    }
    break;
  }
  return sum;
}

}  // namespace sandflow::analysis
