#include "cases/coupled_step.hpp"

#include <omp.h>

#include <algorithm>
#include <string>

#include "coupling/drag.hpp"
#include "coupling/interpolation.hpp"
#include "core/error.hpp"
#include "fluid/boundary.hpp"

namespace sandflow::cases {

using field::Field;
using field::Loc;

namespace {

class Timer {
 public:
  explicit Timer(double& acc) : acc_(acc), t0_(omp_get_wtime()) {}
  ~Timer() { acc_ += omp_get_wtime() - t0_; }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;

 private:
  double& acc_;
  double t0_;
};

// `g` must be the flow's grid: on a slab, the fields below are that slab's.
const grid::Grid& flow_grid(const grid::Grid& g, const fluid::FlowSolver& flow) {
  const grid::Grid& f = flow.grid();
  if (g.nx != f.nx || g.ny != f.ny || g.nz != f.nz || g.k0 != f.k0 || g.nz_global != f.nz_global)
    throw RunError("CoupledStep: the grid (" + std::to_string(g.nz) + " planes from " +
                   std::to_string(g.k0) + ") is not the flow solver's (" + std::to_string(f.nz) +
                   " planes from " + std::to_string(f.k0) + "): pass flow.grid()");
  return g;
}

}  // namespace

CoupledStep::CoupledStep(const grid::Grid& g, fluid::FlowSolver& flow, dem::System& dem,
                         const CouplingParams& prm, real rho_f)
    : g_(flow_grid(g, flow)), flow_(flow), dem_(dem), prm_(prm), rho_f_(rho_f),
      smoother_(g, {prm.bandwidth_h, prm.bandwidth_v, prm.smoothing_steps}, flow.decomposition()) {
  for (Field* f : {&eps_s_, &cell_, &ox_, &oy_, &oz_}) *f = make_field(Loc::cell);
  for (Field* f : {&sux_, &gpx_, &u0_}) *f = make_field(Loc::face_x);
  for (Field* f : {&suy_, &gpy_, &v0_}) *f = make_field(Loc::face_y);
  for (Field* f : {&suz_, &gpz_, &w0_}) *f = make_field(Loc::face_z);
}

Field CoupledStep::make_field(Loc loc) const {
  return Field(g_.nx, g_.ny, g_.nz, loc, flow_.decomposition());
}

void CoupledStep::step(bool grains_move) {
  {
    Timer t(times_.coupling);
    dem_.withdraw_external();  // the last fluid force leaves the grains' totals
    // 1; a frozen bed's solid fraction and flux stand from its first frozen step on
    if (grains_move || !frozen_grid_) grains_to_grid();
    frozen_grid_ = !grains_move;
    fluid_to_grains();    // 2
    reaction_on_fluid();  // 3
  }
  {
    Timer t(times_.fluid);
    advance_fluid();  // 4
  }
  {
    Timer t(times_.coupling);
    implicit_correction();  // 5
    dem_.restore_external();  // this one is felt from the first sub-step's opening half kick
  }
  Timer t(times_.dem);
  if (grains_move) dem_.run(prm_.substeps);  // 6
}

StepTimes CoupledStep::times() const {
  StepTimes t = times_;
  t.smoothing = smoother_.seconds();
  return t;
}

void CoupledStep::grains_to_grid() {
  Timer t(times_.averaging);
  const dem::Particles& p = dem_.particles();
  const std::size_t n = p.size();
  sort_.build(g_, p.x, p.y, p.z);
  vol_.resize(n);
  q_.resize(n);
  for (std::size_t i = 0; i < n; ++i) vol_[i] = coupling::sphere_volume(2 * p.radius[i]);
  coupling::grains_to_cells(g_, sort_, smoother_, vol_, eps_s_);
  coupling::fluid_fraction(eps_s_, prm_.eps_s_max, flow_.eps_f);
  fluid::fill_scalar_halo(flow_.eps_f, flow_.params().walls, false);
  // The solid flux eps_s U_s on the faces and its divergence, the source of the fluid's
  // continuity div(eps_f U_f) = -div(eps_s U_s) (paper eq. 1).
  const std::vector<real>* vel[3] = {&p.vx, &p.vy, &p.vz};
  Field* flux[3] = {&sux_, &suy_, &suz_};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i) q_[i] = vol_[i] * (*vel[a])[i];
    coupling::grains_to_faces(g_, sort_, smoother_, q_, cell_, *flux[a]);
  }
  // The z faces below the cells of plane 0: the periodic image, or the lower slab's.
  fluid::fill_periodic_xz(suz_);
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  const bool py = g_.periodic_y;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int im = i == 0 ? nx - 1 : i - 1;
        const real below = j > 0 ? suy_(i, j - 1, k) : (py ? suy_(i, ny - 1, k) : 0.0);
        flow_.div_src(i, j, k) = (sux_(i, j, k) - sux_(im, j, k)) * g_.dxi +
                                 (suy_(i, j, k) - below) * g_.dyfi(j) +
                                 (suz_(i, j, k) - suz_(i, j, k - 1)) * g_.dzi;
      }
}

void CoupledStep::fluid_to_grains() {
  // The pressure the grains feel: the resolved kinematic p plus the imposed driving gradient
  // dP/dx / rho = -f_drive, times rho_f (the hydrostatic part comes as the buoyancy).
  coupling::pressure_gradient(g_, flow_.p, {-flow_.driving(), -flow_.driving_y(), 0}, gpx_, gpy_,
                              gpz_);
  coupling::vorticity(g_, flow_.u, flow_.v, flow_.w, ox_, oy_, oz_);
  coupling::interpolate_to_grains(
      g_, {flow_.u, flow_.v, flow_.w, flow_.eps_f, gpx_, gpy_, gpz_, ox_, oy_, oz_},
      dem_.particles(), at_);
  for (auto* a : {&at_.gpx, &at_.gpy, &at_.gpz})
    for (real& x : *a) x *= rho_f_;
  coupling::fluid_forces(prm_.forces, {rho_f_, flow_.params().nu}, dem_.gravity(), at_,
                         dem_.particles(), k_);
}

