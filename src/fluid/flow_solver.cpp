#include "fluid/flow_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "fluid/momentum.hpp"
#include "fluid/vreman.hpp"
#include "fluid/wale.hpp"

namespace sandflow::fluid {

using field::Field;
using field::Loc;

FlowSolver::FlowSolver(const grid::Grid& g, FlowParams prm, const Comm& comm)
    : decomp_(std::make_shared<field::Decomposition>(comm, g.nz)),
      g_(g.slab(decomp_->k0(), decomp_->nz())), p_(prm),
      poisson_(g_, {0, 1, 1, 1}, decomp_), dt_(prm.dt) {
  for (Field* f : {&u, &fx, &bx, &us_, &eu_}) *f = make_field(Loc::face_x);
  for (Field* f : {&v, &fy, &by, &vs_, &ev_}) *f = make_field(Loc::face_y);
  for (Field* f : {&w, &fz, &bz, &ws_, &ew_}) *f = make_field(Loc::face_z);
  for (Field* f : {&p, &k, &nut, &div_src, &eps_f, &ek_, &kstar_, &s2_, &phi_})
    *f = make_field(Loc::cell);
  if (g.periodic_y != p_.walls.periodic())
    throw InputError("a periodic y direction needs periodic walls and a periodic grid");
  if (p_.hold_vertical_flux && !g.periodic_y)
    throw InputError("holding the vertical flux needs an all-periodic box (walls carry the weight)");
  if (p_.forcing == Forcing::pressure_gradient) f_drive_ = p_.f_fixed;
  eps_f.fill(1.0);
  if (p_.sgs.model == SgsModel::dynamic_vreman) dynamic_ = std::make_unique<DynamicInputs>(nut);
  scratch_.reserve(column_scratch_size(g_.ny, g_.nx, g_.periodic_y));
}

Field FlowSolver::make_field(Loc loc) const { return Field(g_.nx, g_.ny, g_.nz, loc, decomp_); }

real FlowSolver::row_mean(const Field& f, int j) const {
  real s = 0;
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int i = 0; i < g_.nx; ++i) s += f(i, j, kk);
  return comm().sum(s) / (static_cast<real>(g_.nx) * g_.nz_global);
}

real FlowSolver::bulk_velocity() const {
  // Row sums in parallel, then summed in a fixed order: the same bits for any thread count.
  std::vector<real> rows(g_.ny);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < g_.ny; ++j) {
    real r = 0;
    for (int kk = 0; kk < g_.nz; ++kk)
      for (int i = 0; i < g_.nx; ++i) r += ex(i, j, kk) * u(i, j, kk);
    rows[j] = r;
  }
  comm().sum(rows);
  real s = 0;
  for (int j = 0; j < g_.ny; ++j) s += rows[j] / (static_cast<real>(g_.nx) * g_.nz_global) * g_.dyf(j);
  return s / g_.ly;
}

real FlowSolver::divergence(const Field& a, const Field& b, const Field& c, int i, int j,
                            int kk) const {
  return (ex(i, j, kk) * a(i, j, kk) - ex(i - 1, j, kk) * a(i - 1, j, kk)) * g_.dxi +
         (ey(i, j, kk) * b(i, j, kk) - ey(i, j - 1, kk) * b(i, j - 1, kk)) * g_.dyfi(j) +
         (ez(i, j, kk) * c(i, j, kk) - ez(i, j, kk - 1) * c(i, j, kk - 1)) * g_.dzi +
         div_src(i, j, kk);
}

real FlowSolver::max_divergence() const {
  real m = 0;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) m = std::max(m, std::abs(divergence(u, v, w, i, j, kk)));
  return comm().max(m);
}

real FlowSolver::max_abs(const Field& a, const Field& b, const Field& c) const {
  real m = 0;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i)
        m = std::max({m, std::abs(a(i, j, kk)), std::abs(b(i, j, kk)), std::abs(c(i, j, kk))});
  return comm().max(m);
}

