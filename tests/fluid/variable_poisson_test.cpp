// Preconditioned CG for c0 phi - div(a grad phi) = rhs: exact in one iteration for a constant
// coefficient, second order for a smooth one, converged residual for a packed-bed contrast
// (checked with an operator written out face by face here), thread-count independence, and the
// singular case's compatibility check.
#include "../convergence.hpp"
#include "volume_mean.hpp"
#include "fluid/variable_poisson.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "core/error.hpp"

using namespace sandflow;
using field::Field;
using field::Loc;

namespace {

struct Faces {
  Field x, y, z;
  explicit Faces(const grid::Grid& g)
      : x(g.nx, g.ny, g.nz, Loc::face_x), y(g.nx, g.ny, g.nz, Loc::face_y),
        z(g.nx, g.ny, g.nz, Loc::face_z) {}
};

// a(x, y, z) sampled at the centre of every face.
Faces sample(const grid::Grid& g, const std::function<real(real, real, real)>& a) {
  Faces f(g);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        f.x(i, j, k) = a(g.xf(i + 1), g.yc(j), g.zc(k));
        f.y(i, j, k) = a(g.xc(i), g.yf(j + 1), g.zc(k));
        f.z(i, j, k) = a(g.xc(i), g.yc(j), g.zf(k + 1));
      }
  return f;
}

real volume_norm(const Field& f, const grid::Grid& g) {
  real s = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) s += f(i, j, k) * f(i, j, k) * g.dyf(j);
  return std::sqrt(s);
}

// Random rhs; zero volume mean when the operator is singular.
Field random_rhs(const grid::Grid& g, bool zero_mean, unsigned seed) {
  Field b(g.nx, g.ny, g.nz, Loc::cell);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> U(-1, 1);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) b(i, j, k) = U(rng);
  if (zero_mean) {
    const real m = test::volume_mean(b, g);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) b(i, j, k) -= m;
  }
  return b;
}

// c0 phi - div(a grad phi) face by face, periodic neighbours by index wrapping, no flux through
// the walls: written independently of the solver's stencil and ghosts.
Field reference_operator(const grid::Grid& g, real c0, const Faces& a, const Field& phi) {
  Field out(g.nx, g.ny, g.nz, Loc::cell);
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  auto yflux = [&](int i, int j, int k) {  // through the top face of row j
    if (j < ny - 1)
      return a.y(i, j, k) * (phi(i, j + 1, k) - phi(i, j, k)) / (g.yc(j + 1) - g.yc(j));
    if (!g.periodic_y) return 0.0;
    return a.y(i, j, k) * (phi(i, 0, k) - phi(i, j, k)) / (g.ly / ny);
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int ip = (i + 1) % nx, im = (i + nx - 1) % nx;
        const int kp = (k + 1) % nz, km = (k + nz - 1) % nz;
        const real c = phi(i, j, k);
        const real fx = (a.x(i, j, k) * (phi(ip, j, k) - c) - a.x(im, j, k) * (c - phi(im, j, k))) /
                        (g.dx * g.dx);
        const real fz = (a.z(i, j, k) * (phi(i, j, kp) - c) - a.z(i, j, km) * (c - phi(i, j, km))) /
                        (g.dz * g.dz);
        const real south = j > 0 ? yflux(i, j - 1, k) : (g.periodic_y ? yflux(i, ny - 1, k) : 0.0);
        const real fy = (yflux(i, j, k) - south) / (g.yf(j + 1) - g.yf(j));
        out(i, j, k) = c0 * c - (fx + fy + fz);
      }
  return out;
}

real relative_residual(const grid::Grid& g, real c0, const Faces& a, const Field& phi,
                       const Field& b) {
  Field r = reference_operator(g, c0, a, phi);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) r(i, j, k) = b(i, j, k) - r(i, j, k);
  return volume_norm(r, g) / volume_norm(b, g);
}

// A packed bed (y < 0.3 ly) of grains with a = 0.2..0.4 under clear fluid (a = 1): a contrast of
// 5 with a jump at the bed surface and face-to-face scatter inside the bed.
Faces packed_bed(const grid::Grid& g, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> U(0, 1);
  return sample(g, [&](real, real y, real) { return y < 0.3 * g.ly ? 0.2 + 0.2 * U(rng) : 1.0; });
}

}  // namespace

