#include "fluid/momentum.hpp"

namespace sandflow::fluid {

using field::Field;

namespace {
// A cell-centred quantity (eddy viscosity, volume fraction) averaged to the edge shared by four
// cell centres: rows a, b, c, d at i, or rows a, b at i and i + 1.
inline real edge(const real* a, const real* b, const real* c, const real* d, int i) {
  return 0.25 * (a[i] + b[i] + c[i] + d[i]);
}
inline real edge4(const real* a, const real* b, int i) {
  return 0.25 * (a[i] + a[i + 1] + b[i] + b[i + 1]);
}
}  // namespace

void momentum_predictor(const grid::Grid& g, real nu, const Field& eps, const Field& u,
                        const Field& v, const Field& w, const Field& p, const Field& nut,
                        const Field& fx,
                        const Field& fy, const Field& fz, Field& eu, Field& ev, Field& ew,
                        Field& us, Field& vs, Field& ws, const PredictorStep& s) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi, dxi2 = dxi * dxi, dzi2 = dzi * dzi;
  const real dt = s.dt, a1 = s.a1, a0 = s.a0, fd = s.f_drive, fdy = s.f_drive_y;
  const real hy = 0.5 * dt;  // weight of Dy q^n on the right-hand side (Crank-Nicolson)
  const int nyv = g.periodic_y ? ny : ny - 1;     // v unknowns: wall faces excluded
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      const real dyfi = g.dyfi(j), dycn = g.dyci(j), dycs = g.dyci(j - 1);
      // ---- u at (i+1/2, j, k)
      {
        const real *uc = &u(0, j, k), *un = &u(0, j + 1, k), *uS = &u(0, j - 1, k),
                   *ut = &u(0, j, k + 1), *ub = &u(0, j, k - 1);
        const real *vc = &v(0, j, k), *vS = &v(0, j - 1, k);
        const real *wc = &w(0, j, k), *wb = &w(0, j, k - 1);
        const real *N = &nut(0, j, k), *Nn = &nut(0, j + 1, k), *NS = &nut(0, j - 1, k),
                   *Nt = &nut(0, j, k + 1), *Nb = &nut(0, j, k - 1);
        const real *X = &eps(0, j, k), *Xn = &eps(0, j + 1, k), *XS = &eps(0, j - 1, k),
                   *Xt = &eps(0, j, k + 1), *Xb = &eps(0, j, k - 1);
        const real *pc = &p(0, j, k), *f = &fx(0, j, k);
        real *__restrict e = &eu(0, j, k);
        real *__restrict o = &us(0, j, k);
#pragma omp simd  // no dependence across i (outputs restrict)
        for (int i = 0; i < nx; ++i) {
          const real ef = 0.5 * (X[i] + X[i + 1]);
          const real conv =
              (X[i + 1] * (uc[i] + uc[i + 1]) * (uc[i] + uc[i + 1]) -
               X[i] * (uc[i - 1] + uc[i]) * (uc[i - 1] + uc[i])) * 0.25 * dxi +
              (edge4(X, Xn, i) * (vc[i] + vc[i + 1]) * (uc[i] + un[i]) -
               edge4(X, XS, i) * (vS[i] + vS[i + 1]) * (uS[i] + uc[i])) * 0.25 * dyfi +
              (edge4(X, Xt, i) * (wc[i] + wc[i + 1]) * (uc[i] + ut[i]) -
               edge4(X, Xb, i) * (wb[i] + wb[i + 1]) * (ub[i] + uc[i])) * 0.25 * dzi;
          const real nxy_n = 0.25 * (N[i] + N[i + 1] + Nn[i] + Nn[i + 1]);
          const real nxy_s = 0.25 * (N[i] + N[i + 1] + NS[i] + NS[i + 1]);
          const real nxz_t = 0.25 * (N[i] + N[i + 1] + Nt[i] + Nt[i + 1]);
          const real nxz_b = 0.25 * (N[i] + N[i + 1] + Nb[i] + Nb[i + 1]);
          const real dfx = ((nu + 2 * N[i + 1]) * (uc[i + 1] - uc[i]) -
                            (nu + 2 * N[i]) * (uc[i] - uc[i - 1])) * dxi2;
          const real dfy_cross = (nxy_n * (vc[i + 1] - vc[i]) - nxy_s * (vS[i + 1] - vS[i])) * dxi * dyfi;
          const real dfz = ((nu + nxz_t) * (ut[i] - uc[i]) * dzi + nxz_t * (wc[i + 1] - wc[i]) * dxi -
                            (nu + nxz_b) * (uc[i] - ub[i]) * dzi - nxz_b * (wb[i + 1] - wb[i]) * dxi) * dzi;
          const real dy = ((nu + nxy_n) * (un[i] - uc[i]) * dycn -
                           (nu + nxy_s) * (uc[i] - uS[i]) * dycs) * dyfi;
          const real en = -conv + ef * (dfx + dfy_cross + dfz);
          o[i] = uc[i] + (dt * (a1 * en - a0 * e[i]) + dt * (-(pc[i + 1] - pc[i]) * dxi + fd + f[i])) / ef +
                 hy * dy;
          e[i] = en;
        }
      }
      // ---- w at (i, j, k+1/2)
      {
        const real *wc = &w(0, j, k), *wn = &w(0, j + 1, k), *wS = &w(0, j - 1, k),
                   *wt = &w(0, j, k + 1), *wb = &w(0, j, k - 1);
        const real *uc = &u(0, j, k), *ut = &u(0, j, k + 1);
        const real *vc = &v(0, j, k), *vt = &v(0, j, k + 1), *vS = &v(0, j - 1, k),
                   *vSt = &v(0, j - 1, k + 1);
        const real *N = &nut(0, j, k), *Nt = &nut(0, j, k + 1), *Nn = &nut(0, j + 1, k),
                   *Nnt = &nut(0, j + 1, k + 1), *NS = &nut(0, j - 1, k),
                   *NSt = &nut(0, j - 1, k + 1);
        const real *X = &eps(0, j, k), *Xt = &eps(0, j, k + 1), *Xn = &eps(0, j + 1, k),
                   *Xnt = &eps(0, j + 1, k + 1), *XS = &eps(0, j - 1, k),
                   *XSt = &eps(0, j - 1, k + 1);
        const real *pc = &p(0, j, k), *pt = &p(0, j, k + 1), *f = &fz(0, j, k);
        real *__restrict e = &ew(0, j, k);
        real *__restrict o = &ws(0, j, k);
#pragma omp simd
        for (int i = 0; i < nx; ++i) {
          const real ef = 0.5 * (X[i] + Xt[i]);
          const real conv =
              (edge4(X, Xt, i) * (uc[i] + ut[i]) * (wc[i] + wc[i + 1]) -
               edge4(X, Xt, i - 1) * (uc[i - 1] + ut[i - 1]) * (wc[i - 1] + wc[i])) * 0.25 * dxi +
              (edge(X, Xn, Xt, Xnt, i) * (vc[i] + vt[i]) * (wc[i] + wn[i]) -
               edge(X, XS, Xt, XSt, i) * (vS[i] + vSt[i]) * (wS[i] + wc[i])) * 0.25 * dyfi +
              (Xt[i] * (wc[i] + wt[i]) * (wc[i] + wt[i]) - X[i] * (wb[i] + wc[i]) * (wb[i] + wc[i])) *
                  0.25 * dzi;
          const real nxz_e = 0.25 * (N[i] + N[i + 1] + Nt[i] + Nt[i + 1]);
          const real nxz_w = 0.25 * (N[i - 1] + N[i] + Nt[i - 1] + Nt[i]);
          const real nyz_n = edge(N, Nn, Nt, Nnt, i);
          const real nyz_s = edge(N, NS, Nt, NSt, i);
          const real dfx = ((nu + nxz_e) * (wc[i + 1] - wc[i]) * dxi + nxz_e * (ut[i] - uc[i]) * dzi -
                            (nu + nxz_w) * (wc[i] - wc[i - 1]) * dxi - nxz_w * (ut[i - 1] - uc[i - 1]) * dzi) * dxi;
          const real dfy_cross = (nyz_n * (vt[i] - vc[i]) - nyz_s * (vSt[i] - vS[i])) * dzi * dyfi;
          const real dfz = ((nu + 2 * Nt[i]) * (wt[i] - wc[i]) - (nu + 2 * N[i]) * (wc[i] - wb[i])) * dzi2;
          const real dy = ((nu + nyz_n) * (wn[i] - wc[i]) * dycn -
                           (nu + nyz_s) * (wc[i] - wS[i]) * dycs) * dyfi;
          const real en = -conv + ef * (dfx + dfy_cross + dfz);
          o[i] = wc[i] + (dt * (a1 * en - a0 * e[i]) + dt * (-(pt[i] - pc[i]) * dzi + f[i])) / ef + hy * dy;
          e[i] = en;
        }
      }
      // ---- v at (i, j+1/2, k): control volume between centres j and j+1
      if (j < nyv) {
        const real dyc = dycn, dyfn = g.dyfi(j + 1);
        const real *vc = &v(0, j, k), *vn = &v(0, j + 1, k), *vS = &v(0, j - 1, k),
                   *vt = &v(0, j, k + 1), *vb = &v(0, j, k - 1);
        const real *uc = &u(0, j, k), *un = &u(0, j + 1, k);
        const real *wc = &w(0, j, k), *wn = &w(0, j + 1, k), *wb = &w(0, j, k - 1),
                   *wnb = &w(0, j + 1, k - 1);
        const real *N = &nut(0, j, k), *Nn = &nut(0, j + 1, k), *Nt = &nut(0, j, k + 1),
                   *Nnt = &nut(0, j + 1, k + 1), *Nb = &nut(0, j, k - 1),
                   *Nnb = &nut(0, j + 1, k - 1);
        const real *X = &eps(0, j, k), *Xn = &eps(0, j + 1, k), *Xt = &eps(0, j, k + 1),
                   *Xnt = &eps(0, j + 1, k + 1), *Xb = &eps(0, j, k - 1),
                   *Xnb = &eps(0, j + 1, k - 1);
        const real *pc = &p(0, j, k), *pn = &p(0, j + 1, k), *f = &fy(0, j, k);
        real *__restrict e = &ev(0, j, k);
        real *__restrict o = &vs(0, j, k);
#pragma omp simd
        for (int i = 0; i < nx; ++i) {
          const real ef = 0.5 * (X[i] + Xn[i]);
          const real conv =
              (edge4(X, Xn, i) * (uc[i] + un[i]) * (vc[i] + vc[i + 1]) -
               edge4(X, Xn, i - 1) * (uc[i - 1] + un[i - 1]) * (vc[i - 1] + vc[i])) * 0.25 * dxi +
              (Xn[i] * (vc[i] + vn[i]) * (vc[i] + vn[i]) - X[i] * (vS[i] + vc[i]) * (vS[i] + vc[i])) *
                  0.25 * dyc +
              (edge(X, Xn, Xt, Xnt, i) * (wc[i] + wn[i]) * (vc[i] + vt[i]) -
               edge(X, Xn, Xb, Xnb, i) * (wb[i] + wnb[i]) * (vb[i] + vc[i])) * 0.25 * dzi;
          const real nxy_e = 0.25 * (N[i] + N[i + 1] + Nn[i] + Nn[i + 1]);
          const real nxy_w = 0.25 * (N[i - 1] + N[i] + Nn[i - 1] + Nn[i]);
          const real nyz_t = edge(N, Nn, Nt, Nnt, i);
          const real nyz_b = edge(N, Nn, Nb, Nnb, i);
          const real dfx = ((nu + nxy_e) * (vc[i + 1] - vc[i]) * dxi + nxy_e * (un[i] - uc[i]) * dyc -
                            (nu + nxy_w) * (vc[i] - vc[i - 1]) * dxi - nxy_w * (un[i - 1] - uc[i - 1]) * dyc) * dxi;
          const real dfz = ((nu + nyz_t) * (vt[i] - vc[i]) * dzi + nyz_t * (wn[i] - wc[i]) * dyc -
                            (nu + nyz_b) * (vc[i] - vb[i]) * dzi - nyz_b * (wnb[i] - wb[i]) * dyc) * dzi;
          const real dy = ((nu + 2 * Nn[i]) * (vn[i] - vc[i]) * dyfn -
                           (nu + 2 * N[i]) * (vc[i] - vS[i]) * dyfi) * dyc;
          const real en = -conv + ef * (dfx + dfz);
          o[i] = vc[i] + (dt * (a1 * en - a0 * e[i]) + dt * (-(pn[i] - pc[i]) * dyc + fdy + f[i])) / ef + hy * dy;
          e[i] = en;
        }
      }
    }
  }
}

