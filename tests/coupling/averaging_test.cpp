// Grain -> grid averaging: conservation of integrals (walls, stretched grid, periodic box), the
// kernel's variance and shape, the adjoint identity, determinism, the solid-fraction cap.
#include "coupling/averaging.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../input_error.hpp"

using namespace sandflow;
using namespace sandflow::coupling;
using field::Field;
using field::Loc;

namespace {

struct Grains {
  std::vector<real> x, y, z, q;
};

Grains random_grains(const grid::Grid& g, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> X(0, g.lx), Y(0, g.ly), Z(0, g.lz), Q(-1, 1);
  Grains s;
  for (int m = 0; m < n; ++m) {
    s.x.push_back(X(rng));
    // A quarter of the grains in the two cells next to each wall, where the halves move.
    real y = Y(rng);
    if (m % 4 == 0) y = 0.999 * g.yf(2) * std::abs(Q(rng));
    if (m % 4 == 1) y = g.ly - 0.999 * (g.ly - g.yf(g.ny - 2)) * std::abs(Q(rng));
    s.y.push_back(y);
    s.z.push_back(Z(rng));
    s.q.push_back(Q(rng));
  }
  return s;
}

real cell_integral(const grid::Grid& g, const Field& c) {
  real s = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) s += c(i, j, k) * g.dx * g.dyf(j) * g.dz;
  return s;
}

real face_integral(const grid::Grid& g, const Field& f, const Field* weight = nullptr) {
  real s = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = -1; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (f.loc() != Loc::face_y && j < 0) continue;
        s += face_volume(g, f.loc(), j) * f(i, j, k) * (weight ? (*weight)(i, j, k) : 1.0);
      }
  return s;
}

std::vector<grid::Grid> test_grids() {
  std::vector<grid::Grid> v;
  v.emplace_back(12, 16, 10, 0.06, 0.03, 0.04, grid::Stretch::tanh_bottom, 2.5);
  v.emplace_back(10, 8, 6, 0.05, 0.04, 0.03, grid::Stretch::uniform, 0.0);
  v.emplace_back(8, 10, 6, 0.04, 0.05, 0.03, grid::Stretch::uniform, 0.0, true);
  return v;
}

}  // namespace

// One grain: its value over its cell's volume in its cell, zero elsewhere (exact).
TEST(Averaging, DepositDividesByCellVolume) {
  grid::Grid g(6, 8, 4, 0.06, 0.03, 0.04, grid::Stretch::tanh_bottom, 2.0);
  CellSort s;
  s.build(g, {0.035}, {g.yc(2)}, {0.025});
  Field c(g.nx, g.ny, g.nz, Loc::cell);
  deposit(g, s, {2.5}, c);
  EXPECT_EQ(c(3, 2, 2), 2.5 / (g.dx * g.dyf(2) * g.dz));
  c(3, 2, 2) = 0;
  for (real v : c.values()) EXPECT_EQ(v, 0);
  // Periodic images land in the same cell.
  s.build(g, {0.035 + g.lx}, {g.yc(2)}, {0.025 - g.lz});
  EXPECT_EQ(s.cell()[0], 3u + 6u * (2u + 8u * 2u));
}

// The deposit is the sum of each cell's grains in grain-index order, then divided by the cell
// volume: bit for bit the sequential reference, whatever the thread count (20000 grains, ~10
// per cell, so the order of the additions shows in the bits).
TEST(Averaging, DepositSumsEachCellInGrainOrder) {
  const grid::Grid g = test_grids()[0];
  const Grains gr = random_grains(g, 20000, 37);
  CellSort s;
  s.build(g, gr.x, gr.y, gr.z);
  Field c(g.nx, g.ny, g.nz, Loc::cell);
  deposit(g, s, gr.q, c);
  std::vector<real> ref(static_cast<std::size_t>(g.cells()), 0.0);
  for (std::size_t m = 0; m < gr.q.size(); ++m) ref[s.cell()[m]] += gr.q[m];
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t cell = i + g.nx * (j + static_cast<std::size_t>(g.ny) * k);
        ASSERT_EQ(c(i, j, k), ref[cell] * (1 / (g.dx * g.dyf(j) * g.dz)));
      }
  // The sort itself: grains of a cell contiguous and in increasing index.
  for (std::size_t cell = 0; cell < static_cast<std::size_t>(g.cells()); ++cell)
    for (std::size_t m = s.offset(cell); m < s.offset(cell + 1); ++m) {
      ASSERT_EQ(s.cell()[s.order()[m]], cell);
      if (m > s.offset(cell)) ASSERT_LT(s.order()[m - 1], s.order()[m]);
    }
}

