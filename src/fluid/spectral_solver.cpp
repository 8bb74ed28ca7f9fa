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
// Eigenvalue of the cell-centred second difference with zero-flux ends, for cosine mode m.
real eig_walls(int m, int n, real h) {
  const real s = std::sin(0.5 * pi * m / n);
  return -4 * s * s / (h * h);
}
}  // namespace

SpectralSolver::SpectralSolver(const grid::Grid& g, HelmholtzCoeffs c,
                               field::DecompositionPtr decomposition, XZBoundary xz,
                               TopBoundary top)
    : g_(g), c_(c), walls_xz_(xz == XZBoundary::walls),
      top_value_(top == TopBoundary::zero_value), walls_z_(xz == XZBoundary::walls_z),
      nh_(g.nx / 2 + 1), dec_(std::move(decomposition)) {
  if (walls_z_ && (distributed() || g.periodic_y))
    throw RunError("spectral solver: walls in z need one rank and walls in y");
  if (top_value_ && g.periodic_y)
    throw RunError("spectral solver: a zero value at the top needs walls in y");
  if (walls_xz_) {
    if (distributed() || g.periodic_y)
      throw RunError("spectral solver: walls in x and z need one rank and walls in y");
    const std::size_t nreal = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
    buf_ = static_cast<real*>(fftw_malloc(sizeof(real) * nreal));
    if (!buf_) throw RunError("cannot allocate the FFT buffers");
    {
      std::lock_guard<std::mutex> lock(planner_mutex());
      const unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
      // One x-z plane in place; executed plane by plane.
      plan_f_ = fftw_plan_r2r_2d(g.nz, g.nx, buf_, buf_, FFTW_REDFT10, FFTW_REDFT10, flags);
      plan_b_ = fftw_plan_r2r_2d(g.nz, g.nx, buf_, buf_, FFTW_REDFT01, FFTW_REDFT01, flags);
    }
    if (!plan_f_ || !plan_b_) throw RunError("FFTW could not plan the cosine transforms");
    uniform_ = c.cx == 0 && c.cz == 0 && c.c0 != 0;
    const int nx = g.nx;
    // Modes q = k nx + m, the r2r plane's layout; uniform: mode 0's system for all.
    factorise(uniform_ ? 1 : static_cast<std::size_t>(nx) * g.nz, [&](std::size_t q, bool& pin) {
      const int k = static_cast<int>(q / nx), m = static_cast<int>(q % nx);
      pin = (m == 0 && k == 0 && c.c0 == 0);
      return c.c0 + c.cx * eig_walls(m, nx, g.dx) + c.cz * eig_walls(k, g.nz, g.dz);
    });
    return;
  }
  if (distributed()) {
    plan_distributed();
    return;
  }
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
    } else if (walls_z_) {
      // x rows of one plane, then cosine transforms along z of each mode's real and imaginary
      // parts in place (2 nh interleaved sequences of stride 2 nh).
      plan_f_ = fftw_plan_many_dft_r2c(1, &nx, nz, buf_, nullptr, 1, nx, sp, nullptr, 1, nh_, flags);
      plan_b_ = fftw_plan_many_dft_c2r(1, &nx, nz, sp, nullptr, 1, nh_, buf_, nullptr, 1, nx, flags);
      auto* re = reinterpret_cast<real*>(spec_);
      const fftw_r2r_kind dct2 = FFTW_REDFT10, dct3 = FFTW_REDFT01;
      plan_zf_ = fftw_plan_many_r2r(1, &nz, 2 * nh_, re, nullptr, 2 * nh_, 1, re, nullptr, 2 * nh_, 1,
                                    &dct2, flags);
      plan_zb_ = fftw_plan_many_r2r(1, &nz, 2 * nh_, re, nullptr, 2 * nh_, 1, re, nullptr, 2 * nh_, 1,
                                    &dct3, flags);
      if (!plan_zf_ || !plan_zb_) throw RunError("FFTW could not plan the cosine transforms in z");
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
  // Modes q = k nh + m; one system for all of them when only y couples the cells (mode 0's).
  uniform_ = c.cx == 0 && c.cz == 0 && c.c0 != 0;
  factorise(uniform_ ? 1 : static_cast<std::size_t>(nh_) * nz, [&](std::size_t q, bool& pin) {
    const int k = static_cast<int>(q / nh_), m = static_cast<int>(q % nh_);
    pin = (m == 0 && k == 0 && c.c0 == 0);  // singular mean mode
    return c.c0 + sx * eig(m, nx, g.dx) + sz * (walls_z_ ? eig_walls(k, nz, g.dz) : eig(k, nz, g.dz));
  });
}

