// The volume-filtered subgrid-energy equation d(eps_f k)/dt + div(eps_f U k) =
// div(eps_f (nu + nu_t) grad k) + eps_f (P - eps): conservation of the integral of eps_f k,
// free-stream preservation, invariance under a uniform eps_f, and the implicit periodic
// wall-normal diffusion against its exact discrete solution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fluid/flow_solver.hpp"
#include "fluid/sgs.hpp"

using namespace sandflow;
using field::Field;
using field::Loc;
using fluid::Wall;

namespace {

grid::Grid box_grid(bool periodic) {
  if (periodic) return {8, 12, 6, 1.0, 0.75, 0.6, grid::Stretch::uniform, 0.0, true};
  return {8, 12, 6, 1.0, 0.75, 0.6, grid::Stretch::tanh_both, 2.0, false};
}

// A box (all-periodic, or stretched between two walls) whose FlowSolver holds a fluid
// fraction eps_f and a velocity projected to div(eps_f U) = 0; k is stepped on its own with
// that frozen flow.
struct FilteredBox {
  grid::Grid g;
  fluid::Walls walls;
  fluid::FlowSolver flow;
  fluid::SgsParams prm;
  Field s2, nut, k, ek, ks;
  fluid::ColumnScratch scratch;
  std::vector<real> delta;
  const real nu = 1e-3;
  int steps = 0;

  FilteredBox(bool periodic, fluid::Walls w, bool uniform_eps, real eps_value)
      : g(box_grid(periodic)), walls(w), flow(g, params(w)), s2(cell()), nut(cell()), k(cell()),
        ek(cell()), ks(cell()), delta(static_cast<std::size_t>(g.ny), 0.05) {
    const real tx = 2 * pi / g.lx, ty = 2 * pi / g.ly, tz = 2 * pi / g.lz;
    for (int kk = 0; kk < g.nz; ++kk)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          flow.eps_f(i, j, kk) =
              uniform_eps ? eps_value
                          : 0.7 + 0.2 * std::sin(tx * g.xc(i)) * std::cos(ty * g.yc(j)) *
                                      std::sin(tz * g.zc(kk));
          flow.u(i, j, kk) = 1.0 + 0.5 * std::sin(ty * g.yc(j)) * std::cos(tz * g.zc(kk));
          flow.v(i, j, kk) = 0.3 * std::sin(tx * g.xc(i)) * std::cos(tz * g.zc(kk));
          flow.w(i, j, kk) = 0.4 * std::cos(tx * g.xc(i) + 1.0) * std::sin(ty * g.yc(j));
        }
    flow.project_initial();  // fills the ghosts of eps_f and of the velocity
  }
  Field cell() const { return {g.nx, g.ny, g.nz, Loc::cell}; }
  static fluid::FlowParams params(fluid::Walls w) {
    fluid::FlowParams p;
    p.walls = w;
    p.sgs.model = fluid::SgsModel::none;
    return p;
  }
  // One step with nu_t from k (fixed_nut < 0) or a fixed nu_t; AB2 after the first step.
  void step(real dt, real fixed_nut = -1) {
    if (fixed_nut < 0)
      fluid::k_equation_viscosity(g, prm, delta, k, nut);
    else
      nut.fill(fixed_nut);
    fluid::fill_scalar_halo(nut, walls, true);
    const real a1 = steps > 0 ? 1.5 : 1.0, a0 = steps > 0 ? 0.5 : 0.0;
    fluid::k_equation_step(g, prm, delta, nu, walls, flow.eps_f, flow.u, flow.v, flow.w, s2, nut,
                           dt, a1, a0, k, ek, ks, scratch);
    fluid::fill_scalar_halo(k, walls, true);
    ++steps;
  }
  // Integral of eps_f k over the box divided by dx dz.
  real filtered_integral() const {
    real s = 0;
    for (int kk = 0; kk < g.nz; ++kk)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) s += flow.eps_f(i, j, kk) * k(i, j, kk) * g.dyf(j);
    return s;
  }
  real min_k() const {
    real m = k(0, 0, 0);
    for (int kk = 0; kk < g.nz; ++kk)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) m = std::min(m, k(i, j, kk));
    return m;
  }
};

// Production and dissipation off: zero strain field (P = 2 nu_t S:S = 0) and C_e = 0.
void transport_only(FilteredBox& b) {
  b.prm.ce = 0;
  b.s2.fill(0);
}

}  // namespace