// (a) For a constant coefficient (here different per direction) the preconditioner is the exact
// inverse: PCG stops after one iteration (max_iter = 1 would throw otherwise) and equals the
// direct SpectralSolver. Both are exact to round-off, ~1e-16 times the condition number
// (L/h)^2 ~ 1e3..1e4, so 1e-10 relative (observed ~1e-13) and a residual below tol = 1e-10.
TEST(VariablePoisson, ConstantCoefficientIsOneIterationAndMatchesSpectralSolver) {
  struct Case {
    grid::Grid g;
    real c0;
    Vec3 a;
  };
  const Case cases[] = {
      {grid::Grid(24, 20, 12, 2.0, 1.0, 1.5, grid::Stretch::tanh_bottom, 2.0), 0.0, {0.6, 0.8, 0.5}},
      {grid::Grid(16, 18, 10, 1.0, 1.0, 1.0, grid::Stretch::tanh_both, 1.5), 1.0, {0.01, 0.02, 0.005}},
      {grid::Grid(16, 12, 8, 1.0, 1.0, 1.0, grid::Stretch::uniform, 0.0, true), 0.0, {0.7, 0.7, 0.7}},
  };
  for (const Case& c : cases) {
    const grid::Grid& g = c.g;
    const Field b = random_rhs(g, c.c0 == 0, 3);
    Faces a(g);
    a.x.fill(c.a.x);
    a.y.fill(c.a.y);
    a.z.fill(c.a.z);
    fluid::VariablePoisson pcg(g, c.c0, fluid::VariablePoisson::mean_coefficients(g, a.x, a.y, a.z));
    pcg.set_coefficients(a.x, a.y, a.z);
    Field phi(g.nx, g.ny, g.nz, Loc::cell);
    const fluid::PcgResult res = pcg.solve(b, phi, 1e-10, 1);
    EXPECT_EQ(res.iterations, 1);
    EXPECT_LT(res.residual, 1e-10);

    Field direct = b;
    fluid::SpectralSolver(g, {c.c0, -c.a.x, -c.a.y, -c.a.z}).solve(direct);
    real diff = 0, scale = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          diff = std::max(diff, std::abs(phi(i, j, k) - direct(i, j, k)));
          scale = std::max(scale, std::abs(direct(i, j, k)));
        }
    EXPECT_LT(diff, 1e-10 * scale) << "c0 = " << c.c0;
  }
}