template <class Lambda>
void SpectralSolver::factorise(std::size_t nm, Lambda lam_of) {
  // Rows a_j x_{j-1} + b_j x_j + c_j x_{j+1}; no flux through the wall faces, or at a
  // zero-value top the flux (0 - x_{ny-1}) / (dy_{ny-1} / 2).
  const int ny = g_.ny;
  const real sy = c_.cy;
  const real top = top_value_ ? 2 * sy * g_.dyfi(ny - 1) * g_.dyfi(ny - 1) : 0.0;
  a_.assign(ny, 0.0);
  std::vector<real> cu(ny, 0.0);
  for (int j = 0; j < ny; ++j) {
    if (j > 0) a_[j] = sy * g_.dyfi(j) * g_.dyci(j - 1);
    if (j < ny - 1) cu[j] = sy * g_.dyfi(j) * g_.dyci(j);
  }
  inv_.resize(nm * ny);
  cp_.resize(nm * ny);
  for (std::size_t q = 0; q < nm; ++q) {
    bool pin = false;
    const real lam = lam_of(q, pin);
    pin = pin && !top_value_;  // the top's value fixes the mean
    real cprev = 0;
    for (int j = 0; j < ny; ++j) {
      real b = lam - a_[j] - cu[j] - (j == ny - 1 ? top : 0.0);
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

void SpectralSolver::plan_distributed() {
  const auto& d = *dec_;
  const int p = d.comm().size(), me = d.comm().rank();
  const int nx = g_.nx, ny = g_.ny, nzl = g_.nz, nzg = g_.nz_global, nh = nh_;
  // x modes in blocks over the ranks, the first nh % p one more (a rank may have none).
  mode0_.resize(p);
  modes_.resize(p);
  for (int r = 0; r < p; ++r) {
    modes_[r] = nh / p + (r < nh % p ? 1 : 0);
    mode0_[r] = r * (nh / p) + std::min(r, nh % p);
  }
  m0_ = mode0_[me];
  nm_ = modes_[me];
  // Forward: to rank r the block [j][local plane][modes of r]; from rank s the block
  // [j][planes of s][my modes]. Counts in doubles (two per complex value).
  fwd_count_.resize(p);
  fwd_off_.resize(p);
  bwd_count_.resize(p);
  bwd_off_.resize(p);
  int so = 0, ro = 0;
  for (int r = 0; r < p; ++r) {
    fwd_count_[r] = 2 * ny * nzl * modes_[r];
    fwd_off_[r] = so;
    so += fwd_count_[r];
    bwd_count_[r] = 2 * ny * d.nz_of(r) * nm_;
    bwd_off_[r] = ro;
    ro += bwd_count_[r];
  }
  send_.resize(std::max(so, ro));
  recv_.resize(std::max(so, ro));
  const std::size_t nreal = static_cast<std::size_t>(nx) * ny * nzl;
  const std::size_t ncplx = static_cast<std::size_t>(nh) * ny * nzl;
  const std::size_t ntr = static_cast<std::size_t>(std::max(nm_, 1)) * ny * nzg;
  buf_ = static_cast<real*>(fftw_malloc(sizeof(real) * nreal));
  spec_ = static_cast<std::complex<real>*>(fftw_malloc(sizeof(fftw_complex) * ncplx));
  tr_ = static_cast<std::complex<real>*>(fftw_malloc(sizeof(fftw_complex) * ntr));
  if (!buf_ || !spec_ || !tr_) throw RunError("cannot allocate the FFT buffers");
  auto* sp = reinterpret_cast<fftw_complex*>(spec_);
  auto* tp = reinterpret_cast<fftw_complex*>(tr_);
  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    const unsigned flags = FFTW_ESTIMATE | FFTW_UNALIGNED;
    // x: the nzl rows of one j plane, executed plane by plane.
    plan_f_ = fftw_plan_many_dft_r2c(1, &nx, nzl, buf_, nullptr, 1, nx, sp, nullptr, 1, nh, flags);
    plan_b_ = fftw_plan_many_dft_c2r(1, &nx, nzl, sp, nullptr, 1, nh, buf_, nullptr, 1, nx, flags);
    if (nm_ > 0) {
      if (g_.periodic_y) {  // y and z together over the whole [j][mode][k] block
        const int n[2] = {ny, nzg}, embed[2] = {ny, nm_ * nzg};
        plan_zf_ = fftw_plan_many_dft(2, n, nm_, tp, embed, 1, nzg, tp, embed, 1, nzg,
                                      FFTW_FORWARD, flags);
        plan_zb_ = fftw_plan_many_dft(2, n, nm_, tp, embed, 1, nzg, tp, embed, 1, nzg,
                                      FFTW_BACKWARD, flags);
      } else {  // z: the modes of one j plane, executed plane by plane
        plan_zf_ = fftw_plan_many_dft(1, &nzg, nm_, tp, nullptr, 1, nzg, tp, nullptr, 1, nzg,
                                      FFTW_FORWARD, flags);
        plan_zb_ = fftw_plan_many_dft(1, &nzg, nm_, tp, nullptr, 1, nzg, tp, nullptr, 1, nzg,
                                      FFTW_BACKWARD, flags);
      }
    }
  }
  if (!plan_f_ || !plan_b_ || (nm_ > 0 && (!plan_zf_ || !plan_zb_)))
    throw RunError("FFTW could not plan the Poisson transforms");

  const real sx = c_.cx, sy = c_.cy, sz = c_.cz, c0 = c_.c0;
  const std::size_t nq = static_cast<std::size_t>(nm_) * nzg;  // modes q = local m * nzg + k
  if (g_.periodic_y) {
    inv_eig_.resize(nq * ny);
    for (int j = 0; j < ny; ++j)
      for (std::size_t q = 0; q < nq; ++q) {
        const int m = m0_ + static_cast<int>(q / nzg), k = static_cast<int>(q % nzg);
        const real e = c0 + sx * eig(m, nx, g_.dx) + sy * eig(j, ny, g_.dyf(0)) +
                       sz * eig(k, nzg, g_.dz);
        const bool mean = (m == 0 && j == 0 && k == 0);
        inv_eig_[j * nq + q] = (mean && c0 == 0) ? 0.0 : 1.0 / e;
      }
    return;
  }
  uniform_ = sx == 0 && sz == 0 && c0 != 0;
  factorise(uniform_ ? 1 : nq, [&](std::size_t q, bool& pin) {
    const int m = m0_ + static_cast<int>(q / nzg), k = static_cast<int>(q % nzg);
    pin = (m == 0 && k == 0 && c0 == 0);
    return c0 + sx * eig(m, nx, g_.dx) + sz * eig(k, nzg, g_.dz);
  });
}

SpectralSolver::~SpectralSolver() {
  std::lock_guard<std::mutex> lock(planner_mutex());
  if (plan_f_) fftw_destroy_plan(static_cast<fftw_plan>(plan_f_));
  if (plan_b_) fftw_destroy_plan(static_cast<fftw_plan>(plan_b_));
  if (plan_zf_) fftw_destroy_plan(static_cast<fftw_plan>(plan_zf_));
  if (plan_zb_) fftw_destroy_plan(static_cast<fftw_plan>(plan_zb_));
  fftw_free(buf_);
  fftw_free(spec_);
  fftw_free(tr_);
}

void SpectralSolver::set_xz_heat(real tx, real tz) {
  if (!(tx >= 0) || !(tz >= 0))
    throw RunError("spectral solver: the x-z heat times must be >= 0");
  const bool slab = distributed();
  const int nzg = slab ? g_.nz_global : g_.nz;
  if (walls_xz_) {  // cosine modes q = k nx + m
    xz_factor_.resize(static_cast<std::size_t>(g_.nx) * nzg);
    for (std::size_t q = 0; q < xz_factor_.size(); ++q)
      xz_factor_[q] = std::exp(tx * eig_walls(static_cast<int>(q % g_.nx), g_.nx, g_.dx) +
                               tz * eig_walls(static_cast<int>(q / g_.nx), nzg, g_.dz));
    return;
  }
  const std::size_t nq = static_cast<std::size_t>(slab ? nm_ : nh_) * nzg;
  xz_factor_.resize(nq);
  for (std::size_t q = 0; q < nq; ++q) {
    // The modes' order: serial q = k nh + m, decomposed q = local m * nzg + k.
    const int m = slab ? m0_ + static_cast<int>(q / nzg) : static_cast<int>(q % nh_);
    const int k = slab ? static_cast<int>(q % nzg) : static_cast<int>(q / nh_);
    xz_factor_[q] = std::exp(tx * eig(m, g_.nx, g_.dx) +
                             tz * (walls_z_ ? eig_walls(k, nzg, g_.dz) : eig(k, nzg, g_.dz)));
  }
}

template <class T>
void SpectralSolver::scale_plane(T* d, std::size_t nm, real norm) const {
  if (xz_factor_.empty()) {
    if (norm != 1)
      for (std::size_t q = 0; q < nm; ++q) d[q] *= norm;
    return;
  }
  for (std::size_t q = 0; q < nm; ++q) d[q] *= norm * xz_factor_[q];
}

void SpectralSolver::solve(field::Field& f, int repeats) {
  if (repeats < 1 || (repeats > 1 && c_.c0 == 0))
    throw RunError("spectral solver: repeated solves need c0 != 0 and repeats >= 1");
  if (distributed()) {
    solve_distributed(f, repeats);
    return;
  }
  if (walls_xz_) {
    solve_walls_xz(f, repeats);
    return;
  }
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
    for (std::size_t q = 0; q < n; ++q) {  // q = (k ny + j) nh + m
      real m = norm;
      for (int r = 0; r < repeats; ++r) m *= inv_eig_[q];
      if (!xz_factor_.empty()) m *= xz_factor_[(q / (static_cast<std::size_t>(nh) * ny)) * nh + q % nh];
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
  const real norm = 1.0 / (static_cast<real>(nx) * nz * (walls_z_ ? 2 : 1));
  auto zf = static_cast<fftw_plan>(plan_zf_), zb = static_cast<fftw_plan>(plan_zb_);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    for (int k = 0; k < nz; ++k) std::copy_n(&f(0, j, k), nx, b + static_cast<std::size_t>(k) * nx);
    fftw_execute_dft_r2c(pf, b, sp + j * nm);
    if (walls_z_) {
      real* re = reinterpret_cast<real*>(spec_ + j * nm);
      fftw_execute_r2r(zf, re, re);
    }
    scale_plane(spec_ + j * nm, nm, 1);
  }
  if (c_.c0 == 0 && !top_value_) spec_[0] = 0;  // pinned row of the mean mode
  thomas(spec_, nm, repeats);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    if (walls_z_) {
      real* re = reinterpret_cast<real*>(spec_ + j * nm);
      fftw_execute_r2r(zb, re, re);
    }
    fftw_execute_dft_c2r(pb, sp + j * nm, b);
    for (int k = 0; k < nz; ++k) {
      real* out = &f(0, j, k);
      const real* in = b + static_cast<std::size_t>(k) * nx;
      for (int i = 0; i < nx; ++i) out[i] = in[i] * norm;
    }
  }
}

void SpectralSolver::solve_walls_xz(field::Field& f, int repeats) {
  const int nx = g_.nx, ny = g_.ny, nz = g_.nz;
  const auto pf = static_cast<fftw_plan>(plan_f_);
  const auto pb = static_cast<fftw_plan>(plan_b_);
  const std::size_t plane = static_cast<std::size_t>(nx) * nz;
  // REDFT10 then REDFT01 multiply by 2n in each direction.
  const real norm = 1.0 / (4.0 * nx * nz);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    for (int k = 0; k < nz; ++k) std::copy_n(&f(0, j, k), nx, b + static_cast<std::size_t>(k) * nx);
    fftw_execute_r2r(pf, b, b);
    scale_plane(b, plane, norm);
  }
  if (c_.c0 == 0 && !top_value_) buf_[0] = 0;  // pinned row of the mean mode
  thomas(buf_, plane, repeats);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    fftw_execute_r2r(pb, b, b);
    for (int k = 0; k < nz; ++k) std::copy_n(b + static_cast<std::size_t>(k) * nx, nx, &f(0, j, k));
  }
}

