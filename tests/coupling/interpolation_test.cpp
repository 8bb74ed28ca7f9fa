// Fluid -> grain interpolation on the staggered grid: exact for linear fields (stretched y
// included), periodic wrap, wall values recovered, thread-count independent; and the pressure
// gradient and vorticity helpers exact for linear fields.
#include "coupling/interpolation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "../convergence.hpp"
#include "dem/particles.hpp"
#include "field/layout.hpp"
#include "fluid/boundary.hpp"

using namespace sandflow;
using field::Field;
using field::Loc;

namespace {

grid::Grid stretched() { return grid::Grid(8, 10, 6, 1.0, 0.5, 0.7, grid::Stretch::tanh_bottom, 2.0); }

// Fills every sample, ghosts included (ghost rows in y mirrored), with f at its point.
template <class F>
void fill_with(const grid::Grid& g, Field& fld, F f) {
  for (int k = -1; k <= g.nz; ++k)
    for (int j = -1; j <= g.ny; ++j)
      for (int i = -1; i <= g.nx; ++i) fld(i, j, k) = f(field::position(g, fld.loc(), i, j, k));
}

// Fills the interior only (ghosts stay zero): the x and z wrap must not read ghosts.
template <class F>
void fill_interior(const grid::Grid& g, Field& fld, F f) {
  for (int k = 0; k < g.nz; ++k)
    for (int j = -1; j <= g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) fld(i, j, k) = f(field::position(g, fld.loc(), i, j, k));
}

real linear(Vec3 r) { return 0.3 + 1.7 * r.x - 2.9 * r.y + 0.8 * r.z; }

}  // namespace

// Trilinear weights reproduce a linear field at any point whose stencil does not wrap: round-off
// of O(1) values, 1e-13, on the stretched y grid and for every stagger, up to the walls.
TEST(Interpolation, ExactForLinearFieldsOnEveryStagger) {
  const grid::Grid g = stretched();
  std::mt19937_64 rng(3);
  for (Loc loc : {Loc::cell, Loc::face_x, Loc::face_y, Loc::face_z}) {
    Field f(g.nx, g.ny, g.nz, loc);
    fill_with(g, f, linear);
    // Stay where the x and z stencils do not wrap (a linear field is not periodic).
    const real x0 = field::x_shift(loc) * g.dx, z0 = field::z_shift(loc) * g.dz;
    std::uniform_real_distribution<real> X(x0, x0 + (g.nx - 1) * g.dx), Y(0, g.ly),
        Z(z0, z0 + (g.nz - 1) * g.dz);
    for (int n = 0; n < 200; ++n) {
      const real x = X(rng), y = Y(rng), z = Z(rng);
      EXPECT_NEAR(coupling::interpolate(g, f, x, y, z), linear({x, y, z}), 1e-13);
    }
    for (real y : {0.0, g.yc(0), g.yf(1), g.ly})
      EXPECT_NEAR(coupling::interpolate(g, f, x0, y, z0), linear({x0, y, z0}), 1e-13);
  }
}

// x and z wrap (x and z ghosts left at zero): a point one period away gives the same value (1e-15: the cell coordinate
// differs by rounding), and between the last centre and lx the value blends the last and the
// first sample.
TEST(Interpolation, WrapsPeriodically) {
  const grid::Grid g = stretched();
  Field f(g.nx, g.ny, g.nz, Loc::cell);
  fill_interior(g, f, [&](Vec3 r) { return std::cos(2 * pi * r.x / g.lx) + std::sin(2 * pi * r.z / g.lz) + r.y; });
  const real y = 0.2;
  for (real x : {0.01, 0.33, 0.97})
    for (real z : {0.02, 0.4, 0.69}) {
      const real v = coupling::interpolate(g, f, x, y, z);
      EXPECT_NEAR(coupling::interpolate(g, f, x + g.lx, y, z), v, 1e-14);
      EXPECT_NEAR(coupling::interpolate(g, f, x - g.lx, y, z - g.lz), v, 1e-14);
    }
  // x between xc(nx-1) and lx + xc(0) at the centre height of row 3, z on a centre.
  const int j = 3, k = 2;
  const real x = g.lx - 0.1 * g.dx, t = 0.4;  // (x - xc(nx-1)) / dx
  EXPECT_NEAR(coupling::interpolate(g, f, x, g.yc(j), g.zc(k)),
              (1 - t) * f(g.nx - 1, j, k) + t * f(0, j, k), 1e-14);
}

