// Subgrid models against hand-computed values, and the one-equation model's equilibrium.
#include "fluid/sgs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace sandflow;
using field::Field;
using field::Loc;
using fluid::SgsParams;

// Hand values: nu_t = 0.094 * sqrt(0.04) * 0.01 = 1.88e-4; eps = 1.048 * 0.04^1.5 / 0.01 =
// 0.8384; P = 2 * 1.88e-4 * 0.5 = 1.88e-4; Smagorinsky (0.1 * 0.01)^2 * sqrt(2 * 0.5) = 1e-6;
// van Driest at y+ = A+ is 1 - 1/e. Formula identities: tolerance 1e-15 relative.
TEST(Sgs, ModelFormulasMatchHandValues) {
  EXPECT_NEAR(fluid::k_equation_nut(0.04, 0.01, 0.094), 1.88e-4, 1e-15 * 1.88e-4);
  EXPECT_NEAR(fluid::k_equation_dissipation(0.04, 0.01, 1.048), 0.8384, 1e-15);
  EXPECT_NEAR(fluid::sgs_production(1.88e-4, 0.5), 1.88e-4, 1e-19);
  EXPECT_NEAR(fluid::smagorinsky_nut(0.5, 0.01, 0.1, 1.0), 1e-6, 1e-21);
  EXPECT_NEAR(fluid::van_driest(26, 26), 1 - std::exp(-1.0), 1e-15);
  EXPECT_EQ(fluid::van_driest(0, 26), 0.0);
}

// Filter width: the cube root of the cell volume away from walls; at the first cell of a
// stretched grid the damped length (0.41/0.158) y (1 - exp(-y+/26)) is smaller. Hand value at
// y+ = 26: 2.5949 y (1 - 1/e).
TEST(Sgs, VanDriestFilterWidth) {
  grid::Grid g(8, 32, 4, 0.1, 0.02, 0.05, grid::Stretch::tanh_both, 2.2);
  fluid::SgsParams p;
  std::vector<real> d;
  const real nu = 1e-6, y0 = g.yc(0);
  const real utau = 26 * nu / y0;  // y+ = 26 at the first centre
  fluid::filter_width(g, p, nu, {fluid::Wall::no_slip, fluid::Wall::no_slip}, utau, utau, d);
  const real damped = 0.41 / 0.158 * y0 * (1 - std::exp(-1.0));
  ASSERT_LT(damped, g.delta(0));
  EXPECT_NEAR(d[0], damped, 1e-15);
  EXPECT_NEAR(d[31], damped, 1e-12);  // symmetric grid, same friction velocity on top
  EXPECT_EQ(d[16], g.delta(16));      // centre: undamped
  p.van_driest_delta = false;
  fluid::filter_width(g, p, nu, {fluid::Wall::no_slip, fluid::Wall::no_slip}, utau, utau, d);
  EXPECT_EQ(d[0], g.delta(0));
}

// Linear shear u = gamma y on a stretched grid: S12 = gamma/2, so S:S = gamma^2/2 exactly (the
// discrete differences of a linear field are exact; mirrored ghosts continue it through the
// bottom wall). Rows below the top wall only (there the ghost rule breaks linearity).
TEST(Sgs, StrainRateOfLinearShear) {
  const real gamma = 3.0;
  grid::Grid g(6, 12, 5, 1, 1, 1, grid::Stretch::tanh_bottom, 2.0);
  Field u(6, 12, 5, Loc::face_x), v(6, 12, 5, Loc::face_y), w(6, 12, 5, Loc::face_z),
      s2(6, 12, 5, Loc::cell);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 6; ++i) u(i, j, k) = gamma * g.yc(j);
  fluid::fill_velocity_halo(u, v, w, {fluid::Wall::no_slip, fluid::Wall::free_slip});
  fluid::strain_rate_squared(g, u, v, w, s2);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(s2(i, j, k), 0.5 * gamma * gamma, 1e-12);
  // The same for w = gamma y (S23) and u = gamma z (S13; rows away from the periodic seam).
  u.fill(0);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 6; ++i) w(i, j, k) = gamma * g.yc(j);
  fluid::fill_velocity_halo(u, v, w, {fluid::Wall::no_slip, fluid::Wall::free_slip});
  fluid::strain_rate_squared(g, u, v, w, s2);
  EXPECT_NEAR(s2(2, 5, 2), 0.5 * gamma * gamma, 1e-12);
  w.fill(0);
  for (int k = -1; k <= 5; ++k)
    for (int j = -1; j <= 12; ++j)
      for (int i = -1; i <= 6; ++i) u(i, j, k) = gamma * g.zc(k);
  fluid::strain_rate_squared(g, u, v, w, s2);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(s2(3, 6, k), 0.5 * gamma * gamma, 1e-12);
}