real FlowSolver::max_velocity() const { return max_abs(u, v, w); }

real FlowSolver::cfl_number(real dt) const {
  real m = 0;
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(max : m) reduction(|| : bad)
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int j = 0; j < g_.ny; ++j) {
      const real dyi = g_.dyfi(j);
      for (int i = 0; i < g_.nx; ++i) {
        const real c = std::abs(u(i, j, kk)) * g_.dxi + std::abs(v(i, j, kk)) * dyi +
                       std::abs(w(i, j, kk)) * g_.dzi;
        bad = bad || !std::isfinite(c);
        m = std::max(m, c);
      }
    }
  // Every rank must see the same verdict, or one would stop and the others wait for it.
  if (comm().any(bad)) return std::numeric_limits<real>::quiet_NaN();
  return comm().max(m) * dt;
}

std::string FlowSolver::cfl_peak(real dt) const {
  real m = -1, tx = 0, ty = 0, tz = 0;
  int row = 0;
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) {
        const real cx = std::abs(u(i, j, kk)) * g_.dxi * dt, cy = std::abs(v(i, j, kk)) * g_.dyfi(j) * dt,
                   cz = std::abs(w(i, j, kk)) * g_.dzi * dt;
        if (cx + cy + cz > m) {
          m = cx + cy + cz;
          row = j;
          tx = cx;
          ty = cy;
          tz = cz;
        }
      }
  // The rank that holds the peak reports it; the others contribute -1 (every term is >= 0).
  const bool here = m == comm().max(m);
  auto from_peak = [&](real x) { return comm().max(here ? x : -1.0); };
  const int j = static_cast<int>(from_peak(row));
  const real cx = from_peak(tx), cy = from_peak(ty), cz = from_peak(tz);
  return fmt::format("largest in cell row j = {} (y = {:.4g} m), where the x, y, z terms are "
                     "{:.3g}, {:.3g}, {:.3g}", j, g_.yc(j), cx, cy, cz);
}

real FlowSolver::diffusion_number(real dt) const {
  real m = 0;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) m = std::max(m, nut(i, j, kk));
  m = comm().max(m);
  return dt * (p_.nu + 2 * m) * (g_.dxi * g_.dxi + g_.dzi * g_.dzi);  // y diffusion implicit
}

real FlowSolver::wall_shear_bottom() const {
  if (p_.walls.bottom != Wall::no_slip) return 0;
  return p_.nu * 2 * row_mean(u, 0) * g_.dyfi(0);  // wall on the face, u(0) half a cell away
}

real FlowSolver::wall_shear_top() const {
  if (p_.walls.top != Wall::no_slip) return 0;
  return p_.nu * 2 * row_mean(u, g_.ny - 1) * g_.dyfi(g_.ny - 1);
}

void FlowSolver::update_viscosity() {
  switch (p_.sgs.model) {
    case SgsModel::none: return;  // nut stays zero
    case SgsModel::k_equation:
      filter_width(g_, p_.sgs, p_.nu, p_.walls, std::sqrt(std::abs(wall_shear_bottom())),
                   std::sqrt(std::abs(wall_shear_top())), delta_);
      k_equation_viscosity(g_, p_.sgs, delta_, k, nut);
      break;
    case SgsModel::smagorinsky:
      smagorinsky_viscosity(g_, p_.sgs, p_.nu, p_.walls, std::sqrt(std::abs(wall_shear_bottom())),
                            std::sqrt(std::abs(wall_shear_top())), s2_, nut);
      break;
    case SgsModel::vreman: vreman_viscosity(g_, p_.sgs.cv, u, v, w, nut); break;
    case SgsModel::wale: wale_viscosity(g_, p_.sgs.cw, u, v, w, nut); break;
    case SgsModel::dynamic_vreman:
      if (c_dyn_.empty() || steps_ % p_.sgs.dynamic_interval == 0) {
        update_dynamic_coefficient();
      } else {
        real* __restrict out = nut.data();
        const std::vector<real>& c = c_dyn_;
        for_each_centre_gradient(g_, u, v, w, [&](std::size_t n, int j, const real a[9], real dy) {
          out[n] = c[j] * vreman_nut(a, g_.dx, dy, g_.dz, 1.0);
        });
      }
      break;
  }
  fill_scalar_halo(nut, p_.walls, true);
}