// With production and dissipation off, eps_f k only moves between cells: the convective and
// diffusive fluxes through each face cancel between its two cells, and the walls (free-slip:
// v = 0 and zero gradient) pass nothing. 100 steps of a rough k field with variable nu_t, at
// CFL < 0.5, in a periodic box (cyclic y solve) and between walls on a stretched grid: the
// integral of eps_f k dyf changes by round-off only, ~1e-16 per operation over 576 cells and
// 100 steps; bound 1e-13 relative (observed <= 5e-16, a few ulps). The flux form alone
// conserves; div(eps_f U) = 0 is what the next test needs.
TEST(KEquationFiltered, ConservesIntegralOfFilteredEnergy) {
  for (bool periodic : {true, false}) {
    const fluid::Walls walls = periodic ? fluid::Walls{Wall::periodic, Wall::periodic}
                                        : fluid::Walls{Wall::free_slip, Wall::free_slip};
    FilteredBox b(periodic, walls, false, 1.0);
    ASSERT_LT(b.flow.max_divergence(), 1e-12);
    transport_only(b);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<real> U(0, 1);
    for (int kk = 0; kk < b.g.nz; ++kk)
      for (int j = 0; j < b.g.ny; ++j)
        for (int i = 0; i < b.g.nx; ++i) b.k(i, j, kk) = 1.0 + 0.5 * U(rng);
    fluid::fill_scalar_halo(b.k, walls, true);
    const real dt = 0.02;
    ASSERT_LT(b.flow.cfl_number(dt), 0.5);
    const real m0 = b.filtered_integral();
    real k_low = 1;
    for (int n = 0; n < 100; ++n) {
      b.step(dt);
      k_low = std::min(k_low, b.min_k());
    }
    // The clip at k = 0 would add energy: it must not have acted, so the law is exact here.
    ASSERT_GT(k_low, 0.0);
    EXPECT_NEAR(b.filtered_integral(), m0, 1e-13 * m0) << (periodic ? "periodic" : "walls");
  }
}

// A uniform k stays uniform when div(eps_f U) = 0 (the convective term is k div(eps_f U) and
// diffusion of a constant vanishes), although eps_f and U vary: the fluxes carry eps_f
// consistently with the continuity equation. The projection leaves div(eps_f U) ~ 1e-14 /s;
// 20 steps of 0.02 s change k by < 1e-13 relative (bound; observed 4e-15).
TEST(KEquationFiltered, UniformKStaysUniformInSolenoidalFilteredFlow) {
  for (bool periodic : {true, false}) {
    const fluid::Walls walls = periodic ? fluid::Walls{Wall::periodic, Wall::periodic}
                                        : fluid::Walls{Wall::free_slip, Wall::free_slip};
    FilteredBox b(periodic, walls, false, 1.0);
    transport_only(b);
    const real k0 = 0.3;
    b.k.fill(k0);
    real worst = 0;
    for (int n = 0; n < 20; ++n) {
      b.step(0.02, 0.01);
      for (int kk = 0; kk < b.g.nz; ++kk)
        for (int j = 0; j < b.g.ny; ++j)
          for (int i = 0; i < b.g.nx; ++i) worst = std::max(worst, std::abs(b.k(i, j, kk) - k0));
    }
    EXPECT_LT(worst, 1e-13 * k0) << (periodic ? "periodic" : "walls");
  }
}