// Every step conserves the volume integral to round-off: the deposit (a sum, 1e-13 relative to
// sum |q|), the diffusion (direct solver, 1e-12) and the cells -> faces conversion (1e-12), on a
// stretched grid with walls, a uniform one and an all-periodic box.
TEST(Averaging, ConservesIntegrals) {
  for (const grid::Grid& g : test_grids()) {
    const Grains gr = random_grains(g, 800, 17);
    real total = 0, scale = 0;
    for (real q : gr.q) total += q, scale += std::abs(q);
    CellSort s;
    s.build(g, gr.x, gr.y, gr.z);
    Field c(g.nx, g.ny, g.nz, Loc::cell);
    deposit(g, s, gr.q, c);
    EXPECT_NEAR(cell_integral(g, c), total, 1e-13 * scale);
    Smoother sm(g, {2 * g.dx, 1.5 * g.dx, 4});
    sm.smooth(c);
    EXPECT_NEAR(cell_integral(g, c), total, 1e-12 * scale);
    for (Loc loc : {Loc::face_x, Loc::face_y, Loc::face_z}) {
      Field f(g.nx, g.ny, g.nz, loc);
      cells_to_faces(g, c, f);
      EXPECT_NEAR(face_integral(g, f), total, 1e-12 * scale);
    }
  }
}

// A grain's kernel has variance 2 D T = b^2 / 2 in each direction for any number of backward-
// Euler steps (each step's kernel has variance 2 dtau D: the symbol 1 / (1 + dtau D lambda(k)),
// lambda''(0) = 2). Measured on a periodic line of 512 cells with b = 8 h, where the kernel's
// tail at the far side (decay length b / (2 sqrt(n)) or less) is below 1e-27: round-off, 1e-12.
TEST(Averaging, KernelVarianceIsTwoDT) {
  for (int dir = 0; dir < 3; ++dir)
    for (int n : {1, 3, 8}) {
      const int nl = 512;
      const real h = 1.0 / 64;
      grid::Grid g(dir == 0 ? nl : 2, dir == 1 ? nl : 2, dir == 2 ? nl : 2, (dir == 0 ? nl : 2) * h,
                   (dir == 1 ? nl : 2) * h, (dir == 2 ? nl : 2) * h, grid::Stretch::uniform, 0, true);
      const real bh = dir == 1 ? 5 * h : 8 * h, bv = dir == 1 ? 8 * h : 5 * h;
      Smoother sm(g, {bh, bv, n});
      Field c(g.nx, g.ny, g.nz, Loc::cell);
      const int c0 = nl / 2;
      c(dir == 0 ? c0 : 0, dir == 1 ? c0 : 0, dir == 2 ? c0 : 0) = 1;
      sm.smooth(c);
      real m0 = 0, m2 = 0;
      for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i) {
            const int l = dir == 0 ? i : (dir == 1 ? j : k);
            const real r = (l - c0) * h;
            m0 += c(i, j, k);
            m2 += c(i, j, k) * r * r;
          }
      const real b = 8 * h;
      EXPECT_NEAR(m2 / m0 / (0.5 * b * b), 1, 1e-12) << "direction " << dir << ", n " << n;
    }
}

// With walls and a stretched y grid the horizontal variance is still 2 D_h T exactly: summed
// over y (volume-weighted) the zero-flux wall-normal diffusion drops out of the x marginal. A
// grain in the wall cell, a line of 512 cells in x, b_h = 8 h, b_v = 3 h: 1e-12.
TEST(Averaging, HorizontalVarianceUnaffectedByWalls) {
  const int nl = 512;
  const real h = 1.0 / 64;
  grid::Grid g(nl, 8, 2, nl * h, 0.1, 2 * h, grid::Stretch::tanh_bottom, 2.0);
  Smoother sm(g, {8 * h, 3 * h, 5});
  Field c(g.nx, g.ny, g.nz, Loc::cell);
  const int c0 = nl / 2;
  c(c0, 0, 1) = 1;
  sm.smooth(c);
  real m0 = 0, m2 = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const real v = c(i, j, k) * g.dyf(j), r = (i - c0) * h;
        m0 += v;
        m2 += v * r * r;
      }
  EXPECT_NEAR(m2 / m0 / (0.5 * 64 * h * h), 1, 1e-12);
}

