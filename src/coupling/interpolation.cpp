#include "coupling/interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <string>

#include "core/error.hpp"
#include "field/layout.hpp"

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

// z on a slab of a decomposed run: samples at (k0 + k + shift) h, read on the planes k = -1 ..
// nz (the ghost planes hold the neighbours') and, for z faces, -2 (plane_below). Not
// wrapped: a grain that drifted out of the slab reads the planes beside it. t is periodic()'s to
// the bit (s - k0 and floor(s) - k0 are exact), so a slab interpolates as the whole domain does.
Bracket slab_z(real z, real h, real shift, int k0) {
  const real s = z / h - shift - k0, fl = std::floor(s);
  const int k = static_cast<int>(fl);
  return {k, k + 1, s - fl};
}

// The slab of f (null on a whole domain: its ghost planes are not read, z wraps).
const field::Decomposition* slab_of(const field::Field& f) {
  const field::Decomposition* d = f.decomposition();
  return d && d->distributed() ? d : nullptr;
}

// RunError unless a point at z has its samples on the slab's planes: within half a cell of it,
// which the grains a rank owns are (coupling/averaging.hpp).
void check_on_slab(const grid::Grid& g, real z) {
  const Bracket c = slab_z(z, g.dz, field::z_shift(field::Loc::cell), g.k0),
                f = slab_z(z, g.dz, field::z_shift(field::Loc::face_z), g.k0);
  if (c.i0 < -1 || c.i1 > g.nz || f.i0 < -2 || f.i1 > g.nz)
    throw RunError("interpolation: a point at z = " + std::to_string(z) +
                   " m lies more than half a cell outside this rank's slab [" +
                   std::to_string(g.zf(0)) + ", " + std::to_string(g.zf(g.nz)) + ") m");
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

// `below`: plane -2 of a slab's field (plane_below), where bz reaches it; else unused.
real trilinear(const field::Field& f, const Bracket& bx, const Bracket& by, const Bracket& bz,
               const real* below) {
  const auto plane_at = [&](int k) { return k < -1 ? below : f.data() + f.index(-1, -1, k); };
  const real *lo = plane_at(bz.i0), *hi = plane_at(bz.i1);
  const std::ptrdiff_t sy = f.sy();
  const auto at = [&](const real* pl, int i, int j) { return pl[(i + 1) + sy * (j + 1)]; };
  const auto line = [&](const real* pl, int j) {
    return (1 - bx.t) * at(pl, bx.i0, j) + bx.t * at(pl, bx.i1, j);
  };
  const auto plane = [&](const real* pl) {
    return (1 - by.t) * line(pl, by.i0) + by.t * line(pl, by.i1);
  };
  return (1 - bz.t) * plane(lo) + bz.t * plane(hi);
}

// The z bracket of a field's samples: wrapped on a whole domain, on the planes of a slab.
Bracket z_bracket(const grid::Grid& g, bool slab, real z, real shift) {
  return slab ? slab_z(z, g.dz, shift, g.k0) : periodic(z, g.dz, shift, g.nz);
}

real interpolate_with(const grid::Grid& g, const std::vector<real>& yf, const field::Field& f,
                      real x, real y, real z, const real* below) {
  const field::Loc loc = f.loc();
  const Bracket bx = periodic(x, g.dx, field::x_shift(loc), g.nx);
  const Bracket bz = z_bracket(g, slab_of(f) != nullptr, z, field::z_shift(loc));
  const Bracket by = loc == field::Loc::face_y ? faces_y(g, yf, y) : centres_y(g, yf, y);
  return trilinear(f, bx, by, bz, below);
}

}  // namespace

real interpolate(const grid::Grid& g, const field::Field& f, real x, real y, real z) {
  if (slab_of(f)) {
    check_on_slab(g, z);
    if (f.loc() == field::Loc::face_z &&
        slab_z(z, g.dz, field::z_shift(field::Loc::face_z), g.k0).i0 < -1)
      throw RunError("interpolate: a z-face field of a slab below its bottom face needs the "
                     "neighbour's plane: use interpolate_to_points");
  }
  return interpolate_with(g, g.y_faces(), f, x, y, z, nullptr);
}

