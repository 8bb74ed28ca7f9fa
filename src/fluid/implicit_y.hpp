#pragma once
// Implicit wall-normal solves: one tridiagonal system per (i, k) column, the Thomas algorithm
// run for a whole x-row of columns at once so that the inner loop is contiguous in i.
// `coef(i, j, k, a, b, c)` gives row j of the system a q(j-1) + b q(j) + c q(j+1) = rhs. With
// walls (solve_y_columns) rows 0 and n-1 must already have folded their boundary ghosts into b
// (a = 0 in row 0 and c = 0 in row n-1); in periodic boxes (solve_y_columns_cyclic) the indices
// wrap around: row 0's a multiplies q(n-1) and row n-1's c multiplies q(0). The right-hand side
// is q's interior on entry, the solution on exit. The step allocates nothing once the scratch
// has the size column_scratch_size() gives.
#include <omp.h>

#include <algorithm>
#include <vector>

#include "field/field.hpp"

namespace sandflow::fluid {

/// Scratch values per thread a solve of n rows of nx columns needs: the modified upper
/// diagonal, and for the cyclic solve also the Sherman-Morrison vector and two values per column.
inline std::size_t column_scratch_size(int n, int nx, bool cyclic) {
  const auto rows = static_cast<std::size_t>(n) * static_cast<std::size_t>(nx);
  return cyclic ? 2 * rows + 2 * static_cast<std::size_t>(nx) : rows;
}

/// Folds the wall ghosts q(-1) = sb q(0) and q(n) = st q(n-1) of row j into its diagonal
/// (sb, st = -1: zero at the wall face, +1: zero gradient), as solve_y_columns requires.
inline void fold_wall_ghosts(int j, int n, real sb, real st, real& a, real& b, real& c) {
  if (j == 0) {
    b += sb * a;
    a = 0;
  }
  if (j == n - 1) {
    b += st * c;
    c = 0;
  }
}

/// Per-thread scratch (size threads * column_scratch_size).
class ColumnScratch {
 public:
  real* get(int thread, std::size_t size) {
    if (per_thread_ < size || static_cast<int>(threads_) <= thread) {
      // Grown outside the parallel region by reserve(); here only a check.
      return nullptr;
    }
    return data_.data() + static_cast<std::size_t>(thread) * per_thread_;
  }
  void reserve(std::size_t size) {
    const auto t = static_cast<std::size_t>(omp_get_max_threads());
    if (per_thread_ >= size && threads_ >= t) return;
    per_thread_ = std::max(per_thread_, size);
    threads_ = std::max(threads_, t);
    data_.assign(per_thread_ * threads_, 0.0);
  }

 private:
  std::vector<real> data_;
  std::size_t per_thread_ = 0, threads_ = 0;
};

template <class Coef>
void solve_y_columns(field::Field& q, int n, ColumnScratch& scratch, Coef coef) {
  const int nx = q.nx(), nz = q.nz();
  scratch.reserve(column_scratch_size(n, nx, false));
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    real* cp = scratch.get(omp_get_thread_num(), column_scratch_size(n, nx, false));
    for (int j = 0; j < n; ++j) {
      real* d = &q(0, j, k);
      const real* dm = &q(0, j - 1, k);
      real* c_row = cp + static_cast<std::size_t>(j) * nx;
      const real* c_prev = cp + static_cast<std::size_t>(j > 0 ? j - 1 : 0) * nx;
      // Columns are independent: the i loop carries no dependence.
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        real a, b, c;
        coef(i, j, k, a, b, c);
        const real den = (j > 0) ? b - a * c_prev[i] : b;
        const real inv = 1 / den;
        c_row[i] = c * inv;
        d[i] = (j > 0 ? d[i] - a * dm[i] : d[i]) * inv;
      }
    }
    for (int j = n - 2; j >= 0; --j) {
      real* d = &q(0, j, k);
      const real* dp = &q(0, j + 1, k);
      const real* c_row = cp + static_cast<std::size_t>(j) * nx;
#pragma omp simd
      for (int i = 0; i < nx; ++i) d[i] -= c_row[i] * dp[i];
    }
  }
}

/// Periodic columns (n >= 2): the cyclic tridiagonal system is the tridiagonal T plus the
/// rank-one corner term u v^T, u = (gamma, 0, ..., 0, c(n-1)), v = (1, 0, ..., 0, a(0)/gamma),
/// gamma = -b(0); T has b(0) - gamma and b(n-1) - a(0) c(n-1)/gamma on its diagonal. One Thomas
/// sweep solves T y = rhs and T z = u together, then Sherman-Morrison gives
/// q = y - z (y(0) + a(0)/gamma y(n-1)) / (1 + z(0) + a(0)/gamma z(n-1)).
template <class Coef>
void solve_y_columns_cyclic(field::Field& q, int n, ColumnScratch& scratch, Coef coef) {
  const int nx = q.nx(), nz = q.nz();
  const std::size_t rows = static_cast<std::size_t>(n) * nx;
  scratch.reserve(column_scratch_size(n, nx, true));
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    real* cp = scratch.get(omp_get_thread_num(), column_scratch_size(n, nx, true));
    real* zp = cp + rows;      // z, row by row
    real* gam = zp + rows;     // gamma of each column
    real* corner = gam + nx;   // a(0) of each column; later the Sherman-Morrison factor
    for (int j = 0; j < n; ++j) {
      real* d = &q(0, j, k);
      const real* dm = &q(0, j - 1, k);
      const std::size_t prev = static_cast<std::size_t>(j > 0 ? j - 1 : 0) * nx;
      real* c_row = cp + static_cast<std::size_t>(j) * nx;
      real* z_row = zp + static_cast<std::size_t>(j) * nx;
      const real* c_prev = cp + prev;
      const real* z_prev = zp + prev;
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        real a, b, c;
        coef(i, j, k, a, b, c);
        real den, zr;
        if (j == 0) {
          gam[i] = -b;
          corner[i] = a;
          den = b + b;  // b(0) - gamma
          zr = -b;      // u(0) = gamma
        } else {
          den = b - a * c_prev[i];
          zr = -a * z_prev[i];
          if (j == n - 1) {
            den -= corner[i] * c / gam[i];
            zr += c;  // u(n-1) = c(n-1)
          }
        }
        const real inv = 1 / den;
        c_row[i] = c * inv;
        d[i] = (j > 0 ? d[i] - a * dm[i] : d[i]) * inv;
        z_row[i] = zr * inv;
      }
    }
    for (int j = n - 2; j >= 0; --j) {
      real* d = &q(0, j, k);
      const real* dp = &q(0, j + 1, k);
      const real* c_row = cp + static_cast<std::size_t>(j) * nx;
      real* z_row = zp + static_cast<std::size_t>(j) * nx;
      const real* z_next = z_row + nx;
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        d[i] -= c_row[i] * dp[i];
        z_row[i] -= c_row[i] * z_next[i];
      }
    }
    {
      const real* y0 = &q(0, 0, k);
      const real* yl = &q(0, n - 1, k);
      const real* zl = zp + static_cast<std::size_t>(n - 1) * nx;
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        const real r = corner[i] / gam[i];
        corner[i] = (y0[i] + r * yl[i]) / (1 + zp[i] + r * zl[i]);
      }
    }
    for (int j = 0; j < n; ++j) {
      real* d = &q(0, j, k);
      const real* z_row = zp + static_cast<std::size_t>(j) * nx;
#pragma omp simd
      for (int i = 0; i < nx; ++i) d[i] -= corner[i] * z_row[i];
    }
  }
}

}  // namespace sandflow::fluid