void FlowSolver::update_dynamic_coefficient() {
  dynamic_inputs(g_, u, v, w, *dynamic_);
  std::vector<real> lm, mm;
  dynamic_row_sums(g_, *dynamic_, eps_f, lm, mm);
  // One reduction for both sums: a row's plane spans every slab.
  lm.insert(lm.end(), mm.begin(), mm.end());
  comm().sum(lm);
  mm.assign(lm.begin() + g_.ny, lm.end());
  lm.resize(g_.ny);
  dynamic_coefficient(lm, mm, c_dyn_);
  const Field& phi = dynamic_->phi;
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < g_.nz; ++kk)
    for (int j = 0; j < g_.ny; ++j)
      for (int i = 0; i < g_.nx; ++i) nut(i, j, kk) = c_dyn_[j] * phi(i, j, kk);
}

void FlowSolver::choose_dt() {
  if (p_.adapt_dt) {
    const real c1 = cfl_number(1.0), d1 = diffusion_number(1.0);
    if (!std::isfinite(c1))
      throw RunError(fmt::format("fluid: non-finite velocity at step {} (t = {:.6g} s)", steps_, time_));
    real dt = p_.dt;
    if (c1 > 0) dt = std::min(dt, p_.cfl / c1);
    dt = std::min(dt, 0.8 * diffusion_number_max / d1);
    dt_ = dt;
  }
  const real c = cfl_number(dt_), d = diffusion_number(dt_);
  if (!std::isfinite(c))
    throw RunError(fmt::format("fluid: non-finite velocity at step {} (t = {:.6g} s)", steps_, time_));
  if (c > p_.cfl_max)
    throw RunError(fmt::format("fluid: CFL number {:.3g} exceeds cfl_max = {:.3g} at step {} "
                               "(t = {:.6g} s, dt = {:.3g} s); {}", c, p_.cfl_max, steps_, time_,
                               dt_, cfl_peak(dt_)));
  if (d > diffusion_number_max)
    throw RunError(fmt::format("fluid: diffusion number {:.3g} exceeds {:.3g} at step {} "
                               "(dt = {:.3g} s)", d, diffusion_number_max, steps_, dt_));
}

void FlowSolver::project_initial() {
  fill_scalar_halo(eps_f, p_.walls, false);
  fill_velocity_halo(u, v, w, p_.walls);
  us_ = u;
  vs_ = v;
  ws_ = w;
  project(1.0, false);  // dt = 1 leaves the arithmetic of a plain projection, bit for bit
  fill_velocity_halo(u, v, w, p_.walls);
}

void FlowSolver::project(real dt, bool update_pressure) {
  // eps_f U = eps_f U* - dt grad phi with div(eps_f U) = 0 (model B: the pressure acts on the
  // mixture volume); U* is (us_, vs_, ws_), phi the pressure increment.
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  const real dti = 1 / dt;
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) phi_(i, j, kk) = divergence(us_, vs_, ws_, i, j, kk) * dti;
  poisson_.solve(phi_);
  fill_scalar_halo(phi_, p_.walls, false);
  correct(dt, false, update_pressure);
}

void FlowSolver::correct(real dt, bool drag, bool update_pressure) {
  // U = U* - dt grad phi / (eps_f + dt B) face by face; without implicit drag B does not enter
  // (eps_f + 0 B is eps_f, bit for bit).
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  const int nyv = g_.periodic_y ? ny : ny - 1;
  const real c = drag ? dt : 0.0;
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        u(i, j, kk) = us_(i, j, kk) - dt * (phi_(i + 1, j, kk) - phi_(i, j, kk)) * g_.dxi /
                                          (ex(i, j, kk) + c * bx(i, j, kk));
        w(i, j, kk) = ws_(i, j, kk) - dt * (phi_(i, j, kk + 1) - phi_(i, j, kk)) * g_.dzi /
                                          (ez(i, j, kk) + c * bz(i, j, kk));
        if (j < nyv)
          v(i, j, kk) = vs_(i, j, kk) - dt * (phi_(i, j + 1, kk) - phi_(i, j, kk)) * g_.dyci(j) /
                                            (ey(i, j, kk) + c * by(i, j, kk));
        if (update_pressure) p(i, j, kk) += phi_(i, j, kk);
      }
}

