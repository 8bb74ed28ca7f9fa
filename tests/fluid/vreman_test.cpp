// Vreman's model against hand-computed values: the formula for two known gradients, the cell
// kernel on linear velocity fields (differenced exactly, so the centre gradients are the
// field's), and nu_t = 0 in pure shear.
#include "fluid/vreman.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace sandflow;
using field::Field;
using field::Loc;

namespace {

// A linear velocity field set everywhere, ghosts included (no halo rule), from gradient
// alpha[3 m + n] = d u_n / d x_m; nu_t of every interior cell.
Field linear_field_nut(const grid::Grid& g, const real alpha[9], real c) {
  Field u(g.nx, g.ny, g.nz, Loc::face_x), v(g.nx, g.ny, g.nz, Loc::face_y),
      w(g.nx, g.ny, g.nz, Loc::face_z), nut(g.nx, g.ny, g.nz, Loc::cell);
  auto lin = [&](int n, real x, real y, real z) {
    return alpha[n] * x + alpha[3 + n] * y + alpha[6 + n] * z;
  };
  // Face positions of the ghost layers: x, z uniform continuations, y the grid's mirrored
  // ghost centres and the faces below/above (yf(j + 1) for v at j = -1 .. ny - 1).
  for (int k = -1; k <= g.nz; ++k)
    for (int j = -1; j <= g.ny; ++j)
      for (int i = -1; i <= g.nx; ++i) {
        const real xc = (i + 0.5) * g.dx, zc = (k + 0.5) * g.dz;
        u(i, j, k) = lin(0, (i + 1) * g.dx, g.yc(j), zc);
        if (j < g.ny) v(i, j, k) = lin(1, xc, g.yf(j + 1), zc);
        w(i, j, k) = lin(2, xc, g.yc(j), (k + 1) * g.dz);
      }
  fluid::vreman_viscosity(g, c, u, v, w, nut);
  return nut;
}

void expect_uniform(const grid::Grid& g, const Field& nut, const std::function<real(int)>& want,
                    real rel) {
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        ASSERT_NEAR(nut(i, j, k), want(j), rel * want(j)) << i << " " << j << " " << k;
}

}  // namespace

// du/dy = a, dv/dx = b on cells dx x dy x dz: beta_11 = dy^2 a^2, beta_22 = dx^2 b^2, all other
// beta zero, so nu_t = c dx dy |a b| / sqrt(a^2 + b^2); a = 3, b = 4, dx = 0.1, dy = 0.05,
// c = 0.025: nu_t = 0.025 * 0.005 * 12 / 5 = 3e-4. Axisymmetric strain diag(-s, -s, 2 s) on
// cubes of side d: B = d^4 s^4 (1 + 4 + 4), alpha:alpha = 6 s^2, nu_t = c d^2 s sqrt(1.5).
// A gradient coupling two directions, e.g. du/dx = dv/dx = dv/dy = 1 on cubes of side d:
// beta = d^2 alpha^T alpha = d^2 [[1, 1, 0], [1, 2, 0], [0, 0, 0]], B = d^4 (1 * 2 - 1 * 1),
// nu_t = c d^2 sqrt(1/3); the same for the (x, z) and (y, z) pairs.
// Tolerance 1e-14 relative (a few operations in double precision).
TEST(Vreman, FormulaMatchesHandValues) {
  const real pairs[3][9] = {{1, 1, 0, 0, 1, 0, 0, 0, 0},
                            {1, 0, 1, 0, 0, 0, 0, 0, 1},
                            {0, 0, 0, 0, 1, 1, 0, 0, 1}};
  for (const auto& alpha : pairs)
    EXPECT_NEAR(fluid::vreman_nut(alpha, 0.01, 0.01, 0.01, 0.025), 0.025e-4 * std::sqrt(1.0 / 3),
                1e-14 * 0.025e-4);
  const real shear[9] = {0, 4, 0, 3, 0, 0, 0, 0, 0};
  EXPECT_NEAR(fluid::vreman_nut(shear, 0.1, 0.05, 0.2, 0.025), 3e-4, 1e-14 * 3e-4);
  const real s = 2.0, d = 0.01;
  const real strain[9] = {-s, 0, 0, 0, -s, 0, 0, 0, 2 * s};
  const real want = 0.025 * d * d * s * std::sqrt(1.5);
  EXPECT_NEAR(fluid::vreman_nut(strain, d, d, d, 0.025), want, 1e-14 * want);
  const real zero[9] = {};
  EXPECT_EQ(fluid::vreman_nut(zero, d, d, d, 0.025), 0.0);
}

// The cell kernel on a stretched grid: the centre gradients of a linear field are exact, so
// each row's nu_t is the hand formula with that row's dy (tolerance 1e-10 relative: round-off
// of differences of O(1) values over cells of 1e-2). Axisymmetric strain: the same on every
// row of a uniform grid of cubes.
TEST(Vreman, CellKernelOnLinearFields) {
  const grid::Grid g(8, 12, 4, 0.8, 1.0, 0.8, grid::Stretch::tanh_bottom, 2.0);
  const real a = 3, b = 4, c = 0.025;
  const real shear[9] = {0, b, 0, a, 0, 0, 0, 0, 0};
  const Field nut = linear_field_nut(g, shear, c);
  expect_uniform(g, nut, [&](int j) { return c * g.dx * g.dyf(j) * a * b / 5; }, 1e-10);
  const grid::Grid cubes(6, 6, 6, 0.6, 0.6, 0.6, grid::Stretch::uniform, 1.0);
  const real s = 2.0;
  const real strain[9] = {-s, 0, 0, 0, -s, 0, 0, 0, 2 * s};
  const Field nut2 = linear_field_nut(cubes, strain, c);
  expect_uniform(cubes, nut2, [&](int) { return c * 0.01 * s * std::sqrt(1.5); }, 1e-10);
}

// Pure shear in any direction pair (a laminar channel's du/dy, a spanwise dw/dy): B = 0
// exactly, nu_t = 0 to the last bit.
TEST(Vreman, PureShearGivesZero) {
  const grid::Grid g(8, 12, 4, 0.8, 1.0, 0.8, grid::Stretch::tanh_bottom, 2.0);
  const real dudy[9] = {0, 0, 0, 5, 0, 0, 0, 0, 0}, dwdy[9] = {0, 0, 0, 0, 0, 2, 0, 0, 0};
  for (const real* alpha : {dudy, dwdy}) {
    const Field nut = linear_field_nut(g, alpha, 0.025);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) ASSERT_EQ(nut(i, j, k), 0.0);
  }
}
