// The coupled step against physics and conservation: a lone grain settling in quiescent water
// reaches the drag law's terminal velocity; Newton's third law between the phases holds to
// round-off in every step; the step gives the same bits on 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "cases/coupled_step.hpp"
#include "coupling/interpolation.hpp"
#include "coupling/settling.hpp"

using namespace sandflow;

namespace {

constexpr real d_p = 0.5e-3, rho_s = 2500, rho_f = 1000, nu = 1.5e-6;

// A closed box of still water (no-slip bottom and top, periodic x and z), no subgrid model.
struct Tank {
  grid::Grid g;
  fluid::FlowSolver flow;
  dem::System dem;
  cases::CouplingParams prm;
  Tank(int nx, int ny, int nz, real lx, real ly, real lz, real dt_f, real b)
      : g(nx, ny, nz, lx, ly, lz, grid::Stretch::uniform, 0), flow(g, params(dt_f)) {
    dem::Material m;
    m.density = rho_s;
    dem.materials().add(m);
    dem::Domain d;
    d.lo = {0, 0, 0};
    d.hi = {lx, ly, lz};
    d.wall_bottom = d.wall_top = true;
    dem.set_domain(d);
    dem.set_dt(1e-6);
    prm.bandwidth_h = prm.bandwidth_v = b;
    prm.substeps = std::lround(dt_f / 1e-6);
    prm.forces.model_a = true;
  }
  static fluid::FlowParams params(real dt_f) {
    fluid::FlowParams f;
    f.nu = nu;
    f.walls = {fluid::Wall::no_slip, fluid::Wall::no_slip};
    f.sgs.model = fluid::SgsModel::none;
    f.forcing = fluid::Forcing::pressure_gradient;
    f.f_fixed = 0;
    f.dt = dt_f;
    return f;
  }
};

}  // namespace

// Paper Table 1: a lone grain settles at about 0.06 m/s. Tolerance 2 % (the issue's): what
// separates the grain's fall from the force balance's w_t in still water is the water it drags
// along, the reaction spread over the kernel, of order 0.4 d / b times the Stokes share of the
// drag: about 1 % with b = 8 d_p here. The grain falls through the centres of its cells, where
// the deposit puts its reaction: on a cell face it would sit half a cell beside it, and the water
// it drags down would push it sideways (1.7e-3 w_t measured).
TEST(CoupledStep, LoneGrainSettlesAtTheDragLawsTerminalVelocity) {
  Tank t(8, 40, 8, 0.008, 0.040, 0.008, 5e-4, 8 * d_p);
  t.dem.particles().add(0, dem::Kind::mobile, 0, d_p / 2, rho_s, {0.0045, 0.035, 0.0045});
  t.dem.init();
  cases::CoupledStep step(t.g, t.flow, t.dem, t.prm, rho_f);
  for (int s = 0; s < 120; ++s) step.step(true);  // 0.06 s: about ten relaxation times
  const real w_t = coupling::settling_velocity(coupling::DragLaw::syamlal_obrien, 1.0,
                                               {d_p, rho_s}, {rho_f, nu}, 9.81);
  const dem::Particles& p = t.dem.particles();
  EXPECT_NEAR(w_t, 0.0573, 0.0005);
  EXPECT_NEAR(-p.vy[0], w_t, 0.02 * w_t) << "fall " << -p.vy[0] << " m/s, w_t " << w_t;
  // The grain's slip against the water at its centre balances its submerged weight exactly as
  // the law says (the velocity at the grain is that of the last fluid step: 0.5 % allows the
  // grain's change over one step).
  const real uf = coupling::interpolate(t.g, t.flow.v, p.x[0], p.y[0], p.z[0]);
  const real eps = coupling::interpolate(t.g, t.flow.eps_f, p.x[0], p.y[0], p.z[0]);
  const real w_local = coupling::settling_velocity(coupling::DragLaw::syamlal_obrien, eps,
                                                   {d_p, rho_s}, {rho_f, nu}, 9.81);
  EXPECT_GT(eps, 0.99);
  EXPECT_NEAR(uf - p.vy[0], w_local / eps, 0.03 * w_local)
      << "slip " << uf - p.vy[0] << ", balance " << w_local;
  EXPECT_LT(std::abs(p.vx[0]) + std::abs(p.vz[0]), 1e-3 * w_t);  // straight down
  std::printf("lone grain: falls at %.5f m/s, w_t %.5f m/s (%+.2f %%), slip %.5f m/s; "
              "dem %.2f s, fluid %.2f s, coupling %.2f s\n",
              -p.vy[0], w_t, 100 * (-p.vy[0] / w_t - 1), uf - p.vy[0], step.times().dem,
              step.times().fluid, step.times().coupling);
}