template <class T>
void SpectralSolver::thomas(T* d0, std::size_t nm, int repeats) const {
  if (uniform_) thomas_kernel<true>(d0, nm, repeats);
  else thomas_kernel<false>(d0, nm, repeats);
}

template <bool Uniform, class T>
void SpectralSolver::thomas_kernel(T* d0, std::size_t nm, int repeats) const {
  // Thomas algorithm across all modes at once (inner loop contiguous in the mode index); a
  // uniform system has one factor per row j for every mode.
  const int ny = g_.ny;
  const std::size_t stride = Uniform ? 1 : nm;
  constexpr std::size_t chunk = 64;
  const std::size_t nchunks = (nm + chunk - 1) / chunk;
#pragma omp parallel for schedule(static)
  for (std::size_t ch = 0; ch < nchunks; ++ch) {
    const std::size_t q0 = ch * chunk, q1 = std::min(nm, q0 + chunk);
    for (int r = 0; r < repeats; ++r) {
      for (std::size_t q = q0; q < q1; ++q) d0[q] *= inv_[Uniform ? 0 : q];
      for (int j = 1; j < ny; ++j) {
        const real a = a_[j];
        T* d = d0 + j * nm;
        const T* dm = d - nm;
        const real* iv = inv_.data() + j * stride;
        for (std::size_t q = q0; q < q1; ++q) d[q] = (d[q] - a * dm[q]) * iv[Uniform ? 0 : q];
      }
      for (int j = ny - 2; j >= 0; --j) {
        T* d = d0 + j * nm;
        const T* dp = d + nm;
        const real* c = cp_.data() + j * stride;
        for (std::size_t q = q0; q < q1; ++q) d[q] -= c[Uniform ? 0 : q] * dp[q];
      }
    }
  }
}

