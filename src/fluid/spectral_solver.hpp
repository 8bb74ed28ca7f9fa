#pragma once
// Direct solver for (c0 + cx Dxx + cy Dyy + cz Dzz) x = f on cell centres, Dxx etc. the
// second-order discrete operators of the staggered grid: periodic in x and z, zero normal flux at
// the y walls (or periodic in y). FFTs in x and z diagonalise the operator; what remains is one
// tridiagonal system in y per wavenumber pair, factorised once (the approach of CaNS). Exact to
// round-off. The pressure Poisson equation is c0 = 0, c = 1; an implicit diffusion step
// (I - dt D Laplacian) is c0 = 1, c = -dt D (direction-wise D allowed), which is what the
// particle-to-fluid averaging needs. The variable-coefficient operator c0 - div(a grad)
// (implicit drag) is fluid::VariablePoisson (fluid/variable_poisson.hpp), which uses solve() as
// its preconditioner.
//
// Decomposed (slabs in z, more than one rank): r2c FFTs in x on each rank's planes, a transpose
// (MPI all-to-all) to slabs of x modes holding every z plane, c2c FFTs in z (and y when
// periodic), the tridiagonal solves, and back the same way. The serial FFTW plans around one
// all-to-all each way, rather than FFTW's MPI interface (libfftw3-mpi): the transposes go
// through the one communicator (counted in its communication time, the same code on every
// backend), and the y solves need the x and z modes of a rank to be whole columns in y, which
// the FFTW MPI layouts of a 3-D array do not give without a second transpose. One rank keeps
// the serial 2-D plans, bit for bit as before. Distributed results equal the serial ones to
// round-off (a different order of the same butterflies).
//
// FFTW plans are made once with FFTW_ESTIMATE: the plan, and hence the round-off, is then the
// same in every process, which keeps restarts bit for bit (FFTW_MEASURE may choose differently).
#include <complex>
#include <vector>

#include "field/decomposition.hpp"
#include "field/field.hpp"
#include "grid/grid.hpp"

namespace sandflow::fluid {

struct HelmholtzCoeffs {
  real c0 = 0, cx = 1, cy = 1, cz = 1;
};

/// The x and z boundaries: periodic, zero normal flux through walls at both ends of both
/// directions (a closed box; cosine transforms, DCT-II forward and DCT-III back, diagonalise the
/// cell-centred Neumann operator), or periodic in x with walls in z (a duct along x: real FFTs
/// in x, then cosine transforms in z of their real and imaginary parts). Walls: one rank and
/// walls in y for now.
enum class XZBoundary { periodic, walls, walls_z };

/// The top face yf(ny) (walls in y): zero normal flux like the bottom, or a zero value there
/// (the fixed pressure of an outflow; the cell-centred closure (0 - x_{ny-1}) / (dy/2) for the
/// flux through it). With a zero value the operator is regular: no mean mode to fix.
enum class TopBoundary { zero_flux, zero_value };

class SpectralSolver {
 public:
  /// `g` is this rank's slab of `decomposition` (the whole grid when it is null or one rank).
  SpectralSolver(const grid::Grid& g, HelmholtzCoeffs c,
                 field::DecompositionPtr decomposition = nullptr,
                 XZBoundary xz = XZBoundary::periodic, TopBoundary top = TopBoundary::zero_flux);
  ~SpectralSolver();
  SpectralSolver(const SpectralSolver&) = delete;
  SpectralSolver& operator=(const SpectralSolver&) = delete;

  /// Interior of `f`: right-hand side in, solution out (ghosts untouched). For c0 = 0 and a
  /// zero-flux top the singular mean mode is fixed by x = 0 in the first cell row of the mean
  /// profile; the right-hand side must then have zero volume integral (it does for a
  /// divergence).
  /// `repeats` > 1 applies the inverse that many times between one pair of FFTs (the implicit
  /// diffusion steps of the averaging: the modes are independent, so this is n solves in one).
  void solve(field::Field& f, int repeats = 1);
  /// out = operator applied to x (x's ghosts filled: zero-gradient or periodic in y; with walls
  /// in x and z, or in z for the duct, zero-gradient there too; a zero-value top reads no ghost).
  void apply(const field::Field& x, field::Field& out) const;
  /// From now on solve() also multiplies each x-z mode, between the FFTs, by
  /// exp(tx lam_x + tz lam_z), lam the second difference's eigenvalue (<= 0): the exact heat
  /// semigroup of the discrete x-z Laplacian over diffusivity x time tx, tz >= 0 (the averaging's
  /// Gaussian in x and z; apply() does not include it). It conserves the mean (lam = 0) and is
  /// symmetric, like the solves.
  void set_xz_heat(real tx, real tz);

 private:
  const grid::Grid& g_;
  HelmholtzCoeffs c_;
  bool walls_xz_ = false;  // XZBoundary::walls: real cosine spectra, buf_ transformed in place
  bool top_value_ = false;  // TopBoundary::zero_value
  bool walls_z_ = false;    // XZBoundary::walls_z: the periodic path's spectra, cosine in z
  int nh_;                // nx/2 + 1 complex modes in x
  real* buf_ = nullptr;   // real values, walls: [j][k][i]; periodic: [k][j][i]
  std::complex<real>* spec_ = nullptr;
  void* plan_f_ = nullptr;
  void* plan_b_ = nullptr;
  // Walls: Thomas factors per (j, mode): inverse pivots and modified upper diagonal.
  std::vector<real> a_, inv_, cp_;
  // Periodic: inverse eigenvalues per mode.
  std::vector<real> inv_eig_;
  // set_xz_heat's factor per x-z mode, in the order of the y solves' modes (empty: none).
  std::vector<real> xz_factor_;
  // The y systems are the same for every mode (cx = cz = 0, c0 != 0): factors per j only.
  bool uniform_ = false;

  // Decomposed: this rank's x modes m0_ .. m0_ + nm_ - 1 of every rank's split, the spectrum
  // after the transpose [j][local mode][z mode], the all-to-all buffers and their layouts.
  field::DecompositionPtr dec_;
  std::vector<int> mode0_, modes_;
  int m0_ = 0, nm_ = 0;
  std::complex<real>* tr_ = nullptr;
  std::vector<real> send_, recv_;
  std::vector<int> fwd_count_, fwd_off_, bwd_count_, bwd_off_;
  void* plan_zf_ = nullptr;
  void* plan_zb_ = nullptr;

  bool distributed() const { return dec_ && dec_->distributed(); }
  void plan_distributed();
  void solve_distributed(field::Field& f, int repeats);
  void transpose_forward();
  void transpose_backward();
  /// Factors of the y tridiagonal systems for nm modes of eigenvalue lam(q) (x and z parts).
  template <class Lambda>
  void factorise(std::size_t nm, Lambda lam);
  /// Thomas solves of the nm mode columns in d ([j][mode]), `repeats` times.
  template <class T>
  void thomas(T* d, std::size_t nm, int repeats) const;
  template <bool Uniform, class T>
  void thomas_kernel(T* d, std::size_t nm, int repeats) const;
  /// One j plane's nm modes times the x-z factor and `norm`.
  template <class T>
  void scale_plane(T* d, std::size_t nm, real norm) const;
  void solve_walls_xz(field::Field& f, int repeats);
};

}  // namespace sandflow::fluid