namespace {
// Homogeneous state in a periodic box: no convection and no diffusion, only production and
// dissipation act, so one k step is k1 = (k0 + dt P) / (1 + dt C_e sqrt(k0) / Delta).
struct Homogeneous {
  grid::Grid g{4, 4, 4, 0.04, 0.04, 0.04, grid::Stretch::uniform, 0.0, true};
  fluid::Walls walls{fluid::Wall::periodic, fluid::Wall::periodic};
  SgsParams prm;
  Field u{4, 4, 4, Loc::face_x}, v{4, 4, 4, Loc::face_y}, w{4, 4, 4, Loc::face_z};
  Field s2{4, 4, 4, Loc::cell}, nut{4, 4, 4, Loc::cell}, k{4, 4, 4, Loc::cell};
  Field ek{4, 4, 4, Loc::cell}, ks{4, 4, 4, Loc::cell}, eps = ones();
  fluid::ColumnScratch scratch;
  std::vector<real> delta = std::vector<real>(4, 0.01);
  static Field ones() {
    Field f(4, 4, 4, Loc::cell);
    f.fill(1.0);
    return f;
  }
  void step(real dt) {
    fluid::k_equation_viscosity(g, prm, delta, k, nut);
    fluid::fill_scalar_halo(nut, walls, true);
    fluid::k_equation_step(g, prm, delta, 1e-6, walls, eps, u, v, w, s2, nut, dt, 1, 0, k, ek, ks,
                           scratch);
    fluid::fill_scalar_halo(k, walls, true);
  }
};
}  // namespace

TEST(Sgs, KEquationProductionAndDissipationStep) {
  Homogeneous h;
  h.s2.fill(50.0);
  h.k.fill(1e-4);
  const real delta = 0.01, dt = 1e-3, k0 = 1e-4;
  const real nut = 0.094 * std::sqrt(k0) * delta, P = 2 * nut * 50.0;
  const real expected = (k0 + dt * P) / (1 + dt * 1.048 * std::sqrt(k0) / delta);
  h.step(dt);
  EXPECT_NEAR(h.k(1, 2, 3), expected, 1e-15 * expected);
}

// Production = dissipation (Yoshizawa): k -> 2 C_k Delta^2 S:S / C_e, and nu_t is then the
// Smagorinsky viscosity with C_s = (C_k^3 / C_e)^(1/4). The relaxation rate is
// C_e sqrt(k)/Delta ~ 3 /s; 400 steps of 0.05 s (the linearised step is unconditionally
// stable) converge to round-off; tolerance 1e-9 relative.
TEST(Sgs, KEquationEquilibriumIsSmagorinsky) {
  Homogeneous h;
  const real s2 = 50.0, delta = 0.01;
  h.s2.fill(s2);
  h.k.fill(1e-6);
  for (int n = 0; n < 400; ++n) h.step(0.05);
  const real k_eq = 2 * 0.094 * delta * delta * s2 / 1.048;
  EXPECT_NEAR(h.k(0, 0, 0), k_eq, 1e-9 * k_eq);
  fluid::k_equation_viscosity(h.g, h.prm, h.delta, h.k, h.nut);
  const real cs = std::pow(0.094 * 0.094 * 0.094 / 1.048, 0.25);
  const real smag = fluid::smagorinsky_nut(s2, delta, cs, 1.0);
  EXPECT_NEAR(h.nut(0, 0, 0), smag, 1e-9 * smag);
}

// Central convection of a rough k field by a strong random velocity would undershoot; the
// step keeps k >= 0 everywhere (so sqrt(k) in nu_t and in the dissipation stays real).
TEST(Sgs, KStaysNonNegative) {
  Homogeneous h;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<real> U(-1, 1), P(0, 1);
  for (int kk = 0; kk < 4; ++kk)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        h.u(i, j, kk) = 5 * U(rng);
        h.v(i, j, kk) = 5 * U(rng);
        h.w(i, j, kk) = 5 * U(rng);
        h.k(i, j, kk) = (i + j + kk) % 2 ? 1e-3 * P(rng) : 0.0;
      }
  fluid::fill_velocity_halo(h.u, h.v, h.w, h.walls);
  fluid::fill_scalar_halo(h.k, h.walls, true);
  fluid::strain_rate_squared(h.g, h.u, h.v, h.w, h.s2);
  bool undershoot_possible = false;
  for (int n = 0; n < 5; ++n) {
    h.step(2e-3);
    for (int kk = 0; kk < 4; ++kk)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          EXPECT_GE(h.k(i, j, kk), 0.0);
          undershoot_possible = undershoot_possible || h.k(i, j, kk) == 0.0;
        }
  }
  EXPECT_TRUE(undershoot_possible);  // the clip was needed: the case does exercise it
}
