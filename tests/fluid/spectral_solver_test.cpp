// The FFT + tridiagonal direct solver: exact inverse of the discrete operator (round-off), and
// second-order convergence to a smooth manufactured solution on a stretched grid.
#include "../convergence.hpp"
#include "volume_mean.hpp"
#include "fluid/spectral_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "fluid/boundary.hpp"

using namespace sandflow;
using field::Field;
using field::Loc;

namespace {

// Zero-gradient ghosts in x and z: the walls of a closed box (XZBoundary::walls).
void mirror_xz(const grid::Grid& g, Field& x) {
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      x(-1, j, k) = x(0, j, k);
      x(g.nx, j, k) = x(g.nx - 1, j, k);
    }
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      x(i, j, -1) = x(i, j, 0);
      x(i, j, g.nz) = x(i, j, g.nz - 1);
    }
}

// Zero-gradient ghosts in z alone: the walls of a duct along x (XZBoundary::walls_z).
void mirror_z(const grid::Grid& g, Field& x) {
  for (int j = 0; j < g.ny; ++j)
    for (int i = -1; i <= g.nx; ++i) {
      x(i, j, -1) = x(i, j, 0);
      x(i, j, g.nz) = x(i, j, g.nz - 1);
    }
}

// Random x -> apply operator -> solve -> compare with x (up to a constant for Poisson).
real roundtrip_error(const grid::Grid& g, fluid::HelmholtzCoeffs c,
                     fluid::XZBoundary xz = fluid::XZBoundary::periodic,
                     fluid::TopBoundary top = fluid::TopBoundary::zero_flux) {
  fluid::Walls walls{g.periodic_y ? fluid::Wall::periodic : fluid::Wall::no_slip,
                     g.periodic_y ? fluid::Wall::periodic : fluid::Wall::no_slip};
  Field x(g.nx, g.ny, g.nz, Loc::cell), b(g.nx, g.ny, g.nz, Loc::cell);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<real> U(-1, 1);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) x(i, j, k) = U(rng);
  fluid::fill_scalar_halo(x, walls, false);
  if (xz == fluid::XZBoundary::walls) mirror_xz(g, x);
  if (xz == fluid::XZBoundary::walls_z) mirror_z(g, x);
  fluid::SpectralSolver s(g, c, nullptr, xz, top);
  s.apply(x, b);
  s.solve(b);
  const bool free_mean = c.c0 == 0 && top == fluid::TopBoundary::zero_flux;
  const real shift = free_mean ? test::volume_mean(b, g) - test::volume_mean(x, g) : 0.0;
  real err = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) err = std::max(err, std::abs(b(i, j, k) - shift - x(i, j, k)));
  return err;
}

// The operator of (xz, top) applied to a smooth field, then solved by the periodic zero-flux
// solver: the largest difference from the field. Large when the boundaries differ, which shows
// that the round-off tests of the walled solvers can fail.
real periodic_solve_of(const grid::Grid& g, fluid::XZBoundary xz, fluid::TopBoundary top) {
  Field x(g.nx, g.ny, g.nz, Loc::cell), b(g.nx, g.ny, g.nz, Loc::cell);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) x(i, j, k) = std::cos(0.3 * i + 0.2 * k) + 0.1 * j;
  fluid::fill_scalar_halo(x, {fluid::Wall::no_slip, fluid::Wall::no_slip}, false);
  if (xz == fluid::XZBoundary::walls) mirror_xz(g, x);
  if (xz == fluid::XZBoundary::walls_z) mirror_z(g, x);
  const fluid::HelmholtzCoeffs c{1.0, -0.01, -0.002, -0.01};
  fluid::SpectralSolver(g, c, nullptr, xz, top).apply(x, b);
  fluid::SpectralSolver(g, c).solve(b);
  real err = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) err = std::max(err, std::abs(b(i, j, k) - x(i, j, k)));
  return err;
}

}  // namespace

// A direct solver inverts its operator to round-off: with O(1) data and condition numbers of
// order (L/h)^2 ~ 1e4 the error stays below 1e-10 (observed ~1e-13).
TEST(SpectralSolver, InvertsPoissonOperatorToRoundOff) {
  grid::Grid g(24, 20, 12, 2.0, 1.0, 1.5, grid::Stretch::tanh_bottom, 2.0);
  EXPECT_LT(roundtrip_error(g, {0, 1, 1, 1}), 1e-10);
}

TEST(SpectralSolver, InvertsHelmholtzOperatorToRoundOff) {
  grid::Grid g(16, 18, 10, 1.0, 1.0, 1.0, grid::Stretch::tanh_both, 1.5);
  EXPECT_LT(roundtrip_error(g, {1.0, -0.01, -0.002, -0.01}), 1e-12);
}

