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
// drag: about 1 % with b = 8 d_p here.
TEST(CoupledStep, LoneGrainSettlesAtTheDragLawsTerminalVelocity) {
  Tank t(8, 40, 8, 0.008, 0.040, 0.008, 5e-4, 8 * d_p);
  t.dem.particles().add(0, dem::Kind::mobile, 0, d_p / 2, rho_s, {0.004, 0.035, 0.004});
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