namespace {

// A loose random suspension of moving grains in a tank with a sheared flow: every force term
// is active, the drag implicit.
void fill_suspension(Tank& t, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> u(0, 1);
  const real lx = t.g.lx, ly = t.g.ly, lz = t.g.lz;
  for (int i = 0; i < n; ++i) {
    const Vec3 x{u(rng) * lx, d_p + u(rng) * (ly - 2 * d_p), u(rng) * lz};
    const Vec3 v{0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5)};
    t.dem.particles().add(i, dem::Kind::mobile, 0, d_p / 2, rho_s, x, v);
  }
  t.dem.set_allow_large_dt(true);
  t.dem.init();
  for (int k = 0; k < t.g.nz; ++k)
    for (int j = 0; j < t.g.ny; ++j)
      for (int i = 0; i < t.g.nx; ++i) t.flow.u(i, j, k) = 0.3 * t.g.yc(j) / ly + 0.02 * std::sin(i + 2 * k);
  t.flow.project_initial();
}

}  // namespace

// The force the grains get from the fluid (buoyancy aside) and the force the fluid gets from
// the grains, explicit and implicit parts, cancel in every step: 1e-12 of the force scale
// allows the round-off of sums over a few hundred grains and a thousand faces (observed 1e-15).
TEST(CoupledStep, NewtonsThirdLawBetweenThePhasesEveryStep) {
  Tank t(8, 16, 8, 0.008, 0.008, 0.008, 2e-4, 3 * d_p);
  fill_suspension(t, 300, 7);
  t.flow.p.fill(0);
  cases::CoupledStep step(t.g, t.flow, t.dem, t.prm, rho_f);
  for (int s = 0; s < 5; ++s) {
    step.step(true);
    const Vec3 a = step.force_on_grains(), b = step.force_on_fluid();
    const real scale = std::max(std::abs(a.x), std::abs(a.y));
    ASSERT_GT(scale, 0);
    EXPECT_LT(std::abs(a.x + b.x), 1e-12 * scale) << "step " << s;
    EXPECT_LT(std::abs(a.y + b.y), 1e-12 * scale) << "step " << s;
    EXPECT_LT(std::abs(a.z + b.z), 1e-12 * scale) << "step " << s;
  }
}

TEST(CoupledStep, SameBitsOnOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Tank t(8, 16, 8, 0.008, 0.008, 0.008, 2e-4, 3 * d_p);
    fill_suspension(t, 300, 11);
    t.dem.set_threads(threads);
    cases::CoupledStep step(t.g, t.flow, t.dem, t.prm, rho_f);
    for (int s = 0; s < 3; ++s) step.step(true);
    std::vector<real> out = t.flow.u.values();
    const auto& p = t.dem.particles();
    out.insert(out.end(), p.x.begin(), p.x.end());
    out.insert(out.end(), p.vy.begin(), p.vy.end());
    out.insert(out.end(), p.fex.begin(), p.fex.end());
    return out;
  };
  const int before = omp_get_max_threads();
  const auto a = run(1), b = run(2);
  omp_set_num_threads(before);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
}