// A uniform fluid fraction c < 1 multiplies every term of the equation by c: k is that of
// eps_f = 1, with production (strain of the velocity field) and dissipation on, to round-off
// (the division by c and the face means differ from the pure-fluid arithmetic by an ulp per
// operation; 10 steps: bound 1e-12 of max k, observed 4e-16). No-slip bottom and free-slip
// top exercise both ghost rules; the periodic box the cyclic solve.
TEST(KEquationFiltered, UniformFluidFractionGivesPureFluidK) {
  for (bool periodic : {true, false}) {
    const fluid::Walls walls = periodic ? fluid::Walls{Wall::periodic, Wall::periodic}
                                        : fluid::Walls{Wall::no_slip, Wall::free_slip};
    FilteredBox pure(periodic, walls, true, 1.0), part(periodic, walls, true, 0.55);
    for (FilteredBox* b : {&pure, &part}) {
      for (int j = 0; j < b->g.ny; ++j) b->delta[static_cast<std::size_t>(j)] = b->g.delta(j);
      // Bit for bit the same velocity in both (solenoidal for any uniform eps_f).
      b->flow.u = pure.flow.u;
      b->flow.v = pure.flow.v;
      b->flow.w = pure.flow.w;
      fluid::strain_rate_squared(b->g, b->flow.u, b->flow.v, b->flow.w, b->s2);
      b->k.fill(1e-3);
      fluid::fill_scalar_halo(b->k, walls, true);
    }
    real kmax = 0, diff = 0;
    for (int n = 0; n < 10; ++n) {
      pure.step(0.01);
      part.step(0.01);
    }
    for (int kk = 0; kk < pure.g.nz; ++kk)
      for (int j = 0; j < pure.g.ny; ++j)
        for (int i = 0; i < pure.g.nx; ++i) {
          kmax = std::max(kmax, pure.k(i, j, kk));
          diff = std::max(diff, std::abs(part.k(i, j, kk) - pure.k(i, j, kk)));
        }
    ASSERT_GT(kmax, 1e-3);  // production acted
    EXPECT_LT(diff, 1e-12 * kmax) << (periodic ? "periodic" : "walls");
  }
}

// Periodic box, k = K + A1 cos(2 pi y/L) + A2 (-1)^j, no flow, fixed nu_t, C_e = 0: the
// backward-Euler cyclic y solve multiplies mode m by 1 / (1 + dt D 4 sin^2(pi m/ny) / dy^2),
// D = nu + nu_t, exactly. The step has a y diffusion number D dt / dy^2 = 2 (an explicit step
// is unstable above 0.25 for the Nyquist mode), and 3 steps (both modes still present) match
// the exact discrete solution to round-off (bound 1e-13 of K; observed 1.3e-15), at eps_f = 1
// and at a non-uniform eps_f(x, z) (constant in y, so each column keeps its own
// constant-coefficient operator).
TEST(KEquationFiltered, PeriodicWallNormalDiffusionIsImplicit) {
  for (bool uniform : {true, false}) {
    FilteredBox b(true, {Wall::periodic, Wall::periodic}, true, 1.0);
    b.flow.u.fill(0);
    b.flow.v.fill(0);
    b.flow.w.fill(0);
    if (!uniform) {
      for (int kk = 0; kk < b.g.nz; ++kk)
        for (int j = 0; j < b.g.ny; ++j)
          for (int i = 0; i < b.g.nx; ++i)
            b.flow.eps_f(i, j, kk) = 0.6 + 0.05 * (i % 3) + 0.1 * (kk % 2);
      fluid::fill_scalar_halo(b.flow.eps_f, b.walls, false);
    }
    transport_only(b);
    const int ny = b.g.ny;
    const real kb = 1.0, a1 = 0.3, a2 = 0.2, nut = 0.02;
    const real dy = b.g.dyf(0), d = b.nu + nut, dt = 2 * dy * dy / d;
    auto profile = [&](int j, real f1, real f2) {
      return kb + f1 * a1 * std::cos(2 * pi * b.g.yc(j) / b.g.ly) + f2 * a2 * (j % 2 ? -1 : 1);
    };
    for (int kk = 0; kk < b.g.nz; ++kk)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < b.g.nx; ++i) b.k(i, j, kk) = profile(j, 1, 1);
    fluid::fill_scalar_halo(b.k, b.walls, true);
    const int steps = 3;
    for (int n = 0; n < steps; ++n) b.step(dt, nut);
    auto decay = [&](int m) {
      const real s = std::sin(pi * m / ny);
      return std::pow(1 / (1 + dt * d * 4 * s * s / (dy * dy)), steps);
    };
    const real f1 = decay(1), f2 = decay(ny / 2);
    ASSERT_LT(f1, 0.5);   // the slow mode has decayed noticeably,
    ASSERT_GT(f2, 1e-4);  // and the fast one is still far above round-off
    for (int kk = 0; kk < b.g.nz; ++kk)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < b.g.nx; ++i)
          EXPECT_NEAR(b.k(i, j, kk), profile(j, f1, f2), 1e-13 * kb)
              << (uniform ? "uniform" : "varying") << " eps_f, j = " << j;
  }
}