TEST(SpectralSolver, InvertsPeriodicBoxOperatorToRoundOff) {
  grid::Grid g(16, 12, 8, 1.0, 1.0, 1.0, grid::Stretch::uniform, 0.0, true);
  EXPECT_LT(roundtrip_error(g, {0, 1, 1, 1}), 1e-10);
  EXPECT_LT(roundtrip_error(g, {1, -0.01, -0.01, -0.01}), 1e-12);
}

namespace {

// Max-norm errors (free constant removed) of the Poisson solve of the manufactured solution
// p = cos(ax x) cos(pi y/ly) cos(2 pi z/lz) + cos(2 pi y/ly) (zero wall-normal gradient at the
// y walls, a non-zero mean profile) on tanh-stretched grids of n = 16, 32, 64: ax = 2 pi/lx for
// periodic x and z, pi/lx for the closed box (zero gradient on all six faces).
std::vector<real> poisson_mms_errors(fluid::XZBoundary xz) {
  const real lx = 2, ly = 1, lz = 1;
  const real ax = (xz == fluid::XZBoundary::walls ? 1 : 2) * pi / lx, ay = pi / ly;
  const real az = (xz == fluid::XZBoundary::walls_z ? 1 : 2) * pi / lz;  // a duct: no z period
  std::vector<real> errs;
  for (int n : {16, 32, 64}) {
    grid::Grid g(n, n, n / 2, lx, ly, lz, grid::Stretch::tanh_bottom, 1.5);
    Field f(g.nx, g.ny, g.nz, Loc::cell), ex(g.nx, g.ny, g.nz, Loc::cell);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const real x = g.xc(i), y = g.yc(j), z = g.zc(k);
          const real c3 = std::cos(ax * x) * std::cos(ay * y) * std::cos(az * z);
          ex(i, j, k) = c3 + std::cos(2 * ay * y);
          f(i, j, k) = -(ax * ax + ay * ay + az * az) * c3 - 4 * ay * ay * std::cos(2 * ay * y);
        }
    fluid::SpectralSolver s(g, {0, 1, 1, 1}, nullptr, xz);
    s.solve(f);
    const real shift = test::volume_mean(f, g) - test::volume_mean(ex, g);
    real err = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          err = std::max(err, std::abs(f(i, j, k) - shift - ex(i, j, k)));
    errs.push_back(err);
  }
  return errs;
}

}  // namespace

// The manufactured solution above, periodic in x and z: second order, observed order in
// [1.9, 2.1] over two refinements.
TEST(SpectralSolver, PoissonSecondOrderOnStretchedGrid) {
  test::expect_order(poisson_mms_errors(fluid::XZBoundary::periodic), 1.9, 2.1);
}

// An implicit diffusion step (I - dt D Laplacian) x = f with zero-flux walls conserves the
// volume integral: the fluxes telescope, so sum(dV x) = sum(dV f) to round-off (1e-13
// relative), as the particle-to-fluid averaging requires.
TEST(SpectralSolver, HelmholtzConservesTheIntegral) {
  grid::Grid g(12, 16, 10, 1.0, 0.5, 0.8, grid::Stretch::tanh_bottom, 2.0);
  Field f(g.nx, g.ny, g.nz, Loc::cell);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> U(0, 1);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) f(i, j, k) = U(rng) < 0.05 ? 1.0 : 0.0;  // deposits
  const real before = test::volume_mean(f, g);
  fluid::SpectralSolver s(g, {1.0, -0.04, -0.01, -0.04});
  s.solve(f);
  EXPECT_NEAR(test::volume_mean(f, g), before, 1e-13 * before);
  real lo = 1;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) lo = std::min(lo, f(i, j, k));
  EXPECT_GT(lo, -1e-12);  // the inverse of an M-matrix keeps the deposit non-negative
}

// solve(f, n) is n solves between one pair of FFTs (the averaging's diffusion steps): equal to
// n separate solves to round-off (the FFT round trips are the difference: 1e-13 of O(1) data),
// with walls and in an all-periodic box; a repeated singular (c0 = 0) solve is refused.
TEST(SpectralSolver, RepeatedSolveEqualsRepeatedSolves) {
  for (bool periodic : {false, true}) {
    grid::Grid g(12, 10, 8, 1.0, 1.0, 1.0,
                 periodic ? grid::Stretch::uniform : grid::Stretch::tanh_bottom, 1.5, periodic);
    fluid::SpectralSolver s(g, {1.0, -0.02, -0.01, -0.02});
    Field a(g.nx, g.ny, g.nz, Loc::cell);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<real> U(-1, 1);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) a(i, j, k) = U(rng);
    Field b = a;
    s.solve(a, 4);
    for (int r = 0; r < 4; ++r) s.solve(b);
    real err = 0, diff = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) err = std::max(err, std::abs(a(i, j, k) - b(i, j, k)));
    Field c = b;
    s.solve(c);  // one more solve changes the field: the comparison above can fail
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) diff = std::max(diff, std::abs(c(i, j, k) - b(i, j, k)));
    EXPECT_LT(err, 1e-13) << "periodic " << periodic;
    EXPECT_GT(diff, 1e-3) << "periodic " << periodic;
  }
  grid::Grid g(8, 8, 8, 1.0, 1.0, 1.0, grid::Stretch::uniform, 0.0);
  fluid::SpectralSolver poisson(g, {0, 1, 1, 1});
  Field f(g.nx, g.ny, g.nz, Loc::cell);
  EXPECT_THROW(poisson.solve(f, 2), sandflow::RunError);
}

