#include "fluid/vreman.hpp"

namespace sandflow::fluid {

using field::Field;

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
