#pragma once
// Implicit wall-normal solves: one tridiagonal system per (i, k) column, the Thomas algorithm
// run for a whole x-row of columns at once so that the inner loop is contiguous in i.
// `coef(i, j, k, a, b, c)` gives row j of the system a q(j-1) + b q(j) + c q(j+1) = rhs; rows
// 0 and n-1 must already have folded their boundary ghosts into b (a = 0 in row 0 and c = 0 in
// row n-1). The right-hand side is q's interior on entry, the solution on exit.
#include <omp.h>

#include <algorithm>
#include <vector>

#include "field/field.hpp"

namespace sandflow::fluid {

/// Per-thread scratch for the modified upper diagonal (size threads * n * nx).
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
  scratch.reserve(static_cast<std::size_t>(n) * nx);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    real* cp = scratch.get(omp_get_thread_num(), static_cast<std::size_t>(n) * nx);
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

}  // namespace sandflow::fluid