// Walls in x and z (a closed box, cosine transforms): the inverse of the Neumann operator to
// round-off, Poisson and Helmholtz, on a stretched grid (error observed ~1e-13).
TEST(SpectralSolver, InvertsClosedBoxOperatorToRoundOff) {
  grid::Grid g(20, 18, 12, 2.0, 1.0, 1.5, grid::Stretch::tanh_bottom, 2.0);
  EXPECT_LT(roundtrip_error(g, {0, 1, 1, 1}, fluid::XZBoundary::walls), 1e-10);
  EXPECT_LT(roundtrip_error(g, {1.0, -0.01, -0.002, -0.01}, fluid::XZBoundary::walls), 1e-12);
  // The periodic solver on the same operator is not its inverse: the test can fail.
  EXPECT_GT(periodic_solve_of(g, fluid::XZBoundary::walls, fluid::TopBoundary::zero_flux), 1e-4);
}

// The same manufactured solution in a closed box (zero normal gradient on all six faces):
// second order, observed order in [1.9, 2.1] over two refinements.
TEST(SpectralSolver, ClosedBoxPoissonSecondOrder) {
  test::expect_order(poisson_mms_errors(fluid::XZBoundary::walls), 1.9, 2.1);
}

// The averaging's smoothing in a closed box: diffusion steps with the exact x-z semigroup keep
// a deposit's integral to round-off (1e-13) next to every wall (the kernel reflected, nothing
// leaves), and stay non-negative; a deposit in a corner cell spreads into the box.
TEST(SpectralSolver, ClosedBoxSmoothingConservesNextToTheWalls) {
  grid::Grid g(12, 16, 10, 1.0, 0.5, 0.8, grid::Stretch::tanh_bottom, 2.0);
  Field f(g.nx, g.ny, g.nz, Loc::cell);
  f(0, 0, 0) = 1, f(g.nx - 1, 3, g.nz - 1) = 2, f(5, g.ny - 1, 0) = 1;
  const real before = test::volume_mean(f, g);
  fluid::SpectralSolver s(g, {1.0, 0, -0.01, 0}, nullptr, fluid::XZBoundary::walls);
  s.set_xz_heat(0.01, 0.01);
  s.solve(f, 4);
  EXPECT_NEAR(test::volume_mean(f, g), before, 1e-13 * before);
  real lo = 1;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) lo = std::min(lo, f(i, j, k));
  EXPECT_GT(lo, -1e-12);
  EXPECT_LT(f(0, 0, 0), 0.5);  // it did spread
  EXPECT_GT(f(1, 0, 0), 1e-3);
}

namespace {

// Max-norm errors of the Poisson solve of p = cos(ax x) cos(ay y) cos(2 pi z/lz) + cos(3 ay y),
// ay = pi / (2 ly): zero gradient at the bottom, zero value at the top (the outflow's fixed
// pressure), on tanh-stretched grids of n = 16, 32, 64. No free constant: the top fixes it.
std::vector<real> fixed_top_mms_errors(fluid::XZBoundary xz) {
  const real lx = 2, ly = 1, lz = 1;
  const real ax = (xz == fluid::XZBoundary::walls ? 1 : 2) * pi / lx, ay = 0.5 * pi / ly, az = 2 * pi / lz;
  std::vector<real> errs;
  for (int n : {16, 32, 64}) {
    grid::Grid g(n, n, n / 2, lx, ly, lz, grid::Stretch::tanh_bottom, 1.5);
    Field f(g.nx, g.ny, g.nz, Loc::cell), ex(g.nx, g.ny, g.nz, Loc::cell);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const real x = g.xc(i), y = g.yc(j), z = g.zc(k);
          const real c3 = std::cos(ax * x) * std::cos(ay * y) * std::cos(az * z);
          ex(i, j, k) = c3 + std::cos(3 * ay * y);
          f(i, j, k) = -(ax * ax + ay * ay + az * az) * c3 - 9 * ay * ay * std::cos(3 * ay * y);
        }
    fluid::SpectralSolver s(g, {0, 1, 1, 1}, nullptr, xz, fluid::TopBoundary::zero_value);
    s.solve(f);
    real err = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) err = std::max(err, std::abs(f(i, j, k) - ex(i, j, k)));
    errs.push_back(err);
  }
  return errs;
}

}  // namespace

