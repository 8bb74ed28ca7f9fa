#pragma once
// One step of the four-way coupled LES-DEM (paper section 2), in the order of the algorithm:
//   1. grains -> grid: eps_s, eps_f = 1 - min(eps_s, cap), the solid flux eps_s U_s and its
//      divergence (diffusion-based averaging, Sun & Xiao 2015);
//   2. fluid -> grains: U_f, eps_f, grad p and the vorticity at every grain centre; the force
//      and torque on each grain (drag, lift, pressure gradient, buoyancy: eqs. 3-9);
//   3. the reaction on the fluid: minus the averaged grain forces, and the drag coefficient;
//   4. the fluid step (predictor, implicit drag, projection, constant discharge);
//   5. the implicit part of the drag back to the grains through the averaging's adjoint, so
//      that Newton's third law between the phases holds to round-off;
//   6. dt_f / dt_p DEM sub-steps with the fluid force held, from the first sub-step's opening
//      half kick on (dem::System::withdraw_external), so that the momentum the fluid gives in
//      the step is what the grains receive in it.
//
// Formulation (Zhou et al. 2010 "set I", model A; docs/coupling.md): a grain feels the
// model-A drag eps_f K (U_f - u_p), the Saffman lift, -V_p grad(p + P_drive) of the resolved
// and the imposed driving pressure, and the buoyancy of the fluid's hydrostatic pressure
// -V_p rho_f g. The fluid, whose equations carry neither gravity nor the hydrostatic pressure,
// receives minus everything but the buoyancy (whose reaction is the fluid's own weight, balanced
// by the hydrostatic pressure against the bottom). Its equation is then model A's
// -eps_f grad p - beta (U_f - U_s) to the accuracy of the averaging, the bed's pressure drop is
// the drag law's own, and nothing is counted twice.
//
// Decomposed runs (fluid and grains in the same z slabs): each rank couples the grains it owns
// (dem::System::particles(); the ghost copies of its neighbours' grains are the DEM's own) with its slab of the fluid.
// Deposits of grains near the slab's ends spill into the halo planes and are added into the
// neighbours' cells, the operators that reach a neighbouring plane read the exchanged halos, and
// every sum over grains or faces goes through the flow's communicator: a step gives the
// one-rank result to round-off (tests/mpi/coupling_mpi_test.cpp).
#include <chrono>
#include <vector>

#include "cases/coupled_config.hpp"
#include "coupling/averaging.hpp"
#include "coupling/fluid_forces.hpp"
#include "dem/system.hpp"
#include "field/field.hpp"
#include "fluid/flow_solver.hpp"
#include "grid/grid.hpp"

namespace sandflow::cases {

/// Wall-clock seconds spent in each part of the coupled step (for `bench coupled`). Of the
/// coupling, `averaging` is the grain <-> grid chains (steps 1, 3, 5: deposit, smoothing, faces and
/// their adjoint) and `smoothing` the diffusion solves inside them.
struct StepTimes {
  double dem = 0, fluid = 0, coupling = 0, averaging = 0, smoothing = 0;
};

class CoupledStep {
 public:
  /// `g` is the flow's grid, flow.grid() (this rank's slab; RunError otherwise). Keeps
  /// references to all of them.
  CoupledStep(const grid::Grid& g, fluid::FlowSolver& flow, dem::System& dem,
              const CouplingParams& prm, real rho_f);

  /// One fluid step; with grains_move = false the bed is frozen: the fluid feels it, the grains
  /// keep their places (the frozen-bed stage), and consecutive frozen steps keep step 1's fields
  /// (the grains must not be moved between them but through step()).
  void step(bool grains_move);
  /// Step 1 alone: the solid fraction and flux on the grid from the present grains.
  void grains_to_grid();

  const field::Field& eps_s() const { return eps_s_; }
  /// The hydrodynamic force exchanged in the last step, summed over the grains (buoyancy
  /// excluded) and over the fluid (sum of rho_f V (f + B (U^n - U^{n+1})) over the faces) [N],
  /// over every rank (collective), computed when asked (diagnostics), not every step. Newton's third law: they cancel to
  /// round-off. Valid until the grains move on (ask before their next step).
  Vec3 force_on_grains() const;
  Vec3 force_on_fluid() const;
  StepTimes times() const;

 private:
  void fluid_to_grains();
  void reaction_on_fluid();
  void advance_fluid();
  void implicit_correction();
  /// Component a of grain i's force that the fluid feels in return (buoyancy aside).
  real exchanged(std::size_t i, int a) const;
  /// A field of the flow's slab (with its decomposition, whose neighbours fill the z halo).
  field::Field make_field(field::Loc loc) const;

  const grid::Grid& g_;
  fluid::FlowSolver& flow_;
  dem::System& dem_;
  CouplingParams prm_;
  real rho_f_;
  coupling::CellSort sort_;
  coupling::Smoother smoother_;
  coupling::FluidAtGrains at_;
  // Per grain this rank owns: volume, a deposited quantity, K, a correction.
  std::vector<real> vol_, q_, k_, corr_;
  field::Field eps_s_, cell_, sux_, suy_, suz_, gpx_, gpy_, gpz_, ox_, oy_, oz_;
  field::Field u0_, v0_, w0_;  // U^n, for the implicit part of the drag
  StepTimes times_;
  bool frozen_grid_ = false;  // step 1's fields are those of the frozen grains (set by step(false))
};

}  // namespace sandflow::cases
