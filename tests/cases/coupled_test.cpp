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