namespace {

// An all-periodic box of n^3 cells with one grain at the centre of each: a simple cubic lattice
// of solid fraction eps_s, so the averaged eps_s is uniform and every grain sees the same fluid.
struct LatticeBox {
  real a;  // lattice spacing = cell size
  grid::Grid g;
  fluid::FlowSolver flow;
  dem::System dem;
  LatticeBox(real eps_s, int n, fluid::FlowParams f)
      : a(d_p * std::cbrt(pi / (6 * eps_s))),
        g(n, n, n, n * a, n * a, n * a, grid::Stretch::uniform, 0, true),
        flow(g, periodic(f)) {
    dem::Material m;
    m.density = rho_s;
    dem.materials().add(m);
    dem::Domain dom;
    dom.lo = {0, -1, 0};  // grains may leave the fluid box through its periodic y: no DEM walls
    dom.hi = {n * a, 1, n * a};
    dom.wall_bottom = false;
    dem.set_domain(dom);
    dem.set_allow_large_dt(true);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          dem.particles().add((k * n + j) * n + i, dem::Kind::mobile, 0, d_p / 2, rho_s,
                              {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a});
    dem.init();
  }
  static fluid::FlowParams periodic(fluid::FlowParams f) {
    f.nu = nu;
    f.walls = {fluid::Wall::periodic, fluid::Wall::periodic};
    f.sgs.model = fluid::SgsModel::none;
    return f;
  }
  cases::CouplingParams params() const {
    cases::CouplingParams prm;
    prm.bandwidth_h = prm.bandwidth_v = 2 * a;
    prm.forces.model_a = true;
    return prm;
  }
};

}  // namespace

// Flow through a fixed packed bed: a simple cubic lattice of frozen grains, one per cell of an
// all-periodic box, so eps_s is uniform and the flow a plug. At steady state the driving
// pressure gradient equals the drag law's own bed pressure drop n K_B(eps_f, U_i) U_i (model A:
// eps_f G = n eps_f K_B U_i; docs/coupling.md), for every law. The state is uniform and steady,
// so only round-off and the discharge control's convergence separate them: 1e-6. The ratio to
// Ergun is a property of each law (printed); Gidaspow's, built on Ergun below eps_f = 0.8, must
// be 1 within 2 %.
TEST(CoupledStep, PackedBedPressureDropIsTheDragLaws) {
  using coupling::DragLaw;
  for (real eps_s : {0.4, 0.5}) {
    for (DragLaw law : {DragLaw::syamlal_obrien, DragLaw::di_felice, DragLaw::gidaspow, DragLaw::beetstra}) {
      fluid::FlowParams f;
      f.forcing = fluid::Forcing::bulk_velocity;
      const real us = 0.01;  // superficial velocity [m/s]: Re_s = 3.3
      f.u_bulk = us;
      f.dt = 1e-3;
      LatticeBox box(eps_s, 6, f);
      auto& flow = box.flow;
      cases::CouplingParams prm = box.params();
      prm.forces.law = law;
      cases::CoupledStep step(box.g, flow, box.dem, prm, rho_f);
      for (int s = 0; s < 200; ++s) step.step(false);
      const real eps_f = 1 - eps_s, ui = us / eps_f;
      const real kb = coupling::with_drag_law(law, [&](auto l) { return l(eps_f, ui, d_p, rho_f, nu); });
      const real predicted = eps_s / (pi / 6 * d_p * d_p * d_p) * kb * ui;
      const real measured = rho_f * flow.driving();
      EXPECT_NEAR(measured / predicted, 1, 1e-6) << coupling::to_string(law) << " eps_s " << eps_s;
      const real mu = rho_f * nu;
      const real ergun = 150 * eps_s * eps_s * mu * us / (eps_f * eps_f * eps_f * d_p * d_p) +
                         1.75 * eps_s * rho_f * us * us / (eps_f * eps_f * eps_f * d_p);
      if (law == DragLaw::gidaspow) EXPECT_NEAR(measured / ergun, 1, 0.02);
      std::printf("packed bed eps_s %.2f, %-15s: dp/dx %.6g Pa/m, law %.6g, ratio to Ergun %.4f\n",
                  eps_s, coupling::to_string(law), measured, predicted, measured / ergun);
    }
  }
}