void SpectralSolver::transpose_forward() {
  // spec_ [j][local plane][x mode] -> tr_ [j][my x mode][global plane]
  const auto& d = *dec_;
  const int p = d.comm().size(), ny = g_.ny, nzl = g_.nz, nzg = g_.nz_global, nh = nh_;
  auto* out = reinterpret_cast<std::complex<real>*>(send_.data());
  for (int r = 0; r < p; ++r) {
    std::complex<real>* o = out + fwd_off_[r] / 2;
    const int m0 = mode0_[r], nm = modes_[r];
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nzl; ++k)
        std::copy_n(spec_ + (static_cast<std::size_t>(j) * nzl + k) * nh + m0, nm,
                    o + (static_cast<std::size_t>(j) * nzl + k) * nm);
  }
  d.comm().alltoallv(send_.data(), fwd_count_, fwd_off_, recv_.data(), bwd_count_, bwd_off_);
  const auto* in = reinterpret_cast<const std::complex<real>*>(recv_.data());
  for (int s = 0; s < p; ++s) {
    const std::complex<real>* b = in + bwd_off_[s] / 2;
    const int k0 = d.k0_of(s), nzs = d.nz_of(s), nm = nm_;
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nzs; ++k)
        for (int m = 0; m < nm; ++m)
          tr_[(static_cast<std::size_t>(j) * nm + m) * nzg + k0 + k] =
              b[(static_cast<std::size_t>(j) * nzs + k) * nm + m];
  }
}