// (b) Manufactured solution on a tanh-stretched grid, c0 = 0, zero-flux walls:
//   phi = cos(kx x) cos(ky y) cos(kz z) + cos(2 ky y),  a = 1 + 0.5 sin(kx x) cos(ky y) cos(kz z),
// ky = pi/ly so dphi/dy = 0 at both walls; rhs = -div(a grad phi) sampled at the centres, its
// O(h^2) discrete mean removed (the continuous one is zero). Solved to 1e-8: the algebraic
// error is at most ~tol ||rhs|| / lambda_min ~ 1e-8 * 40 / 5 ~ 1e-7, far below the
// discretisation error (>= 5e-3 here). The max-norm error (free constant removed) must fall at
// second order: observed order in [1.8, 2.2] over two refinements.
TEST(VariablePoisson, SmoothCoefficientSecondOrderOnStretchedGrid) {
  const real lx = 2, ly = 1, lz = 1;
  const real kx = 2 * pi / lx, ky = pi / ly, kz = 2 * pi / lz;
  auto coef = [&](real x, real y, real z) {
    return 1 + 0.5 * std::sin(kx * x) * std::cos(ky * y) * std::cos(kz * z);
  };
  std::vector<real> errs;
  for (int n : {16, 32, 64}) {
    grid::Grid g(n, n, n / 2, lx, ly, lz, grid::Stretch::tanh_bottom, 1.5);
    Field b(g.nx, g.ny, g.nz, Loc::cell), ex(g.nx, g.ny, g.nz, Loc::cell);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const real x = g.xc(i), y = g.yc(j), z = g.zc(k);
          const real cx = std::cos(kx * x), sx = std::sin(kx * x);
          const real cy = std::cos(ky * y), sy = std::sin(ky * y);
          const real cz = std::cos(kz * z), sz = std::sin(kz * z);
          const real c3 = cx * cy * cz;
          ex(i, j, k) = c3 + std::cos(2 * ky * y);
          const real lap = -(kx * kx + ky * ky + kz * kz) * c3 - 4 * ky * ky * std::cos(2 * ky * y);
          const real px = -kx * sx * cy * cz;
          const real py = -ky * cx * sy * cz - 2 * ky * std::sin(2 * ky * y);
          const real pz = -kz * cx * cy * sz;
          const real ax = 0.5 * kx * cx * cy * cz, ay = -0.5 * ky * sx * sy * cz,
                     az = -0.5 * kz * sx * cy * sz;
          b(i, j, k) = -(coef(x, y, z) * lap + ax * px + ay * py + az * pz);
        }
    const real m = test::volume_mean(b, g);
    for (auto& v : b.values()) v -= m;  // ghosts are not read
    const Faces a = sample(g, coef);
    fluid::VariablePoisson pcg(g, 0.0, fluid::VariablePoisson::mean_coefficients(g, a.x, a.y, a.z));
    pcg.set_coefficients(a.x, a.y, a.z);
    Field phi(g.nx, g.ny, g.nz, Loc::cell);
    const fluid::PcgResult res = pcg.solve(b, phi, 1e-8, 100);
    const real shift = test::volume_mean(phi, g) - test::volume_mean(ex, g);
    real err = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          err = std::max(err, std::abs(phi(i, j, k) - shift - ex(i, j, k)));
    std::printf("smooth a, n = %d: %d iterations, max error %.3e\n", n, res.iterations, err);
    errs.push_back(err);
  }
  test::expect_order(errs, 1.8, 2.2);
}

// (c) Packed bed under clear fluid, a = 0.2..1: the preconditioned spectrum lies in
// [min a, max a] / a_ref, condition number <= 5, and the CG bound 2 ((sqrt 5 - 1)/(sqrt 5 + 1))^n
// reaches 1e-10 at n = 25; the stopping test is on the residual, not the energy norm, so the
// bound allowed is 35. The residual of an independently written operator must be below the
// tolerance: it differs from the solver's own by round-off, ~1e-16 (L/h)^2 ~ 1e-12 << 0.1 tol.
TEST(VariablePoisson, PackedBedConvergesWithinBound) {
  const real tol = 1e-10;
  const int bound = 35;
  struct Case {
    grid::Grid g;
    real c0, scale;  // operator c0 - div(scale a grad)
  };
  const Case cases[] = {
      {grid::Grid(32, 40, 16, 2.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0), 0.0, 1.0},  // projection
      {grid::Grid(32, 40, 16, 2.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0), 1.0, 0.01},  // averaging
      {grid::Grid(16, 16, 16, 1.0, 1.0, 1.0, grid::Stretch::uniform, 0.0, true), 0.0, 1.0},  // periodic
  };
  for (const Case& c : cases) {
    const grid::Grid& g = c.g;
    Faces a = packed_bed(g, 11);
    for (Field* f : {&a.x, &a.y, &a.z})
      for (auto& v : f->values()) v *= c.scale;
    const Field b = random_rhs(g, c.c0 == 0, 5);
    fluid::VariablePoisson pcg(g, c.c0, fluid::VariablePoisson::mean_coefficients(g, a.x, a.y, a.z));
    pcg.set_coefficients(a.x, a.y, a.z);
    Field phi(g.nx, g.ny, g.nz, Loc::cell);
    phi.fill(3.0);  // an initial guess off by a constant: the solver must fix the constant
    const fluid::PcgResult res = pcg.solve(b, phi, tol, bound);
    std::printf("packed bed c0 = %g periodic = %d: %d iterations, residual %.3e\n", c.c0,
                g.periodic_y ? 1 : 0, res.iterations, res.residual);
    EXPECT_LE(res.iterations, bound);
    EXPECT_LE(res.residual, tol);
    EXPECT_LE(relative_residual(g, c.c0, a, phi, b), 1.1 * tol);
    if (c.c0 == 0) {  // the free constant, fixed like SpectralSolver: zero mean of the first
                      // cell row (walls) or of the box (periodic), to round-off of max |phi|
      real s = 0, big = 0;
      const int rows = g.periodic_y ? g.ny : 1;
      for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < rows; ++j)
          for (int i = 0; i < g.nx; ++i) {
            s += phi(i, j, k);
            big = std::max(big, std::abs(phi(i, j, k)));
          }
      EXPECT_LT(std::abs(s) / (static_cast<real>(g.nx) * rows * g.nz), 1e-13 * big);
    }
  }
}