// A zero value at the top (the outflow's fixed pressure): the solver inverts its operator to
// round-off (Poisson and Helmholtz, periodic and walled x-z), with no constant left free;
// the zero-flux solver on that operator is not its inverse (the test can fail).
TEST(SpectralSolver, InvertsFixedTopOperatorToRoundOff) {
  grid::Grid g(20, 18, 12, 2.0, 1.0, 1.5, grid::Stretch::tanh_bottom, 2.0);
  for (const auto xz : {fluid::XZBoundary::periodic, fluid::XZBoundary::walls}) {
    EXPECT_LT(roundtrip_error(g, {0, 1, 1, 1}, xz, fluid::TopBoundary::zero_value), 1e-10);
    EXPECT_LT(roundtrip_error(g, {1.0, -0.01, -0.002, -0.01}, xz, fluid::TopBoundary::zero_value),
              1e-12);
  }
  EXPECT_GT(periodic_solve_of(g, fluid::XZBoundary::periodic, fluid::TopBoundary::zero_value), 1e-4);
  EXPECT_THROW(fluid::SpectralSolver(grid::Grid(8, 8, 8, 1.0, 1.0, 1.0, grid::Stretch::uniform, 0.0, true),
                                     {0, 1, 1, 1}, nullptr, fluid::XZBoundary::periodic,
                                     fluid::TopBoundary::zero_value),
               sandflow::RunError);
}

// The manufactured solution with the fixed top: second order (observed order in [1.9, 2.1]
// over two refinements), periodic and walled in x and z.
TEST(SpectralSolver, FixedTopPoissonSecondOrder) {
  test::expect_order(fixed_top_mms_errors(fluid::XZBoundary::periodic), 1.9, 2.1);
  test::expect_order(fixed_top_mms_errors(fluid::XZBoundary::walls), 1.9, 2.1);
}

// Periodic in x, walls in z (a duct along x): the inverse to round-off (Poisson, Helmholtz,
// and with a fixed top), second order on the manufactured solution with cos(pi z / lz), which
// no periodic z holds; the periodic solver on the duct's operator is not its inverse.
TEST(SpectralSolver, InvertsDuctOperatorToRoundOff) {
  grid::Grid g(20, 18, 12, 2.0, 1.0, 1.5, grid::Stretch::tanh_bottom, 2.0);
  EXPECT_LT(roundtrip_error(g, {0, 1, 1, 1}, fluid::XZBoundary::walls_z), 1e-10);
  EXPECT_LT(roundtrip_error(g, {1.0, -0.01, -0.002, -0.01}, fluid::XZBoundary::walls_z), 1e-12);
  EXPECT_LT(roundtrip_error(g, {0, 1, 1, 1}, fluid::XZBoundary::walls_z, fluid::TopBoundary::zero_value),
            1e-10);
  EXPECT_GT(periodic_solve_of(g, fluid::XZBoundary::walls_z, fluid::TopBoundary::zero_flux), 1e-4);
}

TEST(SpectralSolver, DuctPoissonSecondOrder) {
  test::expect_order(poisson_mms_errors(fluid::XZBoundary::walls_z), 1.9, 2.1);
}

// The averaging's smoothing in a duct: the integral kept to round-off next to the z walls.
TEST(SpectralSolver, DuctSmoothingConservesNextToTheWalls) {
  grid::Grid g(12, 16, 10, 1.0, 0.5, 0.8, grid::Stretch::tanh_bottom, 2.0);
  Field f(g.nx, g.ny, g.nz, Loc::cell);
  f(0, 0, 0) = 1, f(5, 3, g.nz - 1) = 2;
  const real before = test::volume_mean(f, g);
  fluid::SpectralSolver s(g, {1.0, 0, -0.01, 0}, nullptr, fluid::XZBoundary::walls_z);
  s.set_xz_heat(0.01, 0.01);
  s.solve(f, 4);
  EXPECT_NEAR(test::volume_mean(f, g), before, 1e-13 * before);
  // From the corner cell: across the periodic x end as to its x neighbour, but not across the
  // z wall (the far z row gets a small fraction of what the near one does; periodic: alike).
  EXPECT_NEAR(f(g.nx - 1, 0, 0), f(1, 0, 0), 1e-3 * f(1, 0, 0));  // (the other deposit: 1e-5)
  EXPECT_LT(f(0, 0, g.nz - 1), 0.1 * f(0, 0, 1));
}
