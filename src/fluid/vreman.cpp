#include "fluid/vreman.hpp"

#include <algorithm>
#include <cmath>

namespace sandflow::fluid {

using field::Field;

real vreman_nut(const real a[9], real dx, real dy, real dz, real c) {
  const real d2[3] = {dx * dx, dy * dy, dz * dz};
  real b[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      b[i][j] = d2[0] * a[i] * a[j] + d2[1] * a[3 + i] * a[3 + j] + d2[2] * a[6 + i] * a[6 + j];
  const real bb = b[0][0] * b[1][1] - b[0][1] * b[0][1] + b[0][0] * b[2][2] - b[0][2] * b[0][2] +
                  b[1][1] * b[2][2] - b[1][2] * b[1][2];
  real aa = 0;
  for (int n = 0; n < 9; ++n) aa += a[n] * a[n];
  // B >= 0 in exact arithmetic (a sum of principal minors of a positive semi-definite matrix);
  // the clip removes round-off below zero.
  return aa > 0 ? c * std::sqrt(std::max<real>(0, bb) / aa) : 0;
}

void vreman_viscosity(const grid::Grid& g, real c, const Field& u, const Field& v, const Field& w,
                      Field& nut) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const real dyfi = g.dyfi(j), dycs = g.dyci(j - 1), dycn = g.dyci(j), dy = g.dyf(j);
      const real *u0 = &u(0, j, k), *uS = &u(0, j - 1, k), *uN = &u(0, j + 1, k),
                 *uB = &u(0, j, k - 1), *uT = &u(0, j, k + 1);
      const real *v0 = &v(0, j, k), *vS = &v(0, j - 1, k), *vT = &v(0, j, k + 1),
                 *vB = &v(0, j, k - 1), *vST = &v(0, j - 1, k + 1), *vSB = &v(0, j - 1, k - 1);
      const real *w0 = &w(0, j, k), *wB = &w(0, j, k - 1), *wN = &w(0, j + 1, k),
                 *wS = &w(0, j - 1, k), *wNB = &w(0, j + 1, k - 1), *wSB = &w(0, j - 1, k - 1);
      real* __restrict out = &nut(0, j, k);
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        // alpha[3 * m + n] = d u_n / d x_m at the centre; the cell centre is midway between
        // its faces, so the four edge differences average to a second-order centre value.
        real a[9];
        a[0] = (u0[i] - u0[i - 1]) * dxi;
        a[1] = 0.25 * (v0[i + 1] - v0[i - 1] + vS[i + 1] - vS[i - 1]) * dxi;
        a[2] = 0.25 * (w0[i + 1] - w0[i - 1] + wB[i + 1] - wB[i - 1]) * dxi;
        a[3] = 0.25 * ((uN[i] - u0[i] + uN[i - 1] - u0[i - 1]) * dycn +
                       (u0[i] - uS[i] + u0[i - 1] - uS[i - 1]) * dycs);
        a[4] = (v0[i] - vS[i]) * dyfi;
        a[5] = 0.25 * ((wN[i] - w0[i] + wNB[i] - wB[i]) * dycn +
                       (w0[i] - wS[i] + wB[i] - wSB[i]) * dycs);
        a[6] = 0.25 * (uT[i] - uB[i] + uT[i - 1] - uB[i - 1]) * dzi;
        a[7] = 0.25 * (vT[i] - vB[i] + vST[i] - vSB[i]) * dzi;
        a[8] = (w0[i] - wB[i]) * dzi;
        out[i] = vreman_nut(a, g.dx, dy, g.dz, c);
      }
    }
}

}  // namespace sandflow::fluid