void SpectralSolver::transpose_backward() {
  // tr_ [j][my x mode][global plane] -> spec_ [j][local plane][x mode]
  const auto& d = *dec_;
  const int p = d.comm().size(), ny = g_.ny, nzl = g_.nz, nzg = g_.nz_global, nh = nh_;
  auto* out = reinterpret_cast<std::complex<real>*>(send_.data());
  for (int s = 0; s < p; ++s) {
    std::complex<real>* b = out + bwd_off_[s] / 2;
    const int k0 = d.k0_of(s), nzs = d.nz_of(s), nm = nm_;
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nzs; ++k)
        for (int m = 0; m < nm; ++m)
          b[(static_cast<std::size_t>(j) * nzs + k) * nm + m] =
              tr_[(static_cast<std::size_t>(j) * nm + m) * nzg + k0 + k];
  }
  d.comm().alltoallv(send_.data(), bwd_count_, bwd_off_, recv_.data(), fwd_count_, fwd_off_);
  const auto* in = reinterpret_cast<const std::complex<real>*>(recv_.data());
  for (int r = 0; r < p; ++r) {
    const std::complex<real>* o = in + fwd_off_[r] / 2;
    const int m0 = mode0_[r], nm = modes_[r];
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nzl; ++k)
        std::copy_n(o + (static_cast<std::size_t>(j) * nzl + k) * nm, nm,
                    spec_ + (static_cast<std::size_t>(j) * nzl + k) * nh + m0);
  }
}

