#include "coupling/interpolation.hpp"

#include <algorithm>
#include <cmath>

namespace sandflow::coupling {

namespace {

// One direction of the stencil: value = (1 - t) f[i0] + t f[i1].
struct Bracket {
  int i0, i1;
  real t;
};

// Periodic samples at (i + shift) h, i = 0..n-1.
Bracket periodic(real x, real h, real shift, int n) {
  const real s = x / h - shift, fl = std::floor(s);
  int i0 = static_cast<int>(fl) % n;
  if (i0 < 0) i0 += n;
  return {i0, i0 + 1 == n ? 0 : i0 + 1, s - fl};
}

// The cell jc with yf(jc) <= y < yf(jc+1), clamped to 0..ny-1.
int cell_of(const std::vector<real>& yf, real y) {
  const int ny = static_cast<int>(yf.size()) - 1;
  const int j = static_cast<int>(std::upper_bound(yf.begin(), yf.end(), y) - yf.begin()) - 1;
  return std::clamp(j, 0, ny - 1);
}

// Samples at the centres yc(-1..ny) (ghosts included).
Bracket centres_y(const grid::Grid& g, const std::vector<real>& yf, real y) {
  const int jc = cell_of(yf, y);
  const int j0 = y < g.yc(jc) ? jc - 1 : jc;
  return {j0, j0 + 1, (y - g.yc(j0)) * g.dyci(j0)};
}

// Samples at the faces yf(0..ny), stored at index j - 1.
Bracket faces_y(const grid::Grid& g, const std::vector<real>& yf, real y) {
  const int jc = cell_of(yf, y);
  return {jc - 1, jc, (y - yf[jc]) * g.dyfi(jc)};
}

real trilinear(const field::Field& f, const Bracket& bx, const Bracket& by, const Bracket& bz) {
  const real* d = f.data();
  const auto at = [&](int i, int j, int k) { return d[f.index(i, j, k)]; };
  const auto line = [&](int j, int k) { return (1 - bx.t) * at(bx.i0, j, k) + bx.t * at(bx.i1, j, k); };
  const auto plane = [&](int k) { return (1 - by.t) * line(by.i0, k) + by.t * line(by.i1, k); };
  return (1 - bz.t) * plane(bz.i0) + bz.t * plane(bz.i1);
}

real interpolate_with(const grid::Grid& g, const std::vector<real>& yf, const field::Field& f,
                      real x, real y, real z) {
  const field::Loc loc = f.loc();
  const Bracket bx = periodic(x, g.dx, loc == field::Loc::face_x ? 0.0 : 0.5, g.nx);
  const Bracket bz = periodic(z, g.dz, loc == field::Loc::face_z ? 0.0 : 0.5, g.nz);
  const Bracket by = loc == field::Loc::face_y ? faces_y(g, yf, y) : centres_y(g, yf, y);
  return trilinear(f, bx, by, bz);
}

}  // namespace

real interpolate(const grid::Grid& g, const field::Field& f, real x, real y, real z) {
  return interpolate_with(g, g.y_faces(), f, x, y, z);
}

void interpolate_to_points(const grid::Grid& g, const field::Field& f, const std::vector<real>& x,
                           const std::vector<real>& y, const std::vector<real>& z,
                           std::vector<real>& out) {
  const std::vector<real> yf = g.y_faces();
  const long n = static_cast<long>(x.size());
  out.resize(x.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) out[i] = interpolate_with(g, yf, f, x[i], y[i], z[i]);
}

void interpolate_to_grains(const grid::Grid& g, const FluidFields& f, const dem::Particles& p,
                           FluidAtGrains& at) {
  at.resize(p.size());
  const std::vector<real> yf = g.y_faces();
  const std::pair<const field::Field*, std::vector<real>*> pairs[] = {
      {&f.u, &at.ux},    {&f.v, &at.uy},    {&f.w, &at.uz},    {&f.eps_f, &at.eps},
      {&f.gpx, &at.gpx}, {&f.gpy, &at.gpy}, {&f.gpz, &at.gpz}, {&f.ox, &at.ox},
      {&f.oy, &at.oy},   {&f.oz, &at.oz}};
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static)
  for (long m = 0; m < n; ++m) {
    // The two brackets of each direction (centres, faces), found once for all ten fields.
    const Bracket xc = periodic(p.x[m], g.dx, 0.5, g.nx), xf = periodic(p.x[m], g.dx, 0.0, g.nx);
    const Bracket zc = periodic(p.z[m], g.dz, 0.5, g.nz), zf = periodic(p.z[m], g.dz, 0.0, g.nz);
    const Bracket yc = centres_y(g, yf, p.y[m]), yfc = faces_y(g, yf, p.y[m]);
    for (const auto& [field, values] : pairs) {
      const field::Loc loc = field->loc();
      (*values)[m] = trilinear(*field, loc == field::Loc::face_x ? xf : xc,
                               loc == field::Loc::face_y ? yfc : yc,
                               loc == field::Loc::face_z ? zf : zc);
    }
  }
}

