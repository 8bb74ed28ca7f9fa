#pragma once
// The momentum predictor of the fractional-step method: second-order central differences on
// the staggered grid, convection in divergence form with averaged transporting velocities
// (energy-conserving for a divergence-free field), the stress div(2 (nu + nu_t) S) split into
// an explicit part and the wall-normal part d/dy((nu + nu_t) dq/dy), which is Crank-Nicolson
// implicit so the wall-refined cells do not limit the step (cyclic columns in periodic boxes).
// Time: Adams-Bashforth 2 for the explicit terms (variable-step coefficients a1, a0).
#include "field/field.hpp"
#include "fluid/boundary.hpp"
#include "fluid/implicit_y.hpp"
#include "grid/grid.hpp"

namespace sandflow::fluid {

struct PredictorStep {
  real dt;           // this step
  real a1, a0;       // AB2 weights of E^n and E^{n-1}: 1 + r/2, r/2 with r = dt/dt_old
  real f_drive;      // uniform streamwise driving acceleration (mean pressure gradient / rho)
  real f_drive_y = 0;  // uniform vertical driving (all-periodic suspensions), likewise
};

/// Volume-filtered form (paper eq. 2, model B) for m = eps_f U on the faces:
/// m* = m + dt (a1 E - a0 E_old) + dt (-grad p + f) + eps_f dt/2 Dy U, with
/// E = -div(eps_f U U) + eps_f div(2 (nu + nu_t) S)_explicit; returns U* = m* / eps_f (face
/// value of eps_f: mean of the two cells) in (us, vs, ws); E_old is replaced by E.
/// p is the kinematic pressure (p / rho); f = (fx, fy, fz) = F / rho_f, F the force per unit
/// volume on the fluid. eps (cell-centred, ghosts filled) is 1 in pure fluid.
void momentum_predictor(const grid::Grid& g, real nu, const field::Field& eps,
                        const field::Field& u, const field::Field& v, const field::Field& w, const field::Field& p,
                        const field::Field& nut, const field::Field& fx, const field::Field& fy,
                        const field::Field& fz, field::Field& eu, field::Field& ev,
                        field::Field& ew, field::Field& us, field::Field& vs, field::Field& ws,
                        const PredictorStep& s);

/// Solves (I - h Dy) q = q* for the three components in place (eps_f factors out: the
/// implicit part of eps_f div(tau) is eps_f Dy U) (h = dt/2 for Crank-Nicolson),
/// Dy the wall-normal stress operator with viscosity nu + nu_t and the walls' ghost rules, or
/// periodic (cyclic columns: every v face is an unknown).
void implicit_diffusion_y(const grid::Grid& g, real nu, const field::Field& nut,
                          const Walls& walls, real h, field::Field& us, field::Field& vs,
                          field::Field& ws, ColumnScratch& scratch);

}  // namespace sandflow::fluid
