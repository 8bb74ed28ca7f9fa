#pragma once
// Operations on one vertical column of a binned or cell-centred profile (values at ascending
// centre heights): the height where it crosses a level, searched from the top down, and the
// integral of a conservative linear reconstruction up to any height. Shared by the bed surface
// (eps_s = 0.1), the layer interfaces (0.01, eps_s,cr, 0.5) and the bed/suspended load split.
#include <cstddef>
#include <vector>

#include "core/types.hpp"

namespace sandflow::analysis {

/// The height where `c` first reaches `level` coming down from the top: the first j (from the
/// top) with c[j] >= level, interpolated linearly between centre j and centre j+1 above it.
/// `y[j]` are the centres (ascending); `n` values read with stride `stride` from `c`. The top
/// centre when the top value already reaches the level; `floor` when no value does.
real iso_height(const real* c, std::ptrdiff_t stride, const real* y, int n, real level, real floor);
inline real iso_height(const std::vector<real>& c, const std::vector<real>& y, real level,
                       real floor) {
  return iso_height(c.data(), 1, y.data(), static_cast<int>(y.size()), level, floor);
}

/// The linear interpolant of centre values `f` at `height` (end values beyond the ends).
real value_at(const std::vector<real>& f, const std::vector<real>& y, real height);

/// Integral from edges[0] up to `height` of the piecewise-linear reconstruction of bin means
/// `f` on bins [edges[j], edges[j+1]]: in bin j, f[j] + g_j (y - centre_j) with g_j the
/// minmod slope of its neighbours (zero at the ends and at extrema). Each full bin contributes
/// exactly f[j] times its width (conservative), and a profile linear over three bins is integrated
/// exactly across the middle one. Heights outside the edges are clamped.
real integral_below(const std::vector<real>& f, const std::vector<real>& edges, real height);

}  // namespace sandflow::analysis
