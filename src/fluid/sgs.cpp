#include "fluid/sgs.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

#include "core/error.hpp"

namespace sandflow::fluid {

namespace {
// One table for the config's choice and the benchmark's option.
const std::array<std::pair<const char*, SgsModel>, 6> models{{
    {"k_equation", SgsModel::k_equation},
    {"vreman", SgsModel::vreman},
    {"dynamic_vreman", SgsModel::dynamic_vreman},
    {"wale", SgsModel::wale},
    {"smagorinsky", SgsModel::smagorinsky},
    {"none", SgsModel::none},
}};
}  // namespace

const std::vector<std::string>& sgs_model_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& m : models) n.emplace_back(m.first);
    return n;
  }();
  return names;
}

SgsModel sgs_model_from_string(const std::string& name) {
  for (const auto& m : models)
    if (name == m.first) return m.second;
  throw InputError("unknown subgrid model '" + name + "'");
}

using field::Field;

void strain_rate_squared(const grid::Grid& g, const Field& u, const Field& v, const Field& w,
                         Field& s2) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const real dyfi = g.dyfi(j), dycs = g.dyci(j - 1), dycn = g.dyci(j);
      // Rows (j + dj, k + dk) of each component.
      const real *u0 = &u(0, j, k), *uS = &u(0, j - 1, k), *uN = &u(0, j + 1, k),
                 *uB = &u(0, j, k - 1), *uT = &u(0, j, k + 1);
      const real *v0 = &v(0, j, k), *vS = &v(0, j - 1, k), *vT = &v(0, j, k + 1),
                 *vB = &v(0, j, k - 1), *vST = &v(0, j - 1, k + 1), *vSB = &v(0, j - 1, k - 1);
      const real *w0 = &w(0, j, k), *wB = &w(0, j, k - 1), *wN = &w(0, j + 1, k),
                 *wS = &w(0, j - 1, k), *wNB = &w(0, j + 1, k - 1), *wSB = &w(0, j - 1, k - 1);
      real* __restrict out = &s2(0, j, k);
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        const real s11 = (u0[i] - u0[i - 1]) * dxi;
        const real s22 = (v0[i] - vS[i]) * dyfi;
        const real s33 = (w0[i] - wB[i]) * dzi;
        // S12 on the four x-y edges around the centre: (i -+ 1/2, j -+ 1/2).
        const real a1 = (uN[i] - u0[i]) * dycn + (v0[i + 1] - v0[i]) * dxi;
        const real a2 = (uN[i - 1] - u0[i - 1]) * dycn + (v0[i] - v0[i - 1]) * dxi;
        const real a3 = (u0[i] - uS[i]) * dycs + (vS[i + 1] - vS[i]) * dxi;
        const real a4 = (u0[i - 1] - uS[i - 1]) * dycs + (vS[i] - vS[i - 1]) * dxi;
        // S13 on the four x-z edges.
        const real b1 = (uT[i] - u0[i]) * dzi + (w0[i + 1] - w0[i]) * dxi;
        const real b2 = (uT[i - 1] - u0[i - 1]) * dzi + (w0[i] - w0[i - 1]) * dxi;
        const real b3 = (u0[i] - uB[i]) * dzi + (wB[i + 1] - wB[i]) * dxi;
        const real b4 = (u0[i - 1] - uB[i - 1]) * dzi + (wB[i] - wB[i - 1]) * dxi;
        // S23 on the four y-z edges.
        const real c1 = (vT[i] - v0[i]) * dzi + (wN[i] - w0[i]) * dycn;
        const real c2 = (v0[i] - vB[i]) * dzi + (wNB[i] - wB[i]) * dycn;
        const real c3 = (vST[i] - vS[i]) * dzi + (w0[i] - wS[i]) * dycs;
        const real c4 = (vS[i] - vSB[i]) * dzi + (wB[i] - wSB[i]) * dycs;
        // Each edge value is twice S_ij; 2 S_ij^2 (i != j) averaged over 4 edges = sum / 8.
        out[i] = s11 * s11 + s22 * s22 + s33 * s33 +
                 0.125 * (a1 * a1 + a2 * a2 + a3 * a3 + a4 * a4 + b1 * b1 + b2 * b2 + b3 * b3 +
                          b4 * b4 + c1 * c1 + c2 * c2 + c3 * c3 + c4 * c4);
      }
    }
}

void filter_width(const grid::Grid& g, const SgsParams& p, real nu, const Walls& walls,
                  real utau_bottom, real utau_top, std::vector<real>& delta) {
  delta.resize(g.ny);
  for (int j = 0; j < g.ny; ++j) {
    delta[j] = g.delta(j);
    if (!p.van_driest_delta || walls.periodic()) continue;
    auto damped = [&](real y, real utau) {
      return karman / c_delta * y * van_driest(y * utau / nu, p.a_plus);
    };
    if (walls.bottom == Wall::no_slip) delta[j] = std::min(delta[j], damped(g.yc(j), utau_bottom));
    if (walls.top == Wall::no_slip) delta[j] = std::min(delta[j], damped(g.ly - g.yc(j), utau_top));
  }
}