namespace {

struct ShapeError {
  real peak, mass;  // max |c - G| / max G, and sum |c - G| V (the fraction of the mass misplaced)
};

// The smoothed unit deposit against the cell-averaged Gaussian exp(-r^2 / b^2) / (pi^1.5 b^3)
// on a periodic box of 32^3 cells (8 b wide for b = 4 h: the Gaussian's wrap-around is below
// 1e-7).
ShapeError gaussian_shape_error(int n_steps, real b_over_h) {
  const int nc = 32;
  const real h = 1.0 / nc, b = b_over_h * h;
  grid::Grid g(nc, nc, nc, 1, 1, 1, grid::Stretch::uniform, 0, true);
  Smoother sm(g, {b, b, n_steps});
  Field c(nc, nc, nc, Loc::cell);
  const int m = nc / 2;
  c(m, m, m) = 1 / (h * h * h);
  sm.smooth(c);
  // Cell average of the 1-D factor exp(-x^2 / b^2) / (sqrt(pi) b) over [x - h/2, x + h/2].
  const auto avg = [&](int l) {
    const real x = (l - m) * h;
    return (std::erf((x + 0.5 * h) / b) - std::erf((x - 0.5 * h) / b)) / (2 * h);
  };
  const real peak = 1 / (std::pow(pi, 1.5) * b * b * b);
  ShapeError e{0, 0};
  for (int k = 0; k < nc; ++k)
    for (int j = 0; j < nc; ++j)
      for (int i = 0; i < nc; ++i) {
        const real d = std::abs(c(i, j, k) - avg(i) * avg(j) * avg(k));
        e.peak = std::max(e.peak, d / peak);
        e.mass += d * h * h * h;
      }
  return e;
}

}  // namespace

// The kernel's shape against the Gaussian of bandwidth b = 4 h. In x and z the smoothing is the
// discrete Laplacian's exact semigroup (next test), so what departs from the Gaussian is the grid
// and the backward-Euler steps in y, which approach it as 1/n_steps; measured (printed here,
// tabulated in docs/coupling.md):
//   n_steps               1      2      4      8      16     32
//   peak error          0.794  0.373  0.196  0.125  0.095  0.081   (of the Gaussian's peak)
//   mass misplaced       0.303  0.179  0.104  0.066  0.047  0.038
// The default n_steps = 4 is asserted at its measured error plus 2 % (0.20 of the peak, 0.106 of
// the mass), and the error must fall as the steps double.
TEST(Averaging, KernelMatchesGaussian) {
  real prev_peak = 1e30, prev_mass = 1e30;
  for (int n : {2, 4, 8}) {
    const ShapeError e = gaussian_shape_error(n, 4);
    std::printf("b = 4 h, n_steps %2d: peak error %.4f, mass misplaced %.4f\n", n, e.peak, e.mass);
    EXPECT_LT(e.peak, 0.8 * prev_peak);
    EXPECT_LT(e.mass, 0.8 * prev_mass);
    prev_peak = e.peak, prev_mass = e.mass;
  }
  const ShapeError e = gaussian_shape_error(SmoothingParams{}.n_steps, 4);
  EXPECT_LT(e.peak, 0.20);
  EXPECT_LT(e.mass, 0.106);
}

// In x and z the smoothing is exp(D T L) of the discrete Laplacian L, whose kernel on the
// lattice is e^{-2 tau} I_n(2 tau) per direction, tau = D T / h^2 (I_n the modified Bessel
// function): a point source on a grid with walls in y, smoothed with a vertical bandwidth so
// small that y is left alone (its spread is below 1e-12 of the source), against that product
// to 1e-12 of the peak. Bandwidth 2.3 dx and 3 dz, the ripple case's ratios (b_h = 3 d_p).
TEST(Averaging, HorizontalKernelIsTheExactHeatSemigroup) {
  const int nx = 48, ny = 4, nz = 40;
  const real dx = 0.65e-3, dz = 0.5e-3, bh = 1.5e-3;
  grid::Grid g(nx, ny, nz, nx * dx, 4e-3, nz * dz, grid::Stretch::uniform, 0, false);
  Smoother sm(g, {bh, 1e-12, 4});
  Field c(nx, ny, nz, Loc::cell);
  const int mi = nx / 2, mj = 1, mk = nz / 2;
  c(mi, mj, mk) = 1;
  sm.smooth(c);
  const real d = 0.25 * bh * bh;  // D T with T = 1
  const auto lattice = [](int n, real tau) { return std::exp(-2 * tau) * std::cyl_bessel_i(n, 2 * tau); };
  const real tx = d / (dx * dx), tz = d / (dz * dz);
  real worst = 0, total = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const real want = j == mj ? lattice(std::abs(i - mi), tx) * lattice(std::abs(k - mk), tz) : 0;
        worst = std::max(worst, std::abs(c(i, j, k) - want));
        total += c(i, j, k);
      }
  const real peak = lattice(0, tx) * lattice(0, tz);
  EXPECT_LT(worst, 1e-12 * peak);
  EXPECT_NEAR(total, 1, 1e-12);
}

