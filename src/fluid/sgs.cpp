#include "fluid/sgs.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace sandflow::fluid {

using field::Field;

void strain_rate_squared(const grid::Grid& g, const Field& u, const Field& v, const Field& w,
                         Field& s2) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const real dyfi = g.dyfi(j);
      for (int i = 0; i < nx; ++i) {
        const real s11 = (u(i, j, k) - u(i - 1, j, k)) * dxi;
        const real s22 = (v(i, j, k) - v(i, j - 1, k)) * dyfi;
        const real s33 = (w(i, j, k) - w(i, j, k - 1)) * dzi;
        real s12 = 0, s13 = 0, s23 = 0;  // sums of squares over the four edges
        for (int a = -1; a <= 0; ++a)
          for (int b = -1; b <= 0; ++b) {
            const real e12 = 0.5 * ((u(i + a, j + b + 1, k) - u(i + a, j + b, k)) * g.dyci(j + b) +
                                    (v(i + a + 1, j + b, k) - v(i + a, j + b, k)) * dxi);
            const real e13 = 0.5 * ((u(i + a, j, k + b + 1) - u(i + a, j, k + b)) * dzi +
                                    (w(i + a + 1, j, k + b) - w(i + a, j, k + b)) * dxi);
            const real e23 = 0.5 * ((v(i, j + a, k + b + 1) - v(i, j + a, k + b)) * dzi +
                                    (w(i, j + a + 1, k + b) - w(i, j + a, k + b)) * g.dyci(j + a));
            s12 += e12 * e12;
            s13 += e13 * e13;
            s23 += e23 * e23;
          }
        s2(i, j, k) = s11 * s11 + s22 * s22 + s33 * s33 + 0.5 * (s12 + s13 + s23);
      }
    }
}

void k_equation_viscosity(const grid::Grid& g, const SgsParams& p, const Field& k, Field& nut) {
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < g.nz; ++kk)
    for (int j = 0; j < g.ny; ++j) {
      const real delta = g.delta(j);
      for (int i = 0; i < g.nx; ++i) nut(i, j, kk) = k_equation_nut(k(i, j, kk), delta, p.ck);
    }
}

void smagorinsky_viscosity(const grid::Grid& g, const SgsParams& p, real nu, const Walls& walls,
                           real utau_bottom, real utau_top, const Field& s2, Field& nut) {
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const real delta = g.delta(j);
      real damping = 1;
      if (!walls.periodic()) {
        real yplus = std::numeric_limits<real>::infinity();
        if (walls.bottom == Wall::no_slip) yplus = g.yc(j) * utau_bottom / nu;
        if (walls.top == Wall::no_slip) yplus = std::min(yplus, (g.ly - g.yc(j)) * utau_top / nu);
        if (std::isfinite(yplus)) damping = van_driest(yplus, p.a_plus);
      }
      for (int i = 0; i < g.nx; ++i)
        nut(i, j, k) = smagorinsky_nut(s2(i, j, k), delta, p.cs, damping);
    }
}

void k_equation_step(const grid::Grid& g, const SgsParams& p, real nu, const Walls& walls,
                     const Field& u, const Field& v, const Field& w, const Field& s2,
                     const Field& nut, real dt, real a1, real a0, Field& k, Field& ek,
                     Field& kstar, ColumnScratch& scratch) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
  const bool per = walls.periodic();
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j) {
      const real dyfi = g.dyfi(j), dycn = g.dyci(j), dycs = g.dyci(j - 1);
      const real *kc = &k(0, j, kk), *kn = &k(0, j + 1, kk), *ks = &k(0, j - 1, kk),
                 *kt = &k(0, j, kk + 1), *kb = &k(0, j, kk - 1);
      const real *N = &nut(0, j, kk), *Nn = &nut(0, j + 1, kk), *Ns = &nut(0, j - 1, kk),
                 *Nt = &nut(0, j, kk + 1), *Nb = &nut(0, j, kk - 1);
      const real *uc = &u(0, j, kk), *vc = &v(0, j, kk), *vs = &v(0, j - 1, kk),
                 *wc = &w(0, j, kk), *wb = &w(0, j, kk - 1), *S = &s2(0, j, kk);
      real *e = &ek(0, j, kk), *o = &kstar(0, j, kk);
      for (int i = 0; i < nx; ++i) {
        const real conv =
            (uc[i] * (kc[i] + kc[i + 1]) - uc[i - 1] * (kc[i - 1] + kc[i])) * 0.5 * dxi +
            (vc[i] * (kc[i] + kn[i]) - vs[i] * (ks[i] + kc[i])) * 0.5 * dyfi +
            (wc[i] * (kc[i] + kt[i]) - wb[i] * (kb[i] + kc[i])) * 0.5 * dzi;
        const real dfx = ((nu + 0.5 * (N[i] + N[i + 1])) * (kc[i + 1] - kc[i]) -
                          (nu + 0.5 * (N[i - 1] + N[i])) * (kc[i] - kc[i - 1])) * dxi * dxi;
        const real dfz = ((nu + 0.5 * (N[i] + Nt[i])) * (kt[i] - kc[i]) -
                          (nu + 0.5 * (N[i] + Nb[i])) * (kc[i] - kb[i])) * dzi * dzi;
        real en = -conv + dfx + dfz + sgs_production(N[i], S[i]);
        if (per)
          en += ((nu + 0.5 * (N[i] + Nn[i])) * (kn[i] - kc[i]) * dycn -
                 (nu + 0.5 * (N[i] + Ns[i])) * (kc[i] - ks[i]) * dycs) * dyfi;
        o[i] = kc[i] + dt * (a1 * en - a0 * e[i]);
        e[i] = en;
      }
    }
  // Ghost k = s * first row: zero at no-slip walls, zero gradient at free-slip walls.
  const real sb = walls.bottom == Wall::no_slip ? -1.0 : 1.0;
  const real st = walls.top == Wall::no_slip ? -1.0 : 1.0;
  solve_y_columns(kstar, ny, scratch, [&](int i, int j, int kk, real& a, real& b, real& c) {
    const real diss = dt * p.ce * std::sqrt(k(i, j, kk)) / g.delta(j);
    if (per) {
      a = c = 0;
      b = 1 + diss;
      return;
    }
    a = -dt * (nu + 0.5 * (nut(i, j, kk) + nut(i, j - 1, kk))) * g.dyci(j - 1) * g.dyfi(j);
    c = -dt * (nu + 0.5 * (nut(i, j, kk) + nut(i, j + 1, kk))) * g.dyci(j) * g.dyfi(j);
    b = 1 + diss - a - c;
    if (j == 0) {
      b += sb * a;
      a = 0;
    }
    if (j == ny - 1) {
      b += st * c;
      c = 0;
    }
  });
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) k(i, j, kk) = std::max<real>(0, kstar(i, j, kk));
}

}  // namespace sandflow::fluid