void CoupledStep::reaction_on_fluid() {
  // f = F / rho_f on the faces: minus the averaged grain forces without the buoyancy.
  Timer t(times_.averaging);
  const std::size_t n = dem_.particles().size();
  Field* target[3] = {&flow_.fx, &flow_.fy, &flow_.fz};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i) q_[i] = -exchanged(i, a) / rho_f_;
    coupling::grains_to_faces(g_, sort_, smoother_, q_, cell_, *target[a]);
  }
  if (!prm_.implicit_drag) return;
  // The drag coefficient B = A(K) / rho_f on the faces of each direction.
  for (std::size_t i = 0; i < n; ++i) q_[i] = k_[i] / rho_f_;
  coupling::grains_to_cells(g_, sort_, smoother_, q_, cell_);
  fluid::fill_periodic_xz(cell_);  // the cells above the z faces of plane nz - 1
  coupling::cells_to_faces(g_, cell_, flow_.bx);
  coupling::cells_to_faces(g_, cell_, flow_.by);
  coupling::cells_to_faces(g_, cell_, flow_.bz);
}

void CoupledStep::advance_fluid() {
  if (flow_.params().hold_vertical_flux) {  // zero mixture flux: the fluid's is minus the grains'
    const dem::Particles& p = dem_.particles();
    real s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) s += vol_[i] * p.vy[i];
    flow_.set_vertical_flux_target(-flow_.comm().sum(s) / (g_.lx * g_.ly * g_.lz));
  }
  u0_ = flow_.u;
  v0_ = flow_.v;
  w0_ = flow_.w;
  flow_.begin_step();
  flow_.predict();
  if (prm_.implicit_drag) flow_.implicit_drag();
  flow_.project_step();
  // The drag the fluid received implicitly, rho_f B (U^n - U^{n+1}): kept as U^{n+1} - U^n.
  if (prm_.implicit_drag) {
    Field* now[3] = {&flow_.u, &flow_.v, &flow_.w};
    Field* old[3] = {&u0_, &v0_, &w0_};
    for (int a = 0; a < 3; ++a) {
      real* o = old[a]->data();
      const real* c = now[a]->data();
      const std::size_t m = old[a]->values().size();
      for (std::size_t q = 0; q < m; ++q) o[q] = c[q] - o[q];
    }
  }
  flow_.control_discharge();
  flow_.end_step();
}

void CoupledStep::implicit_correction() {
  if (!prm_.implicit_drag) return;
  Timer t(times_.averaging);
  // The grains take +K A^T(U^{n+1} - U^n): by the adjoint identity the sum over the grains
  // equals minus what the fluid received, sum_faces V rho_f B (U^n - U^{n+1}).
  dem::Particles& p = dem_.particles();
  const std::size_t n = p.size();
  std::vector<real>* force[3] = {&p.fex, &p.fey, &p.fez};
  Field* du[3] = {&u0_, &v0_, &w0_};
  for (int a = 0; a < 3; ++a) {
    fluid::fill_periodic_xz(*du[a]);  // the z faces below plane 0
    coupling::faces_to_grains(g_, sort_, smoother_, *du[a], cell_, corr_);
    for (std::size_t i = 0; i < n; ++i) (*force[a])[i] += k_[i] * corr_[i];
  }
}

real CoupledStep::exchanged(std::size_t i, int a) const {
  // The grain's hydrodynamic force less the buoyancy -V_p rho_f g, whose reaction is the
  // fluid's own weight (the formulation in the header).
  const dem::Particles& p = dem_.particles();
  const real f = a == 0 ? p.fex[i] : (a == 1 ? p.fey[i] : p.fez[i]);
  if (!prm_.forces.buoyancy) return f;
  // The volume from the radius, not vol_: after the DEM sub-steps the grains may have been
  // re-sorted or have moved to another rank.
  const Vec3 g = dem_.gravity();
  const real ga = a == 0 ? g.x : (a == 1 ? g.y : g.z);
  return f + coupling::sphere_volume(2 * p.radius[i]) * rho_f_ * ga;
}

Vec3 CoupledStep::force_on_grains() const {
  std::vector<real> s(3, 0.0);
  const std::size_t n = vol_.empty() ? 0 : dem_.particles().size();  // none before a step
  for (int a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < n; ++i) s[a] += exchanged(i, a);
  flow_.comm().sum(s);
  return {s[0], s[1], s[2]};
}

Vec3 CoupledStep::force_on_fluid() const {
  const Field* f[3] = {&flow_.fx, &flow_.fy, &flow_.fz};
  const Field* bb[3] = {&flow_.bx, &flow_.by, &flow_.bz};
  const Field* du[3] = {&u0_, &v0_, &w0_};
  const Loc loc[3] = {Loc::face_x, Loc::face_y, Loc::face_z};
  std::vector<real> t(3, 0.0);
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k < g_.nz; ++k)
      for (int j = 0; j < g_.ny; ++j) {
        const real vol = coupling::face_volume(g_, loc[a], j);
        for (int i = 0; i < g_.nx; ++i) {
          real v = (*f[a])(i, j, k);
          if (prm_.implicit_drag) v -= (*bb[a])(i, j, k) * (*du[a])(i, j, k);
          t[a] += rho_f_ * vol * v;
        }
      }
  flow_.comm().sum(t);
  return {t[0], t[1], t[2]};
}

}  // namespace sandflow::cases
