#pragma once
// Vreman's subgrid model (Vreman 2004, Phys. Fluids 16, 3670), an algebraic eddy viscosity
// that adapts to the resolved flow without a test filter, plane averaging or wall distance:
//   alpha_ij = d u_j / d x_i,  beta_ij = sum_m Delta_m^2 alpha_mi alpha_mj,
//   B = beta_11 beta_22 - beta_12^2 + beta_11 beta_33 - beta_13^2 + beta_22 beta_33 - beta_23^2,
//   nu_t = c sqrt(B / (alpha_ij alpha_ij))      (nu_t = 0 where alpha_ij alpha_ij = 0),
// Delta_m the cell widths dx, dy(j), dz (anisotropic cells need no effective width). B = 0 for
// a gradient with one non-zero column or row (pure shear: laminar parallel flows keep
// nu_t = 0); near a no-slip wall nu_t falls like y without a damping function. It is computed
// from the interstitial velocity U of the volume-filtered equations: eps_f multiplies the
// stress in the momentum equation, not the model (no wall distance, so a grain bed or a
// free-slip top needs nothing special).
#include <algorithm>
#include <cmath>
#include <limits>

#include "field/field.hpp"
#include "grid/grid.hpp"

namespace sandflow::fluid {

/// Vreman's nu_t from a velocity gradient a[3 * i + j] = d u_j / d x_i and the cell widths
/// (dx, dy, dz). Inline: the cell kernel's loop vectorises only with it.
inline real vreman_nut(const real a[9], real dx, real dy, real dz, real c) {
  const real d0 = dx * dx, d1 = dy * dy, d2 = dz * dz;
  const real b11 = d0 * a[0] * a[0] + d1 * a[3] * a[3] + d2 * a[6] * a[6];
  const real b22 = d0 * a[1] * a[1] + d1 * a[4] * a[4] + d2 * a[7] * a[7];
  const real b33 = d0 * a[2] * a[2] + d1 * a[5] * a[5] + d2 * a[8] * a[8];
  const real b12 = d0 * a[0] * a[1] + d1 * a[3] * a[4] + d2 * a[6] * a[7];
  const real b13 = d0 * a[0] * a[2] + d1 * a[3] * a[5] + d2 * a[6] * a[8];
  const real b23 = d0 * a[1] * a[2] + d1 * a[4] * a[5] + d2 * a[7] * a[8];
  const real bb = b11 * b22 - b12 * b12 + b11 * b33 - b13 * b13 + b22 * b33 - b23 * b23;
  const real aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3] + a[4] * a[4] +
                  a[5] * a[5] + a[6] * a[6] + a[7] * a[7] + a[8] * a[8];
  // B >= 0 in exact arithmetic (a sum of principal minors of a positive semi-definite matrix);
  // the clip removes round-off below zero. aa = 0 implies B = 0: the floor on aa gives nu_t = 0
  // there without a branch (which would keep the cell loop from vectorising).
  return c * std::sqrt(std::max<real>(0, bb) / std::max(aa, std::numeric_limits<real>::min()));
}

/// nu_t at cell centres: the nine gradients at the centre (diagonal from the cell's faces,
/// off-diagonal the mean of the four surrounding edge differences). Velocity ghosts filled.
void vreman_viscosity(const grid::Grid& g, real c, const field::Field& u, const field::Field& v,
                      const field::Field& w, field::Field& nut);

}  // namespace sandflow::fluid