void implicit_diffusion_y(const grid::Grid& g, real nu, const Field& nut, const Walls& walls,
                          real h, Field& us, Field& vs, Field& ws, ColumnScratch& scratch) {
  const int ny = g.ny;
  const bool per = walls.periodic();
  const real sb = walls.bottom == Wall::no_slip ? -1.0 : 1.0;  // ghost = s * first row
  const real st = walls.top == Wall::no_slip ? -1.0 : 1.0;
  // u and w: rows j = 0..ny-1 at cell centres in y; nu_t on the x-y (resp. y-z) edges.
  auto centred = [&](int di, int dk) {
    return [&, di, dk](int i, int j, int k, real& a, real& b, real& c) {
      const real ns = 0.25 * (nut(i, j, k) + nut(i + di, j, k + dk) + nut(i, j - 1, k) +
                              nut(i + di, j - 1, k + dk));
      const real nn = 0.25 * (nut(i, j, k) + nut(i + di, j, k + dk) + nut(i, j + 1, k) +
                              nut(i + di, j + 1, k + dk));
      a = -h * (nu + ns) * g.dyci(j - 1) * g.dyfi(j);
      c = -h * (nu + nn) * g.dyci(j) * g.dyfi(j);
      b = 1 - a - c;
      if (per) return;
      fold_wall_ghosts(j, ny, sb, st, a, b, c);
    };
  };
  if (per) {
    solve_y_columns_cyclic(us, ny, scratch, centred(1, 0));
    solve_y_columns_cyclic(ws, ny, scratch, centred(0, 1));
    // v: every face j (between centres j and j + 1) is an unknown; nu_t at the centres.
    solve_y_columns_cyclic(vs, ny, scratch, [&](int i, int j, int k, real& a, real& b, real& c) {
      a = -h * (nu + 2 * nut(i, j, k)) * g.dyfi(j) * g.dyci(j);
      c = -h * (nu + 2 * nut(i, j + 1, k)) * g.dyfi(j + 1) * g.dyci(j);
      b = 1 - a - c;
    });
    return;
  }
  solve_y_columns(us, ny, scratch, centred(1, 0));
  solve_y_columns(ws, ny, scratch, centred(0, 1));
  // v: rows j = 0..ny-2 on interior faces; the wall faces hold v = 0.
  solve_y_columns(vs, ny - 1, scratch, [&](int i, int j, int k, real& a, real& b, real& c) {
    a = j == 0 ? 0.0 : -h * (nu + 2 * nut(i, j, k)) * g.dyfi(j) * g.dyci(j);
    c = j == ny - 2 ? 0.0 : -h * (nu + 2 * nut(i, j + 1, k)) * g.dyfi(j + 1) * g.dyci(j);
    b = 1 + h * (nu + 2 * nut(i, j, k)) * g.dyfi(j) * g.dyci(j) +
        h * (nu + 2 * nut(i, j + 1, k)) * g.dyfi(j + 1) * g.dyci(j);
  });
}

}  // namespace sandflow::fluid