void SpectralSolver::solve_distributed(field::Field& f, int repeats) {
  const int nx = g_.nx, ny = g_.ny, nzl = g_.nz, nzg = g_.nz_global, nh = nh_;
  auto pf = static_cast<fftw_plan>(plan_f_);
  auto pb = static_cast<fftw_plan>(plan_b_);
  auto* sp = reinterpret_cast<fftw_complex*>(spec_);
  auto* tp = reinterpret_cast<fftw_complex*>(tr_);
  const std::size_t plane = static_cast<std::size_t>(nx) * nzl;   // real values of a j plane
  const std::size_t cplane = static_cast<std::size_t>(nh) * nzl;  // x modes of a j plane
  const std::size_t nq = static_cast<std::size_t>(nm_) * nzg;     // my modes of a j plane
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    for (int k = 0; k < nzl; ++k) std::copy_n(&f(0, j, k), nx, b + static_cast<std::size_t>(k) * nx);
    fftw_execute_dft_r2c(pf, b, sp + j * cplane);
  }
  transpose_forward();
  if (nm_ > 0) {
    auto zf = static_cast<fftw_plan>(plan_zf_);
    auto zb = static_cast<fftw_plan>(plan_zb_);
    if (g_.periodic_y) {
      const real norm = 1.0 / (static_cast<real>(nx) * ny * nzg);
      fftw_execute_dft(zf, tp, tp);
      const std::size_t n = inv_eig_.size();
#pragma omp parallel for schedule(static)
      for (std::size_t q = 0; q < n; ++q) {  // q = j nq + mode
        real m = norm;
        for (int r = 0; r < repeats; ++r) m *= inv_eig_[q];
        if (!xz_factor_.empty()) m *= xz_factor_[q % nq];
        tr_[q] *= m;
      }
      fftw_execute_dft(zb, tp, tp);
    } else {
#pragma omp parallel for schedule(static)
      for (int j = 0; j < ny; ++j) {
        fftw_execute_dft(zf, tp + j * nq, tp + j * nq);
        scale_plane(tr_ + j * nq, nq, 1);
      }
      if (c_.c0 == 0 && !top_value_ && m0_ == 0) tr_[0] = 0;  // pinned row of the mean mode
      thomas(tr_, nq, repeats);
#pragma omp parallel for schedule(static)
      for (int j = 0; j < ny; ++j) fftw_execute_dft(zb, tp + j * nq, tp + j * nq);
    }
  }
  transpose_backward();
  const real norm = g_.periodic_y ? 1.0 : 1.0 / (static_cast<real>(nx) * nzg);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    real* b = buf_ + j * plane;
    fftw_execute_dft_c2r(pb, sp + j * cplane, b);
    for (int k = 0; k < nzl; ++k) {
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
      const bool at_value = top_value_ && j == ny - 1;
      for (int i = 0; i < nx; ++i) {
        const real xc = x(i, j, k);
        const real lx = (x(i + 1, j, k) - 2 * xc + x(i - 1, j, k)) * dxi2;
        const real lz = (x(i, j, k + 1) - 2 * xc + x(i, j, k - 1)) * dzi2;
        const real north = at_value ? -xc * 2 * dyfi : (x(i, j + 1, k) - xc) * fn;
        const real ly = (north - (xc - x(i, j - 1, k)) * fs) * dyfi;
        out(i, j, k) = c_.c0 * xc + c_.cx * lx + c_.cy * ly + c_.cz * lz;
      }
    }
}

}  // namespace sandflow::fluid
