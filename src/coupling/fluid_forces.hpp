#pragma once
// The fluid's force and torque on each grain (paper eqs. 3-9): f_fp = f_drag + f_lift + f_pg +
// f_buoy, T_fp a rotational drag. Each force is a small inline function; fluid_forces() is the
// one flat kernel over all grains that sums them, the drag law dispatched once outside its loop.
//
// Which pressure: grad p is whatever pressure gradient the caller interpolates. The hydrostatic
// part rho_f g y is not in sandflow's fluid pressure and reaches the grain as the buoyancy term
// (a p containing it, with buoyancy on as well, counts it twice). The model-B drag K = K_A / eps_f
// (drag.hpp) already carries the share of the pressure gradient that the drag itself sustains in
// a uniform suspension or bed, so the stepper decides which part of grad p the grains feel
// besides (the paper: the resolved fluctuations and, per DESIGN.md, the imposed mean driving
// gradient); docs/coupling.md spells out the choice's effect on settling.
#include <cmath>
#include <vector>

#include "core/types.hpp"
#include "coupling/drag.hpp"
#include "dem/particles.hpp"

namespace sandflow::coupling {

/// Saffman lift (paper eq. 8): C_l (rho_f mu)^0.5 d^2 (U_f - u_p) x omega / |omega|^0.5,
/// omega the fluid vorticity at the grain; zero without vorticity.
inline Vec3 saffman_lift(real c_l, real rho_f, real mu, real d, Vec3 slip, Vec3 omega) {
  const real w = norm(omega);
  if (w == 0) return {};
  return cross(slip, omega) * (c_l * std::sqrt(rho_f * mu) * d * d / std::sqrt(w));
}

/// Pressure-gradient force -V_p grad p (eq. 9 with the sign of physics: the grain is pushed
/// down the gradient; the seed prints +V_p grad p).
inline Vec3 pressure_gradient_force(real vp, Vec3 grad_p) { return grad_p * (-vp); }

/// Buoyancy -V_p rho_f g: the weight of the displaced fluid, upwards for g along -y.
inline Vec3 buoyancy(real vp, real rho_f, Vec3 g) { return g * (-vp * rho_f); }

/// Rotational drag T = pi mu d^3 (omega_f / 2 - omega_p): Stokes' torque 8 pi mu a^3 on a sphere
/// rotating at omega_p in fluid that locally rotates at half its vorticity. The paper lists T_fp
/// without a model; Stokes' law is its leading order and needs nothing but the vorticity already
/// interpolated for the lift (rotation Reynolds numbers |omega| d^2 / nu of O(10) in the bed-load
/// layer make it a lower bound).
inline Vec3 rotational_drag_torque(real mu, real d, Vec3 omega_f, Vec3 omega_p) {
  return (omega_f * 0.5 - omega_p) * (pi * mu * d * d * d);
}

/// Which forces act, the drag law, the lift coefficient, and the drag's form. `model_a`: the
/// drag is the law's model-A force eps_f K (= V_p beta / eps_s), to be used with the
/// pressure-gradient force of the whole resolved pressure and its reaction on the fluid (the
/// coupled stepper's formulation, docs/coupling.md); false: the model-B coefficient K itself.
struct FluidForceSwitches {
  bool drag = true, lift = true, pressure_gradient = true, buoyancy = true, torque = true;
  bool model_a = false;
  DragLaw law = DragLaw::syamlal_obrien;
  real c_lift = 1.6;  // paper eq. 8
};

/// Fluid values interpolated to the grain centres, one array per component, grain-indexed like
/// dem::Particles: interstitial velocity U_f, fluid fraction eps_f, pressure gradient, vorticity.
struct FluidAtGrains {
  std::vector<real> ux, uy, uz, eps, gpx, gpy, gpz, ox, oy, oz;
  void resize(std::size_t n);
  std::size_t size() const { return eps.size(); }
};

/// Writes the hydrodynamic force into p.fex/fey/fez, the torque into p.tex/tey/tez and the drag
/// coefficient K [kg/s] of each grain into k (resized). Fixed grains get theirs too: they never
/// move (the DEM ignores their forces), but the fluid feels the fixed bed through the reaction.
/// at.size() must equal p.size() (RunError otherwise). OpenMP over grains, each grain
/// independent: the same bits on any thread count.
void fluid_forces(const FluidForceSwitches& sw, FluidProps fluid, Vec3 gravity,
                  const FluidAtGrains& at, dem::Particles& p, std::vector<real>& k);

}  // namespace sandflow::coupling
