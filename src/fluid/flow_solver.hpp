#pragma once
// The incompressible (volume-filtered) Navier-Stokes stepper on the staggered channel grid, one
// fractional step per call (the order of CaNS):
//   1. time step from CFL and diffusion numbers (adapted, or checked: RunError above the limits)
//   2. subgrid viscosity nu_t (and the k-equation step)
//   3. momentum predictor: AB2 explicit terms, Crank-Nicolson wall-normal diffusion (walls or
//      periodic y)
//   4. projection: D G phi = (div U* + div(eps_s U_s)) / dt by the FFT-tridiagonal solver,
//      U = U* - dt G phi, p += phi (incremental pressure correction)
//   5. constant discharge: a uniform streamwise correction returns U_b to its target; the
//      driving acceleration of the step (= -dP/dx / rho) is kept for diagnostics.
// Coupling inputs (eps_f = 1 and zero sources here; the grain coupling fills them): the fluid
// volume fraction eps_f at cell centres, the force on the fluid per unit volume divided by
// rho_f on the faces (fx, fy, fz) and the divergence source div(eps_s U_s) at cell centres. The
// transported variable is eps_f U (paper eq. 2, model B: the whole pressure gradient acts on
// it), so the projection D G phi = (div(eps_f U*) + div(eps_s U_s)) / dt keeps a constant
// coefficient and the direct solver is exact for any eps_f. The k equation transports eps_f k
// likewise. eps_f is frozen within a step; its face value is the mean of the two cells. U_b is
// the superficial bulk velocity mean(eps_f u).
// Decomposed runs: each rank steps its slab in z (field/decomposition.hpp) of the grid it is
// given; every global quantity (bulk velocity, CFL number, wall shear, ...) is reduced over the
// ranks through the communicator and is the same on every rank.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "field/field.hpp"
#include "fluid/boundary.hpp"
#include "fluid/dynamic_vreman.hpp"
#include "fluid/implicit_y.hpp"
#include "fluid/sgs.hpp"
#include "fluid/spectral_solver.hpp"
#include "fluid/variable_poisson.hpp"
#include "grid/grid.hpp"
#include "core/archive.hpp"

namespace sandflow::fluid {

enum class Forcing { bulk_velocity, pressure_gradient };

struct FlowParams {
  real nu = 1e-6;  // kinematic viscosity [m^2/s]
  Walls walls;
  SgsParams sgs;
  Forcing forcing = Forcing::bulk_velocity;
  real u_bulk = 0;   // target bulk velocity [m/s] (bulk_velocity forcing)
  real f_fixed = 0;  // fixed driving acceleration -dP/dx / rho [m/s^2] (pressure_gradient)
  real dt = 1e-3;    // fixed step, or the largest step when adapting [s]
  bool adapt_dt = false;
  real cfl = 0.5;      // target CFL number when adapting
  // A larger CFL number stops the run (RunError), as does a diffusion number above its limit:
  // the explicit convection's margin, not proof of a blow-up (docs/fluid.md, open channel).
  real cfl_max = 1.0;
  // All-periodic boxes with grains: hold the mean vertical mixture flux at zero by a uniform
  // vertical driving (the mean pressure gradient that carries the suspension's weight).
  bool hold_vertical_flux = false;
  // Projection with implicit drag (variable coefficient, PCG): relative tolerance, iterations.
  real pcg_tol = 1e-10;
  int pcg_max_iter = 200;
};

/// Explicit wall-parallel diffusion stays stable (AB2) below this diffusion number
/// dt (nu + 2 nu_t) (1/dx^2 + 1/dz^2) (y diffusion is implicit, with walls and periodic).
inline constexpr real diffusion_number_max = 0.25;

class FlowSolver {
 public:
  /// `g` is the whole domain; the solver keeps the slab of this rank of `comm` (all of it on
  /// one rank). InputError when the grid cannot be split over the ranks.
  FlowSolver(const grid::Grid& g, FlowParams p, const Comm& comm = Comm::self());

  /// This rank's slab of the grid (local k; the whole grid on one rank).
  const grid::Grid& grid() const { return g_; }
  const Comm& comm() const { return decomp_->comm(); }
  const field::DecompositionPtr& decomposition() const { return decomp_; }
  const FlowParams& params() const { return p_; }

  // State: velocity on the faces, kinematic pressure p/rho, subgrid k and viscosity at centres.
  field::Field u, v, w, p, k, nut;
  // Coupling inputs.
  field::Field fx, fy, fz, div_src, eps_f;
  // Implicit drag coefficient B / rho_f on the faces [1/s]: the force on the fluid per unit
  // volume is rho_f B (U_s - U_f) with U_f at the new time level; B U_s goes into fx, fy, fz.
  // Read only by implicit_drag().
  field::Field bx, by, bz;

  /// Makes (u, v, w) discretely divergence-free (initial conditions); fills the ghosts.
  void project_initial();
  /// One fractional step (see above). Throws RunError on a non-finite field or blown CFL.
  void step();