// Hindered settling of a homogeneous suspension: a simple cubic lattice of free grains, one per
// cell of an all-periodic box whose mean vertical mixture flux is held at zero (the mean
// pressure gradient then carries the suspension's weight, and the grains feel it, model A). The
// analytic prediction (docs/coupling.md): the slip w solves K_B(eps_f, w) w = (rho_s - rho_f)
// V_p g, the drag law's own balance with the fluid's buoyancy, and zero net flux gives the
// grains u_p = -eps_f w. The lattice stays uniform, so the numerical state is the analytic one
// up to the approach to steady state (15 relaxation times): 5 % allowed (the issue's; observed
// below 0.01 %).
TEST(CoupledStep, HinderedSettlingOfAHomogeneousSuspension) {
  using coupling::DragLaw;
  const real w_t = coupling::settling_velocity(DragLaw::syamlal_obrien, 1.0, {d_p, rho_s}, {rho_f, nu}, 9.81);
  for (real eps_s : {0.05, 0.1, 0.2, 0.3}) {
    fluid::FlowParams f;
    f.forcing = fluid::Forcing::pressure_gradient;
    f.hold_vertical_flux = true;
    f.dt = 2e-4;
    const int n = 4;
    LatticeBox box(eps_s, n, f);
    const real a = box.a;
    auto& dem = box.dem;
    cases::CouplingParams prm = box.params();
    prm.substeps = 200;
    cases::CoupledStep step(box.g, box.flow, dem, prm, rho_f);
    const real eps_f = 1 - eps_s;
    const real w = coupling::settling_velocity(DragLaw::syamlal_obrien, eps_f, {d_p, rho_s}, {rho_f, nu}, 9.81);
    // Relaxation time of the grain's velocity: at most w_t / g.
    const int steps = static_cast<int>(std::ceil(15 * w_t / 9.81 / 2e-4));
    for (int s = 0; s < steps; ++s) {
      // Periodic in y for the grains too: the lattice falls through the box.
      auto& p = dem.particles();
      for (auto& y : p.y) y -= n * a * std::floor(y / (n * a));
      step.step(true);
    }
    const auto& p = dem.particles();
    real up = 0;
    for (real v : p.vy) up += v;
    up /= static_cast<real>(p.size());
    EXPECT_NEAR(up, -eps_f * w, 0.05 * eps_f * w) << "eps_s " << eps_s;
    std::printf("hindered settling eps_s %.2f: u_p %.5f m/s, predicted %.5f (%+.2f %%), "
                "Richardson-Zaki n = %.2f\n", eps_s, -up, eps_f * w, 100 * (-up / (eps_f * w) - 1),
                std::log(-up / w_t) / std::log(eps_f));
  }
}

namespace {

// An all-periodic box (no walls to take momentum) with a jittered lattice of moving grains, one
// per cell, in a sheared, stirred flow driven along x: every force term is active, the drag
// implicit, contacts possible. The viscosity is nearly nil: the fluid's stress acts on its own
// fraction, eps_f div(tau) (paper eq. 2), which model A does not pass to the grains, so with
// viscosity the mixture's momentum changes by the stress on the grains' volume as well.
struct StirredSuspension {
  static constexpr int n = 8;
  static constexpr real a = 4 * d_p, dt_f = 2e-4, dt_p = 1e-6, f_drive = 0.5;
  grid::Grid g{n, n, n, n * a, n * a, n * a, grid::Stretch::uniform, 0, true};
  fluid::FlowSolver flow{g, params()};
  dem::System dem;
  cases::CouplingParams prm;
  StirredSuspension() {
    dem::Material m;
    m.density = rho_s;
    dem.materials().add(m);
    dem::Domain dom;
    dom.lo = {0, -1, 0};
    dom.hi = {n * a, 1, n * a};
    dom.wall_bottom = false;
    dem.set_domain(dom);
    dem.set_dt(dt_p);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<real> u(-1, 1);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 x = Vec3{i + 0.5, j + 0.5, k + 0.5} * a + Vec3{u(rng), u(rng), u(rng)} * (0.7 * d_p);
          dem.particles().add((k * n + j) * n + i, dem::Kind::mobile, 0, d_p / 2, rho_s, x,
                              Vec3{u(rng), u(rng), u(rng)} * 0.05);
        }
    dem.init();
    const real l = n * a;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          flow.u(i, j, k) = 0.1 * std::sin(2 * pi * g.yc(j) / l) + 0.02 * std::sin(2 * pi * g.zc(k) / l);
          flow.w(i, j, k) = 0.03 * std::cos(2 * pi * g.xc(i) / l);
        }
    flow.project_initial();
    prm.bandwidth_h = prm.bandwidth_v = 1.5 * a;
    prm.substeps = std::lround(dt_f / dt_p);
    prm.forces.model_a = true;
  }
  static fluid::FlowParams params() {
    fluid::FlowParams f;
    f.nu = 1e-12;
    f.walls = {fluid::Wall::periodic, fluid::Wall::periodic};
    f.sgs.model = fluid::SgsModel::none;
    f.forcing = fluid::Forcing::pressure_gradient;
    f.f_fixed = f_drive;
    f.dt = dt_f;
    return f;
  }
  // The grains' momentum [kg m/s].
  Vec3 grain_momentum() const {
    const dem::Particles& p = dem.particles();
    Vec3 s{};
    for (std::size_t i = 0; i < p.size(); ++i) s += Vec3{p.vx[i], p.vy[i], p.vz[i]} * p.mass[i];
    return s;
  }
};

}  // namespace