void pressure_gradient(const grid::Grid& g, const field::Field& p, Vec3 mean, field::Field& gpx,
                       field::Field& gpy, field::Field& gpz) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = -1; j <= ny; ++j)
      for (int i = 0; i < nx; ++i) {
        gpx(i, j, k) = (p(i, j, k) - p(i - 1, j, k)) * g.dxi + mean.x;
        gpz(i, j, k) = (p(i, j, k) - p(i, j, k - 1)) * g.dzi + mean.z;
        if (j < ny) gpy(i, j, k) = (p(i, j + 1, k) - p(i, j, k)) * g.dyci(j) + mean.y;
      }
}

void vorticity(const grid::Grid& g, const field::Field& u, const field::Field& v,
               const field::Field& w, field::Field& ox, field::Field& oy, field::Field& oz) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
  // Edge values: x-edges (xc, yf(j+1), zf(k)), y-edges (xf(i), yc(j), zf(k)), z-edges
  // (xf(i), yf(j+1), zc(k)); the y-face index j runs -1..ny-1 (walls at -1 and ny-1).
  const auto ex = [&](int i, int j, int k) {
    return (w(i, j + 1, k) - w(i, j, k)) * g.dyci(j) - (v(i, j, k) - v(i, j, k - 1)) * dzi;
  };
  const auto ey = [&](int i, int j, int k) {
    return (u(i, j, k) - u(i, j, k - 1)) * dzi - (w(i, j, k) - w(i - 1, j, k)) * dxi;
  };
  const auto ez = [&](int i, int j, int k) {
    return (v(i, j, k) - v(i - 1, j, k)) * dxi - (u(i, j + 1, k) - u(i, j, k)) * g.dyci(j);
  };
  // x and z neighbours wrap (the edge at i = nx is the one at i = 0).
  const auto ip = [nx](int i) { return i + 1 == nx ? 0 : i + 1; };
  const auto kp = [nz](int k) { return k + 1 == nz ? 0 : k + 1; };
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        ox(i, j, k) = 0.25 * (ex(i, j - 1, k) + ex(i, j, k) + ex(i, j - 1, kp(k)) + ex(i, j, kp(k)));
        oy(i, j, k) = 0.25 * (ey(i, j, k) + ey(ip(i), j, k) + ey(i, j, kp(k)) + ey(ip(i), j, kp(k)));
        oz(i, j, k) = 0.25 * (ez(i, j - 1, k) + ez(ip(i), j - 1, k) + ez(i, j, k) + ez(ip(i), j, k));
      }
  // Ghost rows. x and z components: twice the wall value (mean of the wall edges) minus the first
  // centre, so that the wall value sits on the wall. y component: the same edge mean as inside,
  // on the ghost rows of u and w (zero on a no-slip wall, mirrored at free slip).
  struct Row {
    int wall, inner, ghost;  // y-face index of the wall, first cell, ghost cell
  };
  const Row rows[2] = {{-1, 0, -1}, {ny - 1, ny - 1, ny}};
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i)
      for (const Row& r : rows) {
        const real wx = 0.5 * (ex(i, r.wall, k) + ex(i, r.wall, kp(k)));
        const real wz = 0.5 * (ez(i, r.wall, k) + ez(ip(i), r.wall, k));
        const int jg = r.ghost;
        ox(i, jg, k) = 2 * wx - ox(i, r.inner, k);
        oz(i, jg, k) = 2 * wz - oz(i, r.inner, k);
        oy(i, jg, k) = 0.25 * (ey(i, jg, k) + ey(ip(i), jg, k) + ey(i, jg, kp(k)) + ey(ip(i), jg, kp(k)));
      }
}

}  // namespace sandflow::coupling