  // The phases of step(), in order, for a coupled stepper that acts between them:
  //   begin_step, predict, [implicit_drag], project_step, control_discharge, end_step.
  /// 1-2: the time step, the AB2 weights, the subgrid viscosity and the k-equation step.
  void begin_step();
  /// 3: the momentum predictor U* with the forces fx, fy, fz and implicit y diffusion.
  void predict();
  /// 3b: the drag B (U_s - U_f^{n+1}) made implicit face by face (coupled runs, dense beds);
  /// the next project_step() then solves the variable-coefficient projection.
  void implicit_drag();
  /// 4: the projection: div(eps_f U) + div(eps_s U_s) = 0, p += phi.
  void project_step();
  /// 5: constant discharge (bulk_velocity forcing): a uniform correction of eps_f u.
  void control_discharge();
  /// Halos, the clock, and the finite check.
  void end_step();
  /// The PCG result of the last variable-coefficient projection.
  const PcgResult& last_pcg() const { return last_pcg_; }

  real time() const { return time_; }
  long steps() const { return steps_; }
  /// The step the next call of step() takes (fixed dt, or the adapted one once stepping).
  real dt() const { return dt_; }
  /// Sets the next step (fixed-step runs; the outer loop of a coupled run).
  void set_dt(real dt) { dt_ = dt; }
  /// Driving acceleration -dP/dx / rho applied in the last step [m/s^2].
  real driving() const { return f_drive_; }
  /// Vertical driving -dP/dy / rho of the last step (hold_vertical_flux) [m/s^2].
  real driving_y() const { return f_drive_y_; }
  /// The mean superficial vertical fluid velocity that hold_vertical_flux keeps: minus the
  /// grains' mean flux eps_s v_s, set by the coupled step before each fluid step [m/s].
  void set_vertical_flux_target(real target) { v_target_ = target; }
  /// Superficial bulk velocity: volume mean of eps_f u [m/s].
  real bulk_velocity() const;
  /// Largest |div(eps_f U) + div(eps_s U_s)| over the cells [1/s].
  real max_divergence() const;
  real max_velocity() const;
  /// Convective CFL number and diffusion number of a step dt with the present fields.
  real cfl_number(real dt) const;
  real diffusion_number(real dt) const;
  /// Plane-averaged wall shear stress / rho at the bottom and top walls [m^2/s^2] (0 where the
  /// wall is not no-slip).
  real wall_shear_bottom() const;
  real wall_shear_top() const;

  /// A checkpoint holds the whole domain as one rank has it: save() gathers the slabs to the
  /// root, which alone writes into `w`; load() gives every rank its slab of the stored arrays,
  /// so a run written on N ranks goes on on M. Both collective.
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);
  /// The whole-domain array of a field of this solver, ghost planes included (the layout of a
  /// one-rank Field's values()), on the root; empty elsewhere. Collective.
  std::vector<real> gather(const field::Field& f) const;
  /// This rank's slab, ghost planes included, of a whole-domain array in that layout.
  void scatter(const std::vector<real>& all, field::Field& f) const;

 private:
  /// (u, v, w) from the predicted (us_, vs_, ws_): div(eps_f U) = 0, optionally p += phi.
  void project(real dt, bool update_pressure);
  void project_variable(real dt);
  /// The velocity correction of both projections (with or without the implicit drag's B).
  void correct(real dt, bool drag, bool update_pressure);
  /// Largest |value| of three face fields (interiors).
  real max_abs(const field::Field& a, const field::Field& b, const field::Field& c) const;
  void update_viscosity();
  /// dynamic_vreman: c of each row (sums of this rank's rows over all ranks).
  void update_dynamic_coefficient();
  void choose_dt();
  /// Where the CFL number of a step dt peaks: the cell row, its height and the x, y and z
  /// terms |u| dt/dx, |v| dt/dy, |w| dt/dz there (the message of a run cfl_max stops; a
  /// stretched grid's fine rows may set it, not the fastest flow). Collective.
  std::string cfl_peak(real dt) const;
  /// Mean of row j over x and z (all ranks).
  real row_mean(const field::Field& f, int j) const;
  /// A field of this slab at `loc`.
  field::Field make_field(field::Loc loc) const;
  // eps_f on the x, y, z faces of cell (i, j, k).
  real ex(int i, int j, int l) const { return 0.5 * (eps_f(i, j, l) + eps_f(i + 1, j, l)); }
  real ey(int i, int j, int l) const { return 0.5 * (eps_f(i, j, l) + eps_f(i, j + 1, l)); }
  real ez(int i, int j, int l) const { return 0.5 * (eps_f(i, j, l) + eps_f(i, j, l + 1)); }
  real divergence(const field::Field& a, const field::Field& b, const field::Field& c, int i,
                  int j, int l) const;

  field::DecompositionPtr decomp_;
  grid::Grid g_;
  FlowParams p_;
  field::Field us_, vs_, ws_, eu_, ev_, ew_, ek_, kstar_, s2_, phi_;
  SpectralSolver poisson_;
  ColumnScratch scratch_;
  std::vector<real> delta_;  // filter width per cell row (k_equation)
  std::unique_ptr<DynamicInputs> dynamic_;  // dynamic_vreman
  std::vector<real> c_dyn_;                 // its coefficient per cell row
  std::unique_ptr<VariablePoisson> vpoisson_;  // built at the first implicit-drag step
  field::Field ax_, ay_, az_, rhs_;
  PcgResult last_pcg_;
  real time_ = 0, dt_, dt_old_ = 0, f_drive_ = 0;
  real a1_ = 1, a0_ = 0, f_in_ = 0;  // AB2 weights and driving of the step in progress
  real f_drive_y_ = 0, v_target_ = 0;
  long steps_ = 0;
  bool history_ = false;  // AB2 history present (false before the first step)
  bool drag_active_ = false;  // implicit_drag() ran in this step
};

}  // namespace sandflow::fluid
