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
#include "field/field.hpp"
#include "grid/grid.hpp"

namespace sandflow::fluid {

/// Vreman's nu_t from a velocity gradient alpha[3 * i + j] = d u_j / d x_i and the cell widths
/// (dx, dy, dz).
real vreman_nut(const real alpha[9], real dx, real dy, real dz, real c);

/// nu_t at cell centres: the nine gradients at the centre (diagonal from the cell's faces,
/// off-diagonal the mean of the four surrounding edge differences). Velocity ghosts filled.
void vreman_viscosity(const grid::Grid& g, real c, const field::Field& u, const field::Field& v,
                      const field::Field& w, field::Field& nut);

}  // namespace sandflow::fluid
