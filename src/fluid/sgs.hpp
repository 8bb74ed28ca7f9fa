#pragma once
// Subgrid-scale closures: an eddy viscosity nu_t at cell centres, nu_t = 0 for "none" (DNS,
// laminar). The model is chosen once from the config; each kernel is a flat loop specialised
// for its model (no per-cell dispatch).
//  - k_equation (Yoshizawa 1985; the paper's model, OpenFOAM kEqn constants): transport of the
//    subgrid kinetic energy k, volume-filtered with the fluid fraction eps_f as the momentum
//    equation (paper eq. 2; the form of OpenFOAM-based CFD-DEM kEqn models with alpha):
//    d(eps_f k)/dt + div(eps_f U k) = div(eps_f (nu + nu_t) grad k) + eps_f (P - eps), with
//    P = 2 nu_t S:S, eps = C_e k^1.5 / Delta, nu_t = C_k sqrt(k) Delta, Delta = (dx dy dz)^(1/3)
//    or, near no-slip walls, the van Driest-damped width of OpenFOAM's vanDriest delta,
//    min((dx dy dz)^(1/3), (kappa / C_delta) y (1 - exp(-y+/A+))), kappa = 0.41, C_delta = 0.158.
//  - smagorinsky: nu_t = (C_s D Delta)^2 sqrt(2 S:S), D = 1 - exp(-y+/A+) (van Driest damping,
//    y+ from the plane-averaged wall shear of the nearest no-slip wall).
//  - vreman: the algebraic model of Vreman (2004), fluid/vreman.hpp.
//  - dynamic_vreman: Vreman's model with a coefficient per cell row from the Germano identity,
//    fluid/dynamic_vreman.hpp.
//  - wale: the algebraic model of Nicoud & Ducros (1999), fluid/wale.hpp.
#include <cmath>
#include <string>
#include <vector>

#include "field/field.hpp"
#include "fluid/boundary.hpp"
#include "fluid/implicit_y.hpp"
#include "grid/grid.hpp"

namespace sandflow::fluid {

enum class SgsModel { none, smagorinsky, k_equation, vreman, dynamic_vreman, wale };

struct SgsParams {
  SgsModel model = SgsModel::k_equation;
  real ck = 0.094, ce = 1.048;  // one-equation model (OpenFOAM kEqn defaults)
  real cs = 0.1, a_plus = 26;   // Smagorinsky constant, van Driest damping length
  bool van_driest_delta = true;  // k_equation: damp the filter width near no-slip walls
  real cv = 0.025;               // Vreman's c = 2.5 C_s^2 with C_s = 0.1 (fluid/vreman.hpp)
  // dynamic_vreman: steps between updates of the coefficient (a plane average that changes on
  // the time scale of the large eddies, hundreds of steps); nu_t follows the flow every step.
  int dynamic_interval = 5;
  real cw = 0.325;  // WALE's C_w (fluid/wale.hpp)
};

/// The models' names in configs and on the command line, the paper's first.
const std::vector<std::string>& sgs_model_names();
/// The model of a name of sgs_model_names() (InputError for any other).
SgsModel sgs_model_from_string(const std::string& name);

inline constexpr real karman = 0.41, c_delta = 0.158;

inline real k_equation_nut(real k, real delta, real ck) { return ck * std::sqrt(k) * delta; }
inline real sgs_production(real nut, real s2) { return 2 * nut * s2; }
inline real k_equation_dissipation(real k, real delta, real ce) {
  return ce * k * std::sqrt(k) / delta;
}
inline real van_driest(real yplus, real a_plus) { return 1 - std::exp(-yplus / a_plus); }
inline real smagorinsky_nut(real s2, real delta, real cs, real damping) {
  const real l = cs * damping * delta;
  return l * l * std::sqrt(2 * s2);
}

/// s2 = S_ij S_ij at cell centres (off-diagonal parts: squares averaged from the four edges).
/// Velocity ghosts must be filled.
void strain_rate_squared(const grid::Grid& g, const field::Field& u, const field::Field& v,
                         const field::Field& w, field::Field& s2);

/// Filter width of each cell row: (dx dy dz)^(1/3), damped near no-slip walls when
/// p.van_driest_delta (y+ from each wall's plane-averaged friction velocity).
void filter_width(const grid::Grid& g, const SgsParams& p, real nu, const Walls& walls,
                  real utau_bottom, real utau_top, std::vector<real>& delta);

/// nu_t from k (k_equation), delta per cell row.
void k_equation_viscosity(const grid::Grid& g, const SgsParams& p, const std::vector<real>& delta,
                          const field::Field& k, field::Field& nut);

/// nu_t from the strain rate with van Driest damping; u_tau of each wall from its mean shear.
void smagorinsky_viscosity(const grid::Grid& g, const SgsParams& p, real nu, const Walls& walls,
                           real utau_bottom, real utau_top, const field::Field& s2,
                           field::Field& nut);

/// One step of the volume-filtered k equation for eps_f k (eps_f frozen within the step, face
/// values the mean of two cells): convection and x/z diffusion AB2 (history in ek), production
/// explicit, dissipation linearised (C_e sqrt(k^n)/Delta k^{n+1}) and wall-normal diffusion
/// backward-Euler implicit (cyclic columns in periodic boxes); k is clipped at zero afterwards
/// (central convection can undershoot). k holds k^n on entry (ghosts filled) and k^{n+1} on
/// exit; eps is the fluid fraction at cell centres (ghosts filled, 1 in pure fluid); kstar is
/// scratch.
void k_equation_step(const grid::Grid& g, const SgsParams& p, const std::vector<real>& delta,
                     real nu, const Walls& walls, const field::Field& eps, const field::Field& u,
                     const field::Field& v, const field::Field& w, const field::Field& s2,
                     const field::Field& nut, real dt, real a1, real a0, field::Field& k,
                     field::Field& ek, field::Field& kstar, ColumnScratch& scratch);

}  // namespace sandflow::fluid