void k_equation_viscosity(const grid::Grid& g, const SgsParams& p, const std::vector<real>& delta,
                          const Field& k, Field& nut) {
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < g.nz; ++kk)
    for (int j = 0; j < g.ny; ++j) {
      const real d = delta[j];
      for (int i = 0; i < g.nx; ++i) nut(i, j, kk) = k_equation_nut(k(i, j, kk), d, p.ck);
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

void k_equation_step(const grid::Grid& g, const SgsParams& p, const std::vector<real>& delta,
                     real nu, const Walls& walls, const Field& eps, const Field& u, const Field& v,
                     const Field& w, const Field& s2, const Field& nut, real dt, real a1, real a0,
                     Field& k, Field& ek, Field& kstar, ColumnScratch& scratch) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
  // Explicit part for m = eps_f k: m* = m^n + dt (a1 E - a0 E_old), E = -div(eps_f U k) +
  // div_xz(eps_f (nu + nu_t) grad k) + eps_f P; face values of eps_f are the mean of two cells.
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j) {
      const real dyfi = g.dyfi(j);
      const real *kc = &k(0, j, kk), *kn = &k(0, j + 1, kk), *ks = &k(0, j - 1, kk),
                 *kt = &k(0, j, kk + 1), *kb = &k(0, j, kk - 1);
      const real *N = &nut(0, j, kk), *Nt = &nut(0, j, kk + 1), *Nb = &nut(0, j, kk - 1);
      const real *X = &eps(0, j, kk), *Xn = &eps(0, j + 1, kk), *Xs = &eps(0, j - 1, kk),
                 *Xt = &eps(0, j, kk + 1), *Xb = &eps(0, j, kk - 1);
      const real *uc = &u(0, j, kk), *vc = &v(0, j, kk), *vs = &v(0, j - 1, kk),
                 *wc = &w(0, j, kk), *wb = &w(0, j, kk - 1), *S = &s2(0, j, kk);
      real* __restrict e = &ek(0, j, kk);
      real* __restrict o = &kstar(0, j, kk);
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        const real xe = 0.5 * (X[i] + X[i + 1]), xw = 0.5 * (X[i - 1] + X[i]);
        const real xn = 0.5 * (X[i] + Xn[i]), xs = 0.5 * (Xs[i] + X[i]);
        const real xt = 0.5 * (X[i] + Xt[i]), xb = 0.5 * (Xb[i] + X[i]);
        const real conv =
            (xe * uc[i] * (kc[i] + kc[i + 1]) - xw * uc[i - 1] * (kc[i - 1] + kc[i])) * 0.5 * dxi +
            (xn * vc[i] * (kc[i] + kn[i]) - xs * vs[i] * (ks[i] + kc[i])) * 0.5 * dyfi +
            (xt * wc[i] * (kc[i] + kt[i]) - xb * wb[i] * (kb[i] + kc[i])) * 0.5 * dzi;
        const real dfx = (xe * (nu + 0.5 * (N[i] + N[i + 1])) * (kc[i + 1] - kc[i]) -
                          xw * (nu + 0.5 * (N[i - 1] + N[i])) * (kc[i] - kc[i - 1])) * dxi * dxi;
        const real dfz = (xt * (nu + 0.5 * (N[i] + Nt[i])) * (kt[i] - kc[i]) -
                          xb * (nu + 0.5 * (N[i] + Nb[i])) * (kc[i] - kb[i])) * dzi * dzi;
        // eps_f P and k* = m* / eps_f, written so that eps_f = 1 leaves the arithmetic (and the
        // contraction into fused multiply-adds) of the unfiltered equation bit for bit.
        const real en = -conv + dfx + dfz + sgs_production(X[i] * N[i], S[i]);
        o[i] = kc[i] + dt / X[i] * (a1 * en - a0 * e[i]);
        e[i] = en;
      }
    }
  // Implicit part, row j divided by eps_f(j): (1 + dt C_e sqrt(k^n)/Delta) k - dt / eps_f(j)
  // d/dy(eps_f (nu + nu_t) dk/dy) = k*, backward Euler.
  auto row = [&](int i, int j, int kk, real& a, real& b, real& c) {
    const real diss = dt * p.ce * std::sqrt(k(i, j, kk)) / delta[j];
    const real ec = eps(i, j, kk);
    const real rs = 0.5 * (eps(i, j - 1, kk) + ec) / ec, rn = 0.5 * (ec + eps(i, j + 1, kk)) / ec;
    a = -dt * (nu + 0.5 * (nut(i, j, kk) + nut(i, j - 1, kk))) * rs * g.dyci(j - 1) * g.dyfi(j);
    c = -dt * (nu + 0.5 * (nut(i, j, kk) + nut(i, j + 1, kk))) * rn * g.dyci(j) * g.dyfi(j);
    b = 1 + diss - a - c;
  };
  if (walls.periodic()) {
    solve_y_columns_cyclic(kstar, ny, scratch, row);
  } else {
    // Ghost k = s * first row: zero at no-slip walls, zero gradient at free-slip walls.
    const real sb = walls.bottom == Wall::no_slip ? -1.0 : 1.0;
    const real st = walls.top == Wall::no_slip ? -1.0 : 1.0;
    solve_y_columns(kstar, ny, scratch, [&](int i, int j, int kk, real& a, real& b, real& c) {
      row(i, j, kk, a, b, c);
      fold_wall_ghosts(j, ny, sb, st, a, b, c);
    });
  }
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) k(i, j, kk) = std::max<real>(0, kstar(i, j, kk));
}

}  // namespace sandflow::fluid