void FlowSolver::project_variable(real dt) {
  // With implicit drag U = U** - dt grad phi / (eps_f + dt B), so div(eps_f U) = 0 becomes
  // div(a grad phi) = (div(eps_f U**) + div(eps_s U_s)) / dt with a = eps_f / (eps_f + dt B).
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  if (!vpoisson_) {
    vpoisson_ = std::make_unique<VariablePoisson>(g_, 0.0, Vec3{1, 1, 1}, decomp_);
    ax_ = make_field(Loc::face_x);
    ay_ = make_field(Loc::face_y);
    az_ = make_field(Loc::face_z);
    rhs_ = make_field(Loc::cell);
  }
  const int nyv = g_.periodic_y ? ny : ny - 1;
  const real dti = 1 / dt;
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const real e = ex(i, j, kk), e_z = ez(i, j, kk);
        ax_(i, j, kk) = e / (e + dt * bx(i, j, kk));
        az_(i, j, kk) = e_z / (e_z + dt * bz(i, j, kk));
        if (j < nyv) {
          const real e_y = ey(i, j, kk);
          ay_(i, j, kk) = e_y / (e_y + dt * by(i, j, kk));
        }
        rhs_(i, j, kk) = -divergence(us_, vs_, ws_, i, j, kk) * dti;
      }
  // A nearly divergence-free U** gives a rhs of round-off: its compatibility is measured
  // against the scale of the divergence's terms, |U| / dy_min / dt.
  vpoisson_->set_rhs_scale(max_abs(us_, vs_, ws_) / g_.dy_min() * dti);
  vpoisson_->set_coefficients(ax_, ay_, az_);
  phi_.fill(0);
  last_pcg_ = vpoisson_->solve(rhs_, phi_, p_.pcg_tol, p_.pcg_max_iter);
  correct(dt, true, true);
}

void FlowSolver::begin_step() {
  // 1. time step
  fill_scalar_halo(eps_f, p_.walls, false);
  choose_dt();
  const real r = history_ ? dt_ / dt_old_ : 0.0;
  a1_ = 1 + 0.5 * r;  // AB2 (Euler on the first step)
  a0_ = 0.5 * r;
  // 2. subgrid model
  if (p_.sgs.model == SgsModel::k_equation || p_.sgs.model == SgsModel::smagorinsky)
    strain_rate_squared(g_, u, v, w, s2_);
  update_viscosity();
  if (p_.sgs.model == SgsModel::k_equation) {
    k_equation_step(g_, p_.sgs, delta_, p_.nu, p_.walls, eps_f, u, v, w, s2_, nut, dt_, a1_, a0_,
                    k, ek_, kstar_, scratch_);
    fill_scalar_halo(k, p_.walls, true);
  }
}

void FlowSolver::predict() {
  f_in_ = p_.forcing == Forcing::pressure_gradient ? p_.f_fixed : f_drive_;
  momentum_predictor(g_, p_.nu, eps_f, u, v, w, p, nut, fx, fy, fz, eu_, ev_, ew_, us_, vs_, ws_,
                     {dt_, a1_, a0_, f_in_, f_drive_y_});
  implicit_diffusion_y(g_, p_.nu, nut, p_.walls, 0.5 * dt_, us_, vs_, ws_, scratch_);
  fill_velocity_halo(us_, vs_, ws_, p_.walls);
}

