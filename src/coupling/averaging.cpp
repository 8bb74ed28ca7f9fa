#include "coupling/averaging.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace sandflow::coupling {

namespace {

// A field of one slab of a decomposed run: its z ghost planes stand for the neighbouring slabs'
// planes (on a whole domain they are the periodic images, which the operators here do not read).
const field::Decomposition* slab_of(const field::Field& f) {
  const field::Decomposition* d = f.decomposition();
  return d && d->distributed() ? d : nullptr;
}

// The ghost planes of a slab's field from its neighbours; nothing on a whole domain.
void exchange_on_slab(field::Field& f) {
  if (const field::Decomposition* d = slab_of(f)) d->exchange_z(f);
}

}  // namespace

void CellSort::build(const grid::Grid& g, const std::vector<real>& x, const std::vector<real>& y,
                     const std::vector<real>& z) {
  const std::size_t n = x.size();
  const bool slab = g.nz < g.nz_global;
  first_plane_ = slab ? -1 : 0;
  planes_ = slab ? g.nz + 2 : g.nz;
  const std::size_t ncell = static_cast<std::size_t>(g.nx) * g.ny * planes_;
  const std::vector<real> yf = g.y_faces();
  // A grain outside the planes gets this cell, and the error after the parallel loop.
  constexpr std::uint32_t outside = ~std::uint32_t{0};
  cell_.resize(n);
  const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long m = 0; m < nl; ++m) {
    const auto wrap = [](real s, int nc) {
      int i = static_cast<int>(std::floor(s)) % nc;
      return i < 0 ? i + nc : i;
    };
    const int i = wrap(x[m] * g.dxi, g.nx);
    const int k = slab ? static_cast<int>(std::floor(z[m] * g.dzi)) - g.k0 : wrap(z[m] * g.dzi, g.nz);
    const int j = std::clamp(
        static_cast<int>(std::upper_bound(yf.begin(), yf.end(), y[m]) - yf.begin()) - 1, 0,
        g.ny - 1);
    const int kc = k - first_plane_;
    cell_[m] = kc < 0 || kc >= planes_
                   ? outside
                   : static_cast<std::uint32_t>(i + g.nx * (j + static_cast<std::size_t>(g.ny) * kc));
  }
  // Counting sort, stable by grain index.
  offsets_.assign(ncell + 1, 0);
  for (std::size_t m = 0; m < n; ++m) {
    if (cell_[m] == outside)
      throw RunError("CellSort: grain " + std::to_string(m) + " at z = " + std::to_string(z[m]) +
                     " m lies more than a cell outside this rank's slab [" +
                     std::to_string(g.zf(0)) + ", " + std::to_string(g.zf(g.nz)) + ") m");
    ++offsets_[cell_[m] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) offsets_[c + 1] += offsets_[c];
  std::vector<std::size_t> next(offsets_.begin(), offsets_.end() - 1);
  order_.resize(n);
  for (std::size_t m = 0; m < n; ++m) order_[next[cell_[m]]++] = static_cast<std::uint32_t>(m);
}

void deposit(const grid::Grid& g, const CellSort& s, const std::vector<real>& q, field::Field& c) {
  if (q.size() != s.grains())
    throw RunError("deposit: " + std::to_string(q.size()) + " values for " +
                   std::to_string(s.grains()) + " sorted grains");
  const field::Decomposition* slab = slab_of(c);
  if ((s.first_plane() < 0) != (slab != nullptr))
    throw RunError("deposit: grains sorted on a " +
                   std::string(s.first_plane() < 0 ? "slab" : "whole domain") +
                   " into a field of a " + (slab ? "slab" : "whole domain"));
  const auto& order = s.order();
  const int first = s.first_plane(), last = first + s.planes();
  // The halo planes start empty, ghost rows and columns too: accumulate_z adds whole planes.
  if (slab)
    for (int k : {-1, g.nz}) std::fill_n(&c(-1, -1, k), c.sz(), 0.0);
#pragma omp parallel for schedule(static)
  for (int k = first; k < last; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const real vi = 1 / (g.dx * g.dyf(j) * g.dz);
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t cell = i + g.nx * (j + static_cast<std::size_t>(g.ny) * (k - first));
        real sum = 0;
        for (std::size_t m = s.offset(cell); m < s.offset(cell + 1); ++m) sum += q[order[m]];
        c(i, j, k) = sum * vi;
      }
    }
  if (slab) slab->accumulate_z(c);
}