// (d) Reductions per plane in a fixed order, FFT planes and tridiagonal chunks one thread each:
// the iterations, the residual and every value of phi are the same bits for 1 and 2 threads.
TEST(VariablePoisson, SameBitsForOneAndTwoThreads) {
  grid::Grid g(24, 32, 12, 2.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0);
  const Faces a = packed_bed(g, 13);
  const Field b = random_rhs(g, true, 17);
  std::vector<real> phi1, phi2;
  fluid::PcgResult r1, r2;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    fluid::VariablePoisson pcg(g, 0.0, fluid::VariablePoisson::mean_coefficients(g, a.x, a.y, a.z));
    pcg.set_coefficients(a.x, a.y, a.z);
    Field phi(g.nx, g.ny, g.nz, Loc::cell);
    (threads == 1 ? r1 : r2) = pcg.solve(b, phi, 1e-10, 100);
    (threads == 1 ? phi1 : phi2) = phi.values();
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(r1.residual, r2.residual);
  EXPECT_EQ(phi1, phi2);
}

// (e) c0 = 0 needs a rhs of zero volume integral. A mean of 1e-3 of the rhs is a real mismatch
// and throws; a round-off mean (1e-14, far below the 1e-8 threshold) is projected out and the
// solve converges.
TEST(VariablePoisson, SingularCaseRejectsNonZeroMeanRhs) {
  grid::Grid g(12, 16, 8, 1.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0);
  const Faces a = packed_bed(g, 19);
  fluid::VariablePoisson pcg(g, 0.0, {1, 1, 1});
  pcg.set_coefficients(a.x, a.y, a.z);
  Field phi(g.nx, g.ny, g.nz, Loc::cell);
  for (real offset : {1e-3, 1e-14}) {
    Field b = random_rhs(g, true, 23);
    for (auto& v : b.values()) v += offset;
    if (offset > 1e-8) {
      try {
        pcg.solve(b, phi, 1e-10, 100);
        ADD_FAILURE() << "a rhs with non-zero mean was accepted";
      } catch (const RunError& e) {
        EXPECT_NE(std::string(e.what()).find("zero volume integral"), std::string::npos);
      }
    } else {
      EXPECT_LE(pcg.solve(b, phi, 1e-10, 100).residual, 1e-10);
    }
  }
}

// Failure to converge within the caller's limit throws, naming the iterations and the residual.
TEST(VariablePoisson, ThrowsWhenNotConverged) {
  grid::Grid g(12, 16, 8, 1.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0);
  const Faces a = packed_bed(g, 29);
  fluid::VariablePoisson pcg(g, 0.0, {1, 1, 1});
  pcg.set_coefficients(a.x, a.y, a.z);
  Field phi(g.nx, g.ny, g.nz, Loc::cell);
  try {
    pcg.solve(random_rhs(g, true, 31), phi, 1e-12, 3);
    ADD_FAILURE() << "three iterations cannot reach 1e-12 at a contrast of 5";
  } catch (const RunError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("3 iterations"), std::string::npos) << msg;
    EXPECT_NE(msg.find("relative residual"), std::string::npos) << msg;
  }
}

// A coefficient that is zero (a grain face closed to flow) would make the operator singular in
// a way the preconditioner cannot see: set_coefficients rejects it.
TEST(VariablePoisson, RejectsNonPositiveCoefficient) {
  grid::Grid g(8, 8, 8, 1.0, 1.0, 1.0, grid::Stretch::uniform, 0.0);
  Faces a = packed_bed(g, 37);
  a.y(3, 2, 5) = 0;
  fluid::VariablePoisson pcg(g, 0.0, {1, 1, 1});
  EXPECT_THROW(pcg.set_coefficients(a.x, a.y, a.z), RunError);
}