// The momentum of water and grains together, per step, to round-off: its change equals what
// acts from outside, the driving gradient on the whole volume, rho_f f V_box dt along x, and the
// grains' weight less the hydrostatic buoyancy, sum (m - rho_f V_p) g dt (walls: none). The
// fluid's momentum is rho_f sum_faces V eps_f U with the face fraction the step used (the mean of
// the two cells, field/layout.hpp). Contact forces cancel in pairs; the exchange cancels by
// Newton's third law when the grains feel each fluid force over exactly the fluid step (as many
// sub-steps, and the implicit drag's share with its sign). 1e-11 of the external impulse allows
// the round-off of sums of O(1e3) terms (observed 1e-14); one sub-step too few misses 1/200 of
// the grains' impulse, a flipped implicit share twice its size, 1e-4 to 1e-2 of the scale.
TEST(CoupledStep, MixtureMomentumChangesByTheExternalForcesEveryStep) {
  StirredSuspension b;
  cases::CoupledStep step(b.g, b.flow, b.dem, b.prm, rho_f);
  const grid::Grid& g = b.g;
  const real vol_box = g.lx * g.ly * g.lz;
  real submerged = 0;  // sum (m - rho_f V_p) [kg]
  for (std::size_t i = 0; i < b.dem.particles().size(); ++i)
    submerged += b.dem.particles().mass[i] - rho_f * coupling::sphere_volume(d_p);
  const Vec3 gravity = b.dem.gravity();
  for (int s = 0; s < 6; ++s) {
    const field::Field u0 = b.flow.u, v0 = b.flow.v, w0 = b.flow.w;
    const Vec3 p0 = b.grain_momentum();
    step.step(true);
    const real dt = b.flow.dt();
    ASSERT_EQ(dt, StirredSuspension::dt_f);
    // The fluid's change, face by face with the face fractions of the step.
    const field::Field& e = b.flow.eps_f;
    Vec3 fluid{};
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const real vol = g.dx * g.dyf(j) * g.dz, c = e(i, j, k);
          fluid.x += vol * 0.5 * (c + e(i + 1, j, k)) * (b.flow.u(i, j, k) - u0(i, j, k));
          fluid.y += vol * 0.5 * (c + e(i, j + 1, k)) * (b.flow.v(i, j, k) - v0(i, j, k));
          fluid.z += vol * 0.5 * (c + e(i, j, k + 1)) * (b.flow.w(i, j, k) - w0(i, j, k));
        }
    const Vec3 change = fluid * rho_f + (b.grain_momentum() - p0);
    const Vec3 external = Vec3{rho_f * StirredSuspension::f_drive * vol_box, 0, 0} * dt +
                          gravity * (submerged * dt);
    const real scale = (std::abs(external.x) + std::abs(external.y));
    EXPECT_NEAR(change.x, external.x, 1e-11 * scale) << "step " << s;
    EXPECT_NEAR(change.y, external.y, 1e-11 * scale) << "step " << s;
    EXPECT_NEAR(change.z, external.z, 1e-11 * scale) << "step " << s;
    std::printf("step %d: mixture momentum change - external impulse = (%.2e, %.2e, %.2e) of "
                "%.3e kg m/s\n", s, change.x - external.x, change.y - external.y,
                change.z - external.z, scale);
  }
}