namespace {

// A g and A^T q through the library's chains.
void forward(const grid::Grid& g, const CellSort& s, Smoother& sm, const std::vector<real>& q,
             Field& f) {
  Field scratch(g.nx, g.ny, g.nz, Loc::cell);
  grains_to_faces(g, s, sm, q, scratch, f);
}

void adjoint(const grid::Grid& g, const CellSort& s, Smoother& sm, const Field& f,
             std::vector<real>& out) {
  Field scratch(g.nx, g.ny, g.nz, Loc::cell);
  faces_to_grains(g, s, sm, f, scratch, out);
}

}  // namespace

// sum_faces V_face q (A g) = sum_grains g (A^T q) for random g and q: round-off, 1e-12 of the
// sum of absolute terms, for each face direction on each grid.
TEST(Averaging, AdjointIdentity) {
  for (const grid::Grid& g : test_grids()) {
    const Grains gr = random_grains(g, 600, 23);
    CellSort s;
    s.build(g, gr.x, gr.y, gr.z);
    Smoother sm(g, {1.7 * g.dx, 1.2 * g.dx, 3});
    std::mt19937_64 rng(29);
    std::uniform_real_distribution<real> U(-1, 1);
    for (Loc loc : {Loc::face_x, Loc::face_y, Loc::face_z}) {
      Field ag(g.nx, g.ny, g.nz, loc), q(g.nx, g.ny, g.nz, loc);
      for (real& v : q.values()) v = U(rng);
      forward(g, s, sm, gr.q, ag);
      std::vector<real> atq;
      adjoint(g, s, sm, q, atq);
      const real lhs = face_integral(g, ag, &q);
      real rhs = 0, scale = 0;
      for (std::size_t m = 0; m < gr.q.size(); ++m) rhs += gr.q[m] * atq[m], scale += std::abs(gr.q[m] * atq[m]);
      EXPECT_NEAR(lhs, rhs, 1e-12 * scale) << static_cast<int>(loc);
    }
  }
}

// Deposit (cells in parallel, each summed in grain-index order), smoothing and conversion give
// the same bits on 1 and 2 threads.
TEST(Averaging, SameBitsOnOneAndTwoThreads) {
  const grid::Grid g = test_grids()[0];
  const Grains gr = random_grains(g, 20000, 31);  // ~10 grains per cell
  const int saved = omp_get_max_threads();
  std::vector<real> out[2];
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    CellSort s;
    s.build(g, gr.x, gr.y, gr.z);
    Smoother sm(g, {2 * g.dx, g.dx, 4});
    Field f(g.nx, g.ny, g.nz, Loc::face_y);
    forward(g, s, sm, gr.q, f);
    std::vector<real> back;
    adjoint(g, s, sm, f, back);
    out[t - 1] = f.values();
    out[t - 1].insert(out[t - 1].end(), back.begin(), back.end());
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(out[0], out[1]);
}

// eps_f = 1 - min(eps_s, eps_max), exact.
TEST(Averaging, SolidFractionCap) {
  Field es(3, 2, 1, Loc::cell), ef(3, 2, 1, Loc::cell);
  const real v[6] = {0, 0.3, 0.6, 0.61, 0.9, 0.59};
  for (int m = 0; m < 6; ++m) es(m % 3, m / 3, 0) = v[m];
  fluid_fraction(es, 0.6, ef);
  const real want[6] = {1, 0.7, 0.4, 0.4, 0.4, 1 - 0.59};
  for (int m = 0; m < 6; ++m) EXPECT_EQ(ef(m % 3, m / 3, 0), want[m]) << m;
}

TEST(Averaging, RejectsBadParameters) {
  const grid::Grid g = test_grids()[1];
  EXPECT_NE(test::input_error_of([&] { Smoother(g, {0, 1e-3, 4}); }).find("bandwidth"), std::string::npos);
  EXPECT_NE(test::input_error_of([&] { Smoother(g, {1e-3, -1, 4}); }).find("bandwidth"), std::string::npos);
  EXPECT_NE(test::input_error_of([&] { Smoother(g, {1e-3, 1e-3, 0}); }).find("n_steps"), std::string::npos);
}