void FlowSolver::implicit_drag() {
  // (eps_f + dt B) U** = eps_f U* + dt B U^n: the drag B (U_s - U_f) with U_f at the new time
  // level, face by face (B U_s is in fx, fy, fz). The projection then keeps the same factor.
  drag_active_ = true;
  const real dt = dt_;
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  const int nyv = g_.periodic_y ? ny : ny - 1;
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const real e = ex(i, j, kk), c = dt * bx(i, j, kk);
        us_(i, j, kk) = (e * us_(i, j, kk) + c * u(i, j, kk)) / (e + c);
        const real e_z = ez(i, j, kk), cz = dt * bz(i, j, kk);
        ws_(i, j, kk) = (e_z * ws_(i, j, kk) + cz * w(i, j, kk)) / (e_z + cz);
        if (j < nyv) {
          const real e_y = ey(i, j, kk), cy = dt * by(i, j, kk);
          vs_(i, j, kk) = (e_y * vs_(i, j, kk) + cy * v(i, j, kk)) / (e_y + cy);
        }
      }
  fill_velocity_halo(us_, vs_, ws_, p_.walls);
}

void FlowSolver::project_step() {
  if (drag_active_) project_variable(dt_);
  else project(dt_, true);
}

void FlowSolver::control_discharge() {
  // 5. constant discharge: a uniform correction of eps_f u returns U_b to its target.
  f_drive_ = f_in_;
  if (p_.forcing == Forcing::bulk_velocity) {
    const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
    const real du = p_.u_bulk - bulk_velocity();
#pragma omp parallel for schedule(static)
    for (int kk = 0; kk < nz; ++kk)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) u(i, j, kk) += du / ex(i, j, kk);
    const real dti = 1 / dt_;
    f_drive_ = f_in_ + du * dti;
  }
  if (p_.hold_vertical_flux) {
    // As for the discharge: the predictor applied the last step's vertical driving, and the
    // uniform correction that returns mean(eps_f v) to its target adjusts it; the driving is the
    // mean pressure gradient that carries the suspended grains' weight.
    const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
    std::vector<real> rows(ny);
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ny; ++j) {
      real r = 0;
      for (int kk = 0; kk < nz; ++kk)
        for (int i = 0; i < nx; ++i) r += ey(i, j, kk) * v(i, j, kk);
      rows[j] = r;
    }
    comm().sum(rows);
    real sum = 0;
    for (real r : rows) sum += r;
    const real dv = v_target_ - sum / static_cast<real>(g_.global_cells());
#pragma omp parallel for schedule(static)
    for (int kk = 0; kk < nz; ++kk)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) v(i, j, kk) += dv / ey(i, j, kk);
    f_drive_y_ += dv / dt_;  // the last step's driving was in the predictor: dv corrects it
  }
}

void FlowSolver::end_step() {
  fill_velocity_halo(u, v, w, p_.walls);
  fill_scalar_halo(p, p_.walls, false);
  dt_old_ = dt_;
  history_ = true;
  time_ += dt_;
  ++steps_;
  drag_active_ = false;
  if (!std::isfinite(bulk_velocity()) || !std::isfinite(f_drive_))
    throw RunError(fmt::format("fluid: non-finite velocity after step {} (t = {:.6g} s)", steps_, time_));
}

void FlowSolver::step() {
  begin_step();
  predict();
  project_step();
  control_discharge();
  end_step();
}

std::vector<real> FlowSolver::gather(const Field& f) const {
  if (comm().size() == 1) return f.values();
  // Every rank its interior planes, the first also the ghost plane below, the last the one above.
  const int first = comm().rank() == 0 ? -1 : 0;
  const int last = comm().rank() == comm().size() - 1 ? f.nz() : f.nz() - 1;
  const real* b = &f(-1, -1, first);
  const std::size_t n = static_cast<std::size_t>(last - first + 1) * f.sz();
  return comm().gather(std::vector<real>(b, b + n));
}

