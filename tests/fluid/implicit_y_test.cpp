// The column solvers of the implicit wall-normal terms against a dense Gaussian elimination.
#include "fluid/implicit_y.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

using namespace sandflow;
using field::Field;
using field::Loc;

namespace {

// x = M^-1 d by Gaussian elimination with partial pivoting (M dense, row-major n x n).
std::vector<real> dense_solve(std::vector<real> m, std::vector<real> d) {
  const auto n = d.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(m[r * n + c]) > std::abs(m[piv * n + c])) piv = r;
    for (std::size_t q = 0; q < n; ++q) std::swap(m[c * n + q], m[piv * n + q]);
    std::swap(d[c], d[piv]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const real f = m[r * n + c] / m[c * n + c];
      for (std::size_t q = c; q < n; ++q) m[r * n + q] -= f * m[c * n + q];
      d[r] -= f * d[c];
    }
  }
  std::vector<real> x(n);
  for (std::size_t r = n; r-- > 0;) {
    real s = d[r];
    for (std::size_t q = r + 1; q < n; ++q) s -= m[r * n + q] * x[q];
    x[r] = s / m[r * n + r];
  }
  return x;
}

// Random rows a q(j-1) + b q(j) + c q(j+1) = d per (i, k) column, diagonally dominant as the
// implicit diffusion rows are (b = 1 + |a| + |c| + extra), with off-diagonals of either sign so
// that the test does not rely on the M-matrix structure.
struct Columns {
  int nx, n, nz;
  std::vector<real> a, b, c;
  Field q;
  Columns(int nx_, int n_, int nz_, unsigned seed)
      : nx(nx_), n(n_), nz(nz_), a(size()), b(size()), c(size()), q(nx_, n_, nz_, Loc::cell) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<real> U(-1, 1);
    for (std::size_t m = 0; m < size(); ++m) {
      a[m] = 3 * U(rng);
      c[m] = 3 * U(rng);
      b[m] = 1 + std::abs(a[m]) + std::abs(c[m]) + 0.5 * (1 + U(rng));
    }
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < nx; ++i) q(i, j, k) = U(rng);
  }
  std::size_t size() const { return static_cast<std::size_t>(nx) * n * nz; }
  std::size_t at(int i, int j, int k) const {
    const auto row = static_cast<std::size_t>(j) + static_cast<std::size_t>(n) * k;
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * row;
  }
  // Dense matrix of column (i, k); cyclic: row 0's a and row n-1's c wrap around.
  std::vector<real> matrix(int i, int k, bool cyclic) const {
    const auto N = static_cast<std::size_t>(n);
    std::vector<real> m(N * N, 0.0);
    for (int j = 0; j < n; ++j) {
      const auto r = static_cast<std::size_t>(j);
      m[r * N + r] += b[at(i, j, k)];
      if (j > 0 || cyclic) m[r * N + static_cast<std::size_t>((j + n - 1) % n)] += a[at(i, j, k)];
      if (j < n - 1 || cyclic) m[r * N + static_cast<std::size_t>((j + 1) % n)] += c[at(i, j, k)];
    }
    return m;
  }
};

// Largest |x - x_dense| / max |x_dense| over all columns after the solve in place.
real solve_error(Columns& s, bool cyclic) {
  Field rhs = s.q;
  fluid::ColumnScratch scratch;
  auto coef = [&](int i, int j, int k, real& a, real& b, real& c) {
    a = s.a[s.at(i, j, k)];
    b = s.b[s.at(i, j, k)];
    c = s.c[s.at(i, j, k)];
    if (!cyclic && j == 0) a = 0;
    if (!cyclic && j == s.n - 1) c = 0;
  };
  if (cyclic)
    fluid::solve_y_columns_cyclic(s.q, s.n, scratch, coef);
  else
    fluid::solve_y_columns(s.q, s.n, scratch, coef);
  real err = 0;
  for (int k = 0; k < s.nz; ++k)
    for (int i = 0; i < s.nx; ++i) {
      std::vector<real> d(static_cast<std::size_t>(s.n));
      for (int j = 0; j < s.n; ++j) d[static_cast<std::size_t>(j)] = rhs(i, j, k);
      const auto x = dense_solve(s.matrix(i, k, cyclic), d);
      real scale = 0;
      for (real v : x) scale = std::max(scale, std::abs(v));
      for (int j = 0; j < s.n; ++j)
        err = std::max(err, std::abs(s.q(i, j, k) - x[static_cast<std::size_t>(j)]) / scale);
    }
  return err;
}

}  // namespace

// The matrices are diagonally dominant with a margin >= 1, so their condition number is a few
// tens and both solvers agree with pivoted elimination to ~1e-15; bound 1e-13 relative.
// n = 2 and 3 are the edge cases of the cyclic correction (the corner coincides with, or is
// next to, the regular off-diagonal).
TEST(ImplicitY, CyclicColumnSolveMatchesDenseSolve) {
  for (int n : {2, 3, 4, 17}) {
    Columns s(5, n, 3, 7u + static_cast<unsigned>(n));
    EXPECT_LT(solve_error(s, true), 1e-13) << "n = " << n;
  }
}

TEST(ImplicitY, ColumnSolveMatchesDenseSolve) {
  for (int n : {2, 3, 17}) {
    Columns s(5, n, 3, 11u + static_cast<unsigned>(n));
    EXPECT_LT(solve_error(s, false), 1e-13) << "n = " << n;
  }
}

// Exact solution: the periodic constant-coefficient operator (I - h D2), D2 q = q(j-1) - 2 q(j)
// + q(j+1), has the eigenvectors cos(2 pi m j / n) with eigenvalues 1 + 4 h sin^2(pi m / n).
// A large h (the stiff limit where an explicit step would blow up) is still solved to
// round-off: bound 1e-13 relative.
TEST(ImplicitY, CyclicSolveOfPeriodicDiffusionEigenvector) {
  const int n = 24, m = 5;
  const real h = 50;
  Field q(3, n, 2, Loc::cell);
  auto mode = [&](int j) { return std::cos(2 * pi * m * j / n + 0.3); };
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < 3; ++i) q(i, j, k) = mode(j);
  fluid::ColumnScratch scratch;
  fluid::solve_y_columns_cyclic(q, n, scratch, [&](int, int, int, real& a, real& b, real& c) {
    a = c = -h;
    b = 1 + 2 * h;
  });
  const real lambda = 1 + 4 * h * std::pow(std::sin(pi * m / n), 2);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(q(i, j, k), mode(j) / lambda, 1e-13 / lambda);
}