void interpolate_to_points(const grid::Grid& g, const field::Field& f, const std::vector<real>& x,
                           const std::vector<real>& y, const std::vector<real>& z,
                           std::vector<real>& out) {
  const std::vector<real> yf = g.y_faces();
  const long n = static_cast<long>(x.size());
  std::vector<real> below;
  if (const field::Decomposition* d = slab_of(f)) {
    for (long i = 0; i < n; ++i) check_on_slab(g, z[i]);
    if (f.loc() == field::Loc::face_z) d->plane_below(f, below);
  }
  out.resize(x.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i)
    out[i] = interpolate_with(g, yf, f, x[i], y[i], z[i], below.data());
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
  // On a slab: every field of it (the brackets are shared), the grains on its planes, and the
  // plane below for the z-face fields (w, grad_z p).
  const bool slab = slab_of(f.u) != nullptr;
  std::vector<real> below[std::size(pairs)];
  for (std::size_t q = 0; q < std::size(pairs); ++q) {
    const field::Decomposition* d = slab_of(*pairs[q].first);
    if ((d != nullptr) != slab)
      throw RunError("interpolate_to_grains: fields of a slab and of the whole domain mixed");
    if (d && pairs[q].first->loc() == field::Loc::face_z) d->plane_below(*pairs[q].first, below[q]);
  }
  if (slab)
    for (long m = 0; m < n; ++m) check_on_slab(g, p.z[m]);
#pragma omp parallel for schedule(static)
  for (long m = 0; m < n; ++m) {
    // The two brackets of each direction (centres, faces), found once for all ten fields.
    using field::Loc, field::x_shift, field::z_shift;
    const Bracket xc = periodic(p.x[m], g.dx, x_shift(Loc::cell), g.nx),
                  xf = periodic(p.x[m], g.dx, x_shift(Loc::face_x), g.nx);
    const Bracket zc = z_bracket(g, slab, p.z[m], z_shift(Loc::cell)),
                  zf = z_bracket(g, slab, p.z[m], z_shift(Loc::face_z));
    const Bracket yc = centres_y(g, yf, p.y[m]), yfc = faces_y(g, yf, p.y[m]);
    for (std::size_t q = 0; q < std::size(pairs); ++q) {
      const auto& [field, values] = pairs[q];
      const field::Loc loc = field->loc();
      (*values)[m] = trilinear(*field, loc == field::Loc::face_x ? xf : xc,
                               loc == field::Loc::face_y ? yfc : yc,
                               loc == field::Loc::face_z ? zf : zc, below[q].data());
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
        gpx(i, j, k) = (p(i + 1, j, k) - p(i, j, k)) * g.dxi + mean.x;
        gpz(i, j, k) = (p(i, j, k + 1) - p(i, j, k)) * g.dzi + mean.z;
        if (j < ny) gpy(i, j, k) = (p(i, j + 1, k) - p(i, j, k)) * g.dyci(j) + mean.y;
      }
  if (const field::Decomposition* d = slab_of(p))
    for (field::Field* f : {&gpx, &gpy, &gpz}) d->exchange_z(*f);
}

void vorticity(const grid::Grid& g, const field::Field& u, const field::Field& v,
               const field::Field& w, field::Field& ox, field::Field& oy, field::Field& oz) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const real dxi = g.dxi, dzi = g.dzi;
  // Edge values (field/layout.hpp): x-edges (xc(i), yf(j+1), zf(k+1)), y-edges (xf(i+1), yc(j),
  // zf(k+1)), z-edges (xf(i+1), yf(j+1), zc(k)); the y-face index j runs -1..ny-1 (walls at -1
  // and ny-1). The edges of index -1 in x and z, and the velocities of index nx, nz, come from
  // the ghosts (periodic images, or the neighbouring slabs' planes).
  const auto ex = [&](int i, int j, int k) {
    return (w(i, j + 1, k) - w(i, j, k)) * g.dyci(j) - (v(i, j, k + 1) - v(i, j, k)) * dzi;
  };
  const auto ey = [&](int i, int j, int k) {
    return (u(i, j, k + 1) - u(i, j, k)) * dzi - (w(i + 1, j, k) - w(i, j, k)) * dxi;
  };
  const auto ez = [&](int i, int j, int k) {
    return (v(i + 1, j, k) - v(i, j, k)) * dxi - (u(i, j + 1, k) - u(i, j, k)) * g.dyci(j);
  };
  // The four edges of a direction around cell (i, j, k).
  const auto cx = [&](int i, int j, int k) {
    return 0.25 * (ex(i, j - 1, k - 1) + ex(i, j, k - 1) + ex(i, j - 1, k) + ex(i, j, k));
  };
  const auto cy = [&](int i, int j, int k) {
    return 0.25 * (ey(i - 1, j, k - 1) + ey(i, j, k - 1) + ey(i - 1, j, k) + ey(i, j, k));
  };
  const auto cz = [&](int i, int j, int k) {
    return 0.25 * (ez(i - 1, j - 1, k) + ez(i, j - 1, k) + ez(i - 1, j, k) + ez(i, j, k));
  };
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        ox(i, j, k) = cx(i, j, k);
        oy(i, j, k) = cy(i, j, k);
        oz(i, j, k) = cz(i, j, k);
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
        const real wx = 0.5 * (ex(i, r.wall, k - 1) + ex(i, r.wall, k));
        const real wz = 0.5 * (ez(i - 1, r.wall, k) + ez(i, r.wall, k));
        const int jg = r.ghost;
        ox(i, jg, k) = 2 * wx - ox(i, r.inner, k);
        oz(i, jg, k) = 2 * wz - oz(i, r.inner, k);
        oy(i, jg, k) = cy(i, jg, k);
      }
  if (const field::Decomposition* slab = slab_of(u))
    for (field::Field* f : {&ox, &oy, &oz}) slab->exchange_z(*f);
}

}  // namespace sandflow::coupling