void FlowSolver::scatter(const std::vector<real>& all, Field& f) const {
  const std::size_t plane = f.sz();
  const std::size_t begin = static_cast<std::size_t>(g_.k0) * plane;  // global plane k0 - 1
  std::copy_n(all.begin() + static_cast<std::ptrdiff_t>(begin), f.values().size(), f.data());
}

void FlowSolver::save(ArchiveWriter& wr, const std::string& pre) const {
  std::vector<std::pair<std::string, const Field*>> fields = {
      {"u", &u}, {"v", &v}, {"w", &w}, {"p", &p}, {"k", &k}, {"eu", &eu_}, {"ev", &ev_},
      {"ew", &ew_}, {"ek", &ek_},
      // The coupling inputs: a coupled run recomputes them from the grains each step, but a
      // checkpoint must describe the state it was written in (eps_f shapes the next step).
      {"eps_f", &eps_f}, {"fx", &fx}, {"fy", &fy}, {"fz", &fz}, {"div_src", &div_src},
      {"bx", &bx}, {"by", &by}, {"bz", &bz}};
  for (const auto& [name, f] : fields) {
    auto all = gather(*f);
    if (comm().is_root()) wr.put(pre + name, all);
  }
  if (!comm().is_root()) return;
  wr.put(pre + "time", time_);
  wr.put(pre + "steps", steps_);
  wr.put(pre + "dt", dt_);
  wr.put(pre + "dt_old", dt_old_);
  wr.put(pre + "f_drive", f_drive_);
  wr.put(pre + "f_drive_y", f_drive_y_);
  wr.put(pre + "history", static_cast<int>(history_));
  if (!c_dyn_.empty()) wr.put(pre + "sgs_coefficient", c_dyn_);
}

void FlowSolver::load(const ArchiveReader& rd, const std::string& pre) {
  const std::size_t whole = static_cast<std::size_t>(g_.nx + 2) * (g_.ny + 2) * (g_.nz_global + 2);
  auto get = [&](const std::string& name, Field& f) {
    auto vals = rd.get_vector<real>(pre + name);
    if (vals.size() != whole)
      throw InputError(fmt::format("checkpoint {}: field '{}' has {} values, this grid needs {}",
                                   rd.source(), name, vals.size(), whole));
    if (comm().size() == 1) f.values() = std::move(vals);
    else scatter(vals, f);
  };
  get("u", u);
  get("v", v);
  get("w", w);
  get("p", p);
  get("k", k);
  get("eu", eu_);
  get("ev", ev_);
  get("ew", ew_);
  get("ek", ek_);
  // Checkpoints of fluid-only runs before these were saved hold none: eps_f = 1, no sources.
  if (rd.has(pre + "eps_f")) {
    get("eps_f", eps_f);
    get("fx", fx);
    get("fy", fy);
    get("fz", fz);
    get("div_src", div_src);
    get("bx", bx);
    get("by", by);
    get("bz", bz);
  }
  time_ = rd.get<real>(pre + "time");
  steps_ = rd.get<long>(pre + "steps");
  dt_ = rd.get<real>(pre + "dt");
  dt_old_ = rd.get<real>(pre + "dt_old");
  f_drive_ = rd.get<real>(pre + "f_drive");
  f_drive_y_ = rd.has(pre + "f_drive_y") ? rd.get<real>(pre + "f_drive_y") : 0.0;
  history_ = rd.get<int>(pre + "history") != 0;
  // The dynamic coefficient of the last update: without it a restart between two updates
  // would take another one and leave the uninterrupted run's path.
  c_dyn_.clear();
  if (p_.sgs.model == SgsModel::dynamic_vreman && rd.has(pre + "sgs_coefficient")) {
    c_dyn_ = rd.get_vector<real>(pre + "sgs_coefficient");
    if (c_dyn_.size() != static_cast<std::size_t>(g_.ny))
      throw InputError(fmt::format("checkpoint {}: 'sgs_coefficient' has {} rows, this grid {}",
                                   rd.source(), c_dyn_.size(), g_.ny));
  }
}

}  // namespace sandflow::fluid
