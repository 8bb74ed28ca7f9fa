#pragma once
// Where every staggered value sits: the one layout of fluid, coupling, analysis and tests. It is
// the layout the fluid's stencils are written in (CaNS's): a face value belongs to the cell below
// it in its own direction, so value (i, j, k) of a field of location `loc` sits at
//   cell    (xc(i),   yc(j),   zc(k))
//   face_x  (xf(i+1), yc(j),   zc(k))     the x face between cells i and i+1
//   face_y  (xc(i),   yf(j+1), zc(k))     the y face between rows j and j+1 (j = -1: bottom wall)
//   face_z  (xc(i),   yc(j),   zf(k+1))   the z face between planes k and k+1
// The divergence of cell i is then a(i) - a(i-1), the gradient on face i is p(i+1) - p(i), and a
// cell value moves to the face above it as (c(i) + c(i+1)) / 2.
#include "core/types.hpp"
#include "field/field.hpp"
#include "grid/grid.hpp"

namespace sandflow::field {

/// Value i of a field at `loc` sits at x = (i + x_shift(loc)) dx; likewise in z (global plane
/// index k0 + k).
constexpr real x_shift(Loc loc) { return loc == Loc::face_x ? 1.0 : 0.5; }
constexpr real z_shift(Loc loc) { return loc == Loc::face_z ? 1.0 : 0.5; }

/// The point of value (i, j, k) of a field at `loc` (ghost indices included: j = -1 and ny are
/// the mirrored ghost centres yc(-1), yc(ny); a y-face ghost row j = ny sits at the mirror of
/// yf(ny - 1) across the top wall).
inline Vec3 position(const grid::Grid& g, Loc loc, int i, int j, int k) {
  real y;
  if (loc == Loc::face_y)
    y = j < g.ny ? g.yf(j + 1) : 2 * g.ly - g.yf(g.ny - 1);
  else
    y = g.yc(j);
  return {(i + x_shift(loc)) * g.dx, y, (g.k0 + k + z_shift(loc)) * g.dz};
}

}  // namespace sandflow::field