void gather(const grid::Grid& g, const CellSort& s, const field::Field& c, std::vector<real>& out) {
  const auto& cell = s.cell();
  const long n = static_cast<long>(cell.size());
  out.resize(cell.size());
  const int nx = g.nx, ny = g.ny, first = s.first_plane();
#pragma omp parallel for schedule(static)
  for (long m = 0; m < n; ++m) {
    const int cm = static_cast<int>(cell[m]);
    out[m] = c(cm % nx, (cm / nx) % ny, cm / (nx * ny) + first);
  }
}

Smoother::Smoother(const grid::Grid& g, SmoothingParams p, field::DecompositionPtr decomposition)
    : p_(p) {
  if (!(p.bandwidth_h > 0) || !(p.bandwidth_v > 0))
    throw InputError("averaging bandwidths must be > 0 (got horizontal " +
                     std::to_string(p.bandwidth_h) + ", vertical " + std::to_string(p.bandwidth_v) +
                     ")");
  if (p.n_steps < 1)
    throw InputError("averaging n_steps must be >= 1 (got " + std::to_string(p.n_steps) + ")");
  // Pseudo-time T = 1; D = b^2 / 4 gives the heat kernel exp(-r^2 / (4 D T)). In x and z the
  // FFT diagonalises the diffusion, so its exact semigroup costs one multiplication per mode;
  // in y (stretched, walls) n backward-Euler steps, one tridiagonal solve each, shared by all
  // modes.
  const real dtau = 1.0 / p.n_steps;
  const real dh = 0.25 * p.bandwidth_h * p.bandwidth_h, dv = 0.25 * p.bandwidth_v * p.bandwidth_v;
  solver_ = std::make_unique<fluid::SpectralSolver>(
      g, fluid::HelmholtzCoeffs{1, 0, -dtau * dv, 0}, std::move(decomposition));
  solver_->set_xz_heat(dh, dh);
}

void Smoother::smooth(field::Field& c) {
  const double t0 = omp_get_wtime();
  solver_->solve(c, p_.n_steps);
  seconds_ += omp_get_wtime() - t0;
}

real face_volume(const grid::Grid& g, field::Loc loc, int j) {
  if (loc != field::Loc::face_y) return g.dx * g.dyf(j) * g.dz;
  if (g.periodic_y) return g.dx * g.dyf(0) * g.dz;
  if (j < 0 || j >= g.ny - 1) return 0;  // wall faces
  // Interior face j: its own half cells, plus the outer halves of the wall cells.
  real h = g.dyc(j);
  if (j == 0) h += 0.5 * g.dyf(0);
  if (j == g.ny - 2) h += 0.5 * g.dyf(g.ny - 1);
  return g.dx * h * g.dz;
}