// With the ghosts of fluid/boundary.hpp the wall value sits on the wall: zero velocity at the
// no-slip bottom (round-off of O(1) values), zero normal velocity and the first-cell tangential
// velocity at the free-slip top.
TEST(Interpolation, RecoversWallValues) {
  const grid::Grid g = stretched();
  Field u(g.nx, g.ny, g.nz, Loc::face_x), v(g.nx, g.ny, g.nz, Loc::face_y),
      w(g.nx, g.ny, g.nz, Loc::face_z);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> U(-1, 1);
  for (Field* f : {&u, &v, &w})
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) (*f)(i, j, k) = U(rng);
  fluid::fill_velocity_halo(u, v, w, {fluid::Wall::no_slip, fluid::Wall::free_slip});
  for (real x : {0.0, 0.21, 0.93})
    for (real z : {0.05, 0.5}) {
      for (const Field* f : {&u, &v, &w}) {
        EXPECT_NEAR(coupling::interpolate(g, *f, x, 0, z), 0, 1e-15);
      }
      EXPECT_NEAR(coupling::interpolate(g, v, x, g.ly, z), 0, 1e-15);
    }
  // Free slip: zero gradient, the top value is the first-cell value on its face.
  EXPECT_NEAR(coupling::interpolate(g, u, g.xf(4), g.ly, g.zc(2)), u(3, g.ny - 1, 2), 1e-15);
  // Between the wall and the first centre: linear from 0 to the first value.
  const real y = 0.3 * g.yc(0);
  EXPECT_NEAR(coupling::interpolate(g, u, g.xf(4), y, g.zc(2)), 0.3 * u(3, 0, 2), 1e-15);
}

// Each point alone: the same bits on 1 and 2 threads, 5000 points.
TEST(Interpolation, SameBitsOnOneAndTwoThreads) {
  const grid::Grid g = stretched();
  Field f(g.nx, g.ny, g.nz, Loc::face_y);
  fill_with(g, f, [](Vec3 r) { return std::sin(5 * r.x) * std::cos(3 * r.y) + r.z; });
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> X(0, g.lx), Y(0, g.ly), Z(0, g.lz);
  std::vector<real> x(5000), y(5000), z(5000);
  for (std::size_t n = 0; n < x.size(); ++n) x[n] = X(rng), y[n] = Y(rng), z[n] = Z(rng);
  const int saved = omp_get_max_threads();
  std::vector<real> out1, out2;
  omp_set_num_threads(1);
  coupling::interpolate_to_points(g, f, x, y, z, out1);
  omp_set_num_threads(2);
  coupling::interpolate_to_points(g, f, x, y, z, out2);
  omp_set_num_threads(saved);
  EXPECT_EQ(out1, out2);
  for (std::size_t n = 0; n < x.size(); n += 997)
    EXPECT_EQ(out1[n], coupling::interpolate(g, f, x[n], y[n], z[n]));
}

// A linear pressure gives its gradient (plus the imposed mean) on every face, ghost rows of gpx
// and gpz included; a zero-gradient wall ghost gives gpy = mean.y on the walls. Round-off 1e-12
// of gradients O(3) on cells of 1e-2.
TEST(Interpolation, PressureGradientOnFaces) {
  const grid::Grid g = stretched();
  Field p(g.nx, g.ny, g.nz, Loc::cell), gx(g.nx, g.ny, g.nz, Loc::face_x),
      gy(g.nx, g.ny, g.nz, Loc::face_y), gz(g.nx, g.ny, g.nz, Loc::face_z);
  fill_with(g, p, linear);
  const Vec3 mean{-0.5, 0, 0.25};
  coupling::pressure_gradient(g, p, mean, gx, gy, gz);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      for (int j = -1; j <= g.ny; ++j) {
        EXPECT_NEAR(gx(i, j, k), 1.7 - 0.5, 1e-12);
        EXPECT_NEAR(gz(i, j, k), 0.8 + 0.25, 1e-12);
        if (j < g.ny) EXPECT_NEAR(gy(i, j, k), -2.9, 1e-12);
      }
    }
  fluid::fill_scalar_halo(p, {fluid::Wall::no_slip, fluid::Wall::free_slip}, false);
  coupling::pressure_gradient(g, p, {0, 0.75, 0}, gx, gy, gz);
  EXPECT_EQ(gy(2, -1, 3), 0.75);
  EXPECT_EQ(gy(2, g.ny - 1, 3), 0.75);
}

// A linear velocity field has constant vorticity (w_x = dw/dy - dv/dz etc.): exact at every
// centre and ghost row (1e-12: differences of O(1) values over cells of 1e-2), so the
// interpolated vorticity is that constant up to the walls.
TEST(Interpolation, VorticityExactForLinearVelocity) {
  const grid::Grid g = stretched();
  Field u(g.nx, g.ny, g.nz, Loc::face_x), v(g.nx, g.ny, g.nz, Loc::face_y),
      w(g.nx, g.ny, g.nz, Loc::face_z);
  Field ox(g.nx, g.ny, g.nz, Loc::cell), oy(g.nx, g.ny, g.nz, Loc::cell), oz(g.nx, g.ny, g.nz, Loc::cell);
  // grad U rows: u = (1, 2, 3).r, v = (-1, 0.5, 4).r, w = (2, -3, 0.7).r
  fill_with(g, u, [](Vec3 r) { return r.x + 2 * r.y + 3 * r.z; });
  fill_with(g, v, [](Vec3 r) { return -r.x + 0.5 * r.y + 4 * r.z; });
  fill_with(g, w, [](Vec3 r) { return 2 * r.x - 3 * r.y + 0.7 * r.z; });
  coupling::vorticity(g, u, v, w, ox, oy, oz);
  const real wx = -3 - 4, wy = 3 - 2, wz = -1 - 2;  // dw/dy - dv/dz, du/dz - dw/dx, dv/dx - du/dy
  for (int k = 0; k < g.nz; ++k)
    for (int j = -1; j <= g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        EXPECT_NEAR(ox(i, j, k), wx, 1e-12) << i << " " << j << " " << k;
        EXPECT_NEAR(oy(i, j, k), wy, 1e-12);
        EXPECT_NEAR(oz(i, j, k), wz, 1e-12);
      }
  EXPECT_NEAR(coupling::interpolate(g, oz, 0.5, 0, 0.3), wz, 1e-12);
}