// A grain released from rest in still water: its fall against the drag law's equation of motion
// m dv/dt = -(m - rho_f V_p) g - K(|v|) v (RK4, steps of 1e-6 s), at every fluid step to
// t = 5 relaxation times (0.05 s), and the distance fallen. The coupled grain feels each fluid
// force from the start of its step (the first step's is the buoyancy alone: it lags the ODE's by
// dt_f, 1 % of the relaxation time) and drags water along (1 % at terminal speed with b = 8 d_p:
// the terminal-velocity test above, less while it accelerates): 1 % of w_t for the velocity, 1 %
// of the distance (observed 0.16 % and 0.05 %). One DEM sub-step too few in ten runs the grain's
// clock 10 % slow: up to 10 % off while it accelerates.
TEST(CoupledStep, GrainReleasedFromRestFollowsTheDragLawsEquationOfMotion) {
  const real dt_f = 1e-4, dt_p = 1e-5;
  Tank t(8, 40, 8, 0.008, 0.040, 0.008, dt_f, 8 * d_p);
  t.dem.set_dt(dt_p);
  t.dem.set_allow_large_dt(true);  // a lone grain: no contact to resolve
  t.prm.substeps = 10;
  const real y0 = 0.035;
  t.dem.particles().add(0, dem::Kind::mobile, 0, d_p / 2, rho_s, {0.0045, y0, 0.0045});
  t.dem.init();
  cases::CoupledStep step(t.g, t.flow, t.dem, t.prm, rho_f);
  const real m = rho_s * coupling::sphere_volume(d_p), g = 9.81;
  const real weight = (m - rho_f * coupling::sphere_volume(d_p)) * g;
  // dv/dt of the ODE, v the vertical velocity (negative down).
  const auto accel = [&](real v) {
    const real k = coupling::with_drag_law(coupling::DragLaw::syamlal_obrien,
                                           [&](auto l) { return l(1.0, std::abs(v), d_p, rho_f, nu); });
    return (-weight - k * v) / m;
  };
  const real w_t = coupling::settling_velocity(coupling::DragLaw::syamlal_obrien, 1.0,
                                               {d_p, rho_s}, {rho_f, nu}, g);
  real v = 0, fall = 0, worst = 0;
  for (int s = 1; s <= 500; ++s) {
    step.step(true);
    for (int r = 0; r < 100; ++r) {  // RK4 over the fluid step
      const real h = dt_f / 100;
      const real k1 = accel(v), k2 = accel(v + 0.5 * h * k1), k3 = accel(v + 0.5 * h * k2),
                 k4 = accel(v + h * k3);
      const real v1 = v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      fall -= 0.5 * h * (v + v1);  // trapezoid: 1e-9 of the distance at these steps
      v = v1;
    }
    const real vg = t.dem.particles().vy[0];
    worst = std::max(worst, std::abs(vg - v) / w_t);
    ASSERT_NEAR(vg, v, 0.01 * w_t) << "t = " << s * dt_f << " s";
  }
  const real fallen = y0 - t.dem.particles().y[0];
  EXPECT_NEAR(fallen, fall, 0.01 * fall);
  std::printf("released grain: velocity within %.2f %% of w_t of the ODE's over 0.05 s; fell "
              "%.4f mm, ODE %.4f mm (%+.2f %%)\n", 100 * worst, 1e3 * fallen, 1e3 * fall,
              100 * (fallen / fall - 1));
}