void cells_to_faces(const grid::Grid& g, const field::Field& c, field::Field& f) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const field::Loc loc = f.loc();
  if (loc == field::Loc::cell) throw RunError("cells_to_faces: the target must be a face field");
  const bool slab = slab_of(c) != nullptr;
  // Each face between its cell and the next one up (field/layout.hpp). y faces with walls: face j
  // between cells j and j+1 takes the half cells beside it, and the whole of a wall cell, over
  // the face's control volume: weights per row, the same for every (i, k).
  std::vector<real> wlo(ny, 0.0), whi(ny, 0.0);
  if (loc == field::Loc::face_y && !g.periodic_y)
    for (int j = 0; j + 1 < ny; ++j) {
      const real s = g.dx * g.dz / face_volume(g, loc, j);
      wlo[j] = (j == 0 ? 1.0 : 0.5) * g.dyf(j) * s;
      whi[j] = (j + 1 == ny - 1 ? 1.0 : 0.5) * g.dyf(j + 1) * s;
    }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    if (loc == field::Loc::face_x) {
      for (int j = 0; j < ny; ++j) {
        const real* r = &c(0, j, k);
        real* o = &f(0, j, k);
        for (int i = 0; i + 1 < nx; ++i) o[i] = 0.5 * (r[i] + r[i + 1]);
        o[nx - 1] = 0.5 * (r[nx - 1] + r[0]);
      }
    } else if (loc == field::Loc::face_z) {
      const int kp = k + 1 == nz && !slab ? 0 : k + 1;
      for (int j = 0; j < ny; ++j) {
        const real* r = &c(0, j, k);
        const real* u = &c(0, j, kp);
        real* o = &f(0, j, k);
        for (int i = 0; i < nx; ++i) o[i] = 0.5 * (r[i] + u[i]);
      }
    } else if (g.periodic_y) {
      for (int j = 0; j < ny; ++j) {
        const real* r = &c(0, j, k);
        const real* u = &c(0, j + 1 == ny ? 0 : j + 1, k);
        real* o = &f(0, j, k);
        for (int i = 0; i < nx; ++i) o[i] = 0.5 * (r[i] + u[i]);
      }
    } else {
      for (int j : {-1, ny - 1}) std::fill_n(&f(0, j, k), nx, 0.0);  // wall faces
      for (int j = 0; j + 1 < ny; ++j) {
        const real* r = &c(0, j, k);
        const real* u = &c(0, j + 1, k);
        real* o = &f(0, j, k);
        const real a = wlo[j], b = whi[j];
        for (int i = 0; i < nx; ++i) o[i] = a * r[i] + b * u[i];
      }
    }
  }
}

void faces_to_cells(const grid::Grid& g, const field::Field& f, field::Field& c) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const field::Loc loc = f.loc();
  if (loc == field::Loc::cell) throw RunError("faces_to_cells: the source must be a face field");
  const bool slab = slab_of(f) != nullptr;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        real v;
        if (loc == field::Loc::face_x) {
          v = 0.5 * (f(i == 0 ? nx - 1 : i - 1, j, k) + f(i, j, k));
        } else if (loc == field::Loc::face_z) {
          v = 0.5 * (f(i, j, k == 0 && !slab ? nz - 1 : k - 1) + f(i, j, k));
        } else if (g.periodic_y) {
          v = 0.5 * (f(i, j == 0 ? ny - 1 : j - 1, k) + f(i, j, k));
        } else if (j == 0) {
          v = f(i, 0, k);  // the bottom cell lies wholly with its top face
        } else if (j == ny - 1) {
          v = f(i, ny - 2, k);
        } else {
          v = 0.5 * (f(i, j - 1, k) + f(i, j, k));
        }
        c(i, j, k) = v;
      }
}

void grains_to_cells(const grid::Grid& g, const CellSort& s, Smoother& sm,
                     const std::vector<real>& q, field::Field& c) {
  deposit(g, s, q, c);
  sm.smooth(c);
}

void grains_to_faces(const grid::Grid& g, const CellSort& s, Smoother& sm,
                     const std::vector<real>& q, field::Field& scratch, field::Field& f) {
  grains_to_cells(g, s, sm, q, scratch);
  exchange_on_slab(scratch);
  cells_to_faces(g, scratch, f);
}

void faces_to_grains(const grid::Grid& g, const CellSort& s, Smoother& sm, const field::Field& f,
                     field::Field& scratch, std::vector<real>& out) {
  faces_to_cells(g, f, scratch);
  sm.smooth(scratch);
  exchange_on_slab(scratch);
  gather(g, s, scratch, out);
}

void fluid_fraction(const field::Field& eps_s, real eps_max, field::Field& eps_f) {
  const int nx = eps_s.nx(), ny = eps_s.ny(), nz = eps_s.nz();
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) eps_f(i, j, k) = 1 - std::min(eps_s(i, j, k), eps_max);
}

}  // namespace sandflow::coupling