// Couette flow u = S y over the no-slip bottom: the wall vorticity -S is what a grain touching
// the wall reads (the ghost row extrapolates to the wall-edge mean), on the stretched grid.
TEST(Interpolation, WallVorticityOfShearFlow) {
  const grid::Grid g = stretched();
  Field u(g.nx, g.ny, g.nz, Loc::face_x), v(g.nx, g.ny, g.nz, Loc::face_y),
      w(g.nx, g.ny, g.nz, Loc::face_z);
  Field ox(g.nx, g.ny, g.nz, Loc::cell), oy(g.nx, g.ny, g.nz, Loc::cell), oz(g.nx, g.ny, g.nz, Loc::cell);
  const real s = 40;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) u(i, j, k) = s * g.yc(j) * g.yc(j) / g.ly;  // du/dy = 0 at y=0
  fluid::fill_velocity_halo(u, v, w, {fluid::Wall::no_slip, fluid::Wall::free_slip});
  coupling::vorticity(g, u, v, w, ox, oy, oz);
  // u = s y^2 / ly: the wall edge difference (u(0) - u(-1)) / dyc(-1) = s yc(0) / ly, the
  // one-sided slope of the parabola from the wall to the first centre (first order, as the
  // no-slip ghost is).
  EXPECT_NEAR(coupling::interpolate(g, oz, 0.4, 0, 0.3), -s * g.yc(0) / g.ly, 1e-12);
  EXPECT_NEAR(coupling::interpolate(g, ox, 0.4, 0, 0.3), 0, 1e-14);
}

// Each fluid field lands in its own per-grain array (fields filled with distinct constants).
TEST(Interpolation, ToGrainsFillsEachComponent) {
  const grid::Grid g = stretched();
  std::vector<Field> f;
  const Loc locs[10] = {Loc::face_x, Loc::face_y, Loc::face_z, Loc::cell, Loc::face_x,
                        Loc::face_y, Loc::face_z, Loc::cell,   Loc::cell,   Loc::cell};
  for (int n = 0; n < 10; ++n) {
    f.emplace_back(g.nx, g.ny, g.nz, locs[n]);
    f.back().fill(n + 1.0);
  }
  dem::Particles p;
  p.add(0, dem::Kind::mobile, 0, 2e-4, 2500, {0.3, 0.01, 0.2});
  p.add(1, dem::Kind::mobile, 0, 2e-4, 2500, {0.9, 0.45, 0.6});
  coupling::FluidAtGrains at;
  coupling::interpolate_to_grains(g, {f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9]}, p, at);
  const std::vector<real>* out[10] = {&at.ux, &at.uy, &at.uz, &at.eps, &at.gpx,
                                      &at.gpy, &at.gpz, &at.ox, &at.oy, &at.oz};
  for (int n = 0; n < 10; ++n) {
    ASSERT_EQ(out[n]->size(), 2u);
    for (real v : *out[n]) EXPECT_NEAR(v, n + 1.0, 1e-14) << n;
  }
}

// A smooth periodic field on the stretched grid: the interpolation error at fixed points falls
// as h^2 (observed order 1.8-2.2 over two halvings; trilinear interpolation is second order).
TEST(Interpolation, SecondOrderForSmoothFields) {
  const auto f = [](Vec3 r) {
    return std::sin(2 * pi * r.x) * std::cos(3 * r.y) + std::cos(2 * pi * r.z / 0.7);
  };
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<real> X(0, 1), Y(0, 0.5), Z(0, 0.7);
  std::vector<Vec3> pts(300);
  for (Vec3& p : pts) p = {X(rng), Y(rng), Z(rng)};
  std::vector<real> errs;
  for (int n : {8, 16, 32}) {
    grid::Grid g(n, n, n, 1.0, 0.5, 0.7, grid::Stretch::tanh_bottom, 2.0);
    Field c(g.nx, g.ny, g.nz, Loc::face_x);
    fill_with(g, c, f);
    real err = 0;
    for (const Vec3& p : pts) err = std::max(err, std::abs(coupling::interpolate(g, c, p.x, p.y, p.z) - f(p)));
    errs.push_back(err);
  }
  test::expect_order(errs, 1.8, 2.2);
}
