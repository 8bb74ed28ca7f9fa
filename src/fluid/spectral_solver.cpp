#include "fluid/spectral_solver.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.hpp"

namespace sandflow::fluid {

namespace {
// FFTW's planner is not thread-safe; plans are made under one lock.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}
// Eigenvalue of the periodic second difference for mode m of n cells of width h.
real eig(int m, int n, real h) {
  const real s = std::sin(pi * m / n);
  return -4 * s * s / (h * h);
}
}  // namespace

SpectralSolver::SpectralSolver(const grid::Grid& g, HelmholtzCoeffs c)
    : g_(g), c_(c), nh_(g.nx / 2 + 1) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const std::size_t nreal = static_cast<std::size_t>(nx) * ny * nz;
  const std::size_t ncplx = static_cast<std::size_t>(nh_) * ny * nz;
  buf_ = static_cast<real*>(fftw_malloc(sizeof(real) * nreal));
  spec_ = static_cast<std::complex<real>*>(fftw_malloc(sizeof(fftw_complex) * ncplx));
  if (!buf_ || !spec_) throw RunError("cannot allocate the FFT buffers");
  auto* sp = reinterpret_cast<fftw_complex*>(spec_);
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    const unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
    if (g.periodic_y) {
      plan_f_ = fftw_plan_dft_r2c_3d(nz, ny, nx, buf_, sp, flags);
      plan_b_ = fftw_plan_dft_c2r_3d(nz, ny, nx, sp, buf_, flags);
    } else {  // one x-z plane; executed plane by plane (new-array execute is thread-safe)
      plan_f_ = fftw_plan_dft_r2c_2d(nz, nx, buf_, sp, flags);
      plan_b_ = fftw_plan_dft_c2r_2d(nz, nx, sp, buf_, flags);
    }
  }
  if (!plan_f_ || !plan_b_) throw RunError("FFTW could not plan the Poisson transforms");

  const real sx = c.cx, sy = c.cy, sz = c.cz;
  if (g.periodic_y) {
    inv_eig_.resize(ncplx);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int m = 0; m < nh_; ++m) {
          const real e = c.c0 + sx * eig(m, nx, g.dx) + sy * eig(j, ny, g.dyf(0)) +
                         sz * eig(k, nz, g.dz);
          const bool mean = (m == 0 && j == 0 && k == 0);
          inv_eig_[(static_cast<std::size_t>(k) * ny + j) * nh_ + m] =
              (mean && c.c0 == 0) ? 0.0 : 1.0 / e;
        }
    return;
  }
  // Rows a_j x_{j-1} + b_j x_j + c_j x_{j+1}; no flux through the wall faces.
  const std::size_t nm = static_cast<std::size_t>(nh_) * nz;
  a_.assign(ny, 0.0);
  std::vector<real> cu(ny, 0.0);
  for (int j = 0; j < ny; ++j) {
    if (j > 0) a_[j] = sy * g.dyfi(j) * g.dyci(j - 1);
    if (j < ny - 1) cu[j] = sy * g.dyfi(j) * g.dyci(j);
  }
  inv_.resize(nm * ny);
  cp_.resize(nm * ny);
  for (int k = 0; k < nz; ++k)
    for (int m = 0; m < nh_; ++m) {
      const std::size_t q = static_cast<std::size_t>(k) * nh_ + m;
      const real lam = c.c0 + sx * eig(m, nx, g.dx) + sz * eig(k, nz, g.dz);
      const bool pin = (m == 0 && k == 0 && c.c0 == 0);  // singular mean mode
      real cprev = 0;
      for (int j = 0; j < ny; ++j) {
        real b = lam - a_[j] - cu[j];
        real cj = cu[j];
        if (pin && j == 0) {
          b = 1;
          cj = 0;
        }
        const real den = b - (j > 0 ? a_[j] * cprev : 0.0);
        if (den == 0) throw RunError("singular tridiagonal system in the spectral solver");
        inv_[j * nm + q] = 1 / den;
        cp_[j * nm + q] = cj / den;
        cprev = cj / den;
      }
    }
}

SpectralSolver::~SpectralSolver() {
  std::lock_guard<std::mutex> lock(planner_mutex());
  if (plan_f_) fftw_destroy_plan(static_cast<fftw_plan>(plan_f_));
  if (plan_b_) fftw_destroy_plan(static_cast<fftw_plan>(plan_b_));
  fftw_free(buf_);
  fftw_free(spec_);
}

