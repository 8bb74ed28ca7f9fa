#pragma once
// Grain -> grid averaging by diffusion (Sun & Xiao 2015; DESIGN.md section 2), in three linear
// steps whose composition A carries a per-grain quantity to the staggered faces:
//   D  deposit: each grain's value into the cell of its centre, divided by the cell volume;
//   S  smooth: the diffusion equation in pseudo-time to T = 1 with direction-wise diffusivities
//      D_dir = b_dir^2 / 4, i.e. a kernel exp(-r^2 / b^2) of bandwidth b (b_h in x and z, b_v in
//      y): exactly in x and z (periodic; the discrete Laplacian's semigroup, mode by mode after
//      the FFT), by n backward-Euler steps in y (zero flux through the walls);
//   P  cells -> faces, conserving the integral exactly (x, z faces: the mean of the two cells;
//      y faces: volume-weighted, the wall-adjacent half cells given to the interior face).
// Each step conserves the volume integral to round-off, so A does. The exact adjoint
// A^T = D^T S P^T (faces -> cells, smooth, each grain takes its cell's value) satisfies
//   sum_faces V_face q (A g) = sum_grains g (A^T q),
// the identity that lets the implicit-drag correction computed on the faces go back to the
// grains with Newton's third law holding to round-off. S is self-adjoint in the volume-weighted
// inner product (the spectral solver's operator is symmetric in it), so S^T = S.
//
// Determinism: the deposit sorts grain indices by cell (counting sort, stable by index) and sums
// each cell in that order, cells in parallel; the other steps are per-point or the direct
// spectral solver: the same bits on any thread count.
#include <cstdint>
#include <memory>
#include <vector>

#include "field/field.hpp"
#include "fluid/spectral_solver.hpp"
#include "grid/grid.hpp"

namespace sandflow::coupling {

/// Grain indices grouped by the cell holding the grain centre (x wrapped periodically, y
/// clamped to the first/last row). z: on a whole domain wrapped periodically (planes 0 .. nz-1);
/// on a slab of a decomposed run (g.nz < g.nz_global) the local plane floor(z / dz) - k0, which
/// for the grains a rank owns lies in -1 .. nz (a grain drifts less than a cell out of its slab
/// between the DEM's re-decompositions, and is not wrapped meanwhile): the halo planes count as
/// cells (RunError for a grain further out). Rebuilt whenever grains have moved.
class CellSort {
 public:
  /// Sorts the grains of the coordinate arrays (a decomposed run: those the rank owns).
  void build(const grid::Grid& g, const std::vector<real>& x, const std::vector<real>& y,
             const std::vector<real>& z);
  /// Grains of cell c = i + nx (j + ny (k - first_plane())): order()[offset(c)] ..
  /// order()[offset(c + 1) - 1].
  std::size_t offset(std::size_t c) const { return offsets_[c]; }
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<std::uint32_t>& cell() const { return cell_; }  // cell of each grain
  std::size_t grains() const { return cell_.size(); }
  /// The z planes the cells run over: first_plane() .. first_plane() + planes() - 1 (0 .. nz-1
  /// on a whole domain, -1 .. nz on a slab).
  int first_plane() const { return first_plane_; }
  int planes() const { return planes_; }

 private:
  std::vector<std::uint32_t> cell_, order_;
  std::vector<std::size_t> offsets_;
  int first_plane_ = 0, planes_ = 0;
};

/// D: c(cell) = sum of q over the cell's grains / cell volume (interior of c; ghosts untouched).
/// On a slab (c of a distributed decomposition) the grains of the halo planes are deposited
/// there and added into the neighbours' planes (Decomposition::accumulate_z): each cell is its
/// own rank's grains summed in index order, plus the lower, then the upper neighbour's share.
/// The halo planes keep what was sent away. Collective on a slab.
void deposit(const grid::Grid& g, const CellSort& s, const std::vector<real>& q, field::Field& c);
/// D^T: out[grain] = c(cell of grain). On a slab, grains of the halo planes read c's ghost planes,
/// which must hold the neighbours' values (fluid::fill_periodic_xz).
void gather(const grid::Grid& g, const CellSort& s, const field::Field& c, std::vector<real>& out);

struct SmoothingParams {
  real bandwidth_h = 0, bandwidth_v = 0;  // b in x, z and in y [m], > 0
  int n_steps = 4;  // backward-Euler steps in y: kernel shape error measured in docs/coupling.md
};

/// S: the diffusion to T = 1, exp(D_h T L_xz) exactly and n_steps solves of
/// (I - dtau D_v L_y) c' = c, dtau = 1/n (L the discrete Laplacians, which commute).
/// Keeps a reference to the grid (through its spectral solver): the grid must outlive it. On a
/// slab, `decomposition` is the one `g` belongs to (the distributed spectral solver; collective).
class Smoother {
 public:
  /// InputError on b <= 0 or n_steps < 1.
  Smoother(const grid::Grid& g, SmoothingParams p,
           field::DecompositionPtr decomposition = nullptr);
  void smooth(field::Field& c);  // in place, interior
  const SmoothingParams& params() const { return p_; }
  double seconds() const { return seconds_; }  // wall time spent in smooth() so far

 private:
  SmoothingParams p_;
  double seconds_ = 0;
  std::unique_ptr<fluid::SpectralSolver> solver_;
};

/// P: a cell-centred density to the faces of f.loc() (face_x, face_y or face_z; each face value
/// the mean of the cells either side of it, field/layout.hpp). Wall faces of face_y get 0.
/// Conserves sum V c = sum V_face f (face_volume). z faces: the cell above the last plane is the
/// periodic image on a whole domain, the ghost plane k = nz on a slab (c of a distributed
/// decomposition), which must then be filled (fluid::fill_periodic_xz).
void cells_to_faces(const grid::Grid& g, const field::Field& c, field::Field& f);
/// P^T (in the volume-weighted inner products): each cell the mean of its two faces of that
/// direction; at the walls the cell takes its interior face. z faces: the face below plane 0 is
/// the periodic image on a whole domain, the ghost plane k = -1 on a slab (filled by the caller).
void faces_to_cells(const grid::Grid& g, const field::Field& f, field::Field& c);
/// The control volume of face (i, j, k) of `loc` for the integrals above (0 on y walls).
real face_volume(const grid::Grid& g, field::Loc loc, int j);

/// The whole chains, on a cell-field scratch of the grid (which carries the decomposition on a
/// slab; the chains fill its ghosts where the next operator reads them). Collective on a slab:
/// D then S (eps_s, U_s on the cells): c = smoothed deposit of q.
void grains_to_cells(const grid::Grid& g, const CellSort& s, Smoother& sm,
                     const std::vector<real>& q, field::Field& c);
/// A = P S D: q to the faces of f.loc().
void grains_to_faces(const grid::Grid& g, const CellSort& s, Smoother& sm,
                     const std::vector<real>& q, field::Field& scratch, field::Field& f);
/// A^T = D^T S P^T: a face field back to the grains (on a slab, f's z ghost planes filled).
void faces_to_grains(const grid::Grid& g, const CellSort& s, Smoother& sm, const field::Field& f,
                     field::Field& scratch, std::vector<real>& out);

/// eps_f = 1 - min(eps_s, eps_max) on the interior (fill the ghosts before interpolating it).
void fluid_fraction(const field::Field& eps_s, real eps_max, field::Field& eps_f);

}  // namespace sandflow::coupling