void SpectralSolver::solve(field::Field& f, int repeats) {
  if (repeats < 1 || (repeats > 1 && c_.c0 == 0))
    throw RunError("spectral solver: repeated solves need c0 != 0 and repeats >= 1");
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz, nh = nh_;
  auto pf = static_cast<fftw_plan>(plan_f_);
  auto pb = static_cast<fftw_plan>(plan_b_);
  auto* sp = reinterpret_cast<fftw_complex*>(spec_);
  if (g_.periodic_y) {
    const real norm = 1.0 / (static_cast<real>(nx) * ny * nz);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        std::copy_n(&f(0, j, k), nx, buf_ + (static_cast<std::size_t>(k) * ny + j) * nx);
    fftw_execute_dft_r2c(pf, buf_, sp);
    const std::size_t n = inv_eig_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < n; ++q) {
      real m = norm;
      for (int r = 0; r < repeats; ++r) m *= inv_eig_[q];
      spec_[q] *= m;
    }
    fftw_execute_dft_c2r(pb, sp, buf_);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        std::copy_n(buf_ + (static_cast<std::size_t>(k) * ny + j) * nx, nx, &f(0, j, k));
    return;
  }
  const std::size_t plane = static_cast<std::size_t>(nx) * nz;
  const std::size_t nm = static_cast<std::size_t>(nh) * nz;
  const real norm = 1.0 / (static_cast<real>(nx) * nz);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    for (int k = 0; k < nz; ++k) std::copy_n(&f(0, j, k), nx, b + static_cast<std::size_t>(k) * nx);
    fftw_execute_dft_r2c(pf, b, sp + j * nm);
  }
  if (c_.c0 == 0) spec_[0] = 0;  // pinned row of the mean mode
  // Thomas algorithm across all modes at once (inner loop contiguous in the mode index).
  constexpr std::size_t chunk = 64;
  const std::size_t nchunks = (nm + chunk - 1) / chunk;
#pragma omp parallel for schedule(static)
  for (std::size_t ch = 0; ch < nchunks; ++ch) {
    const std::size_t q0 = ch * chunk, q1 = std::min(nm, q0 + chunk);
    for (int r = 0; r < repeats; ++r) {
      for (std::size_t q = q0; q < q1; ++q) spec_[q] *= inv_[q];
      for (int j = 1; j < ny; ++j) {
        const real a = a_[j];
        std::complex<real>* d = spec_ + j * nm;
        const std::complex<real>* dm = d - nm;
        const real* iv = inv_.data() + j * nm;
        for (std::size_t q = q0; q < q1; ++q) d[q] = (d[q] - a * dm[q]) * iv[q];
      }
      for (int j = ny - 2; j >= 0; --j) {
        std::complex<real>* d = spec_ + j * nm;
        const std::complex<real>* dp = d + nm;
        const real* c = cp_.data() + j * nm;
        for (std::size_t q = q0; q < q1; ++q) d[q] -= c[q] * dp[q];
      }
    }
  }
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    fftw_execute_dft_c2r(pb, sp + j * nm, b);
    for (int k = 0; k < nz; ++k) {
      real* out = &f(0, j, k);
      const real* in = b + static_cast<std::size_t>(k) * nx;
      for (int i = 0; i < nx; ++i) out[i] = in[i] * norm;
    }
  }
}

void SpectralSolver::apply(const field::Field& x, field::Field& out) const {
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  const real dxi2 = g_.dxi * g_.dxi, dzi2 = g_.dzi * g_.dzi;
  const bool walls = !g_.periodic_y;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      // Zero flux through wall faces whatever the ghosts hold.
      const real fs = (walls && j == 0) ? 0.0 : g_.dyci(j - 1);
      const real fn = (walls && j == ny - 1) ? 0.0 : g_.dyci(j);
      const real dyfi = g_.dyfi(j);
      for (int i = 0; i < nx; ++i) {
        const real xc = x(i, j, k);
        const real lx = (x(i + 1, j, k) - 2 * xc + x(i - 1, j, k)) * dxi2;
        const real lz = (x(i, j, k + 1) - 2 * xc + x(i, j, k - 1)) * dzi2;
        const real ly = ((x(i, j + 1, k) - xc) * fn - (xc - x(i, j - 1, k)) * fs) * dyfi;
        out(i, j, k) = c_.c0 * xc + c_.cx * lx + c_.cy * ly + c_.cz * lz;
      }
    }
}

}  // namespace sandflow::fluid
