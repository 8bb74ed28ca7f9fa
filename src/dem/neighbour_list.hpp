#pragma once
// Cell-list binning and a Verlet half list with skin (compressed rows): row i holds every j > i
// within r_i + r_j + skin (minimum image across periodic boundaries), fixed-fixed pairs left
// out. Rows are built in parallel, each in a fixed order, so the list does not depend on threads.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "dem/domain.hpp"
#include "dem/particles.hpp"

namespace sandflow::dem {

/// Uniform cells at least `cutoff` wide covering the box; positions outside a non-periodic
/// direction are clamped into the end cells.
struct CellGrid {
  int n[3] = {1, 1, 1};
  real lo[3] = {0, 0, 0}, inv_size[3] = {0, 0, 0};
  void setup(const Domain& d, real cutoff);
  int axis_index(int a, real x) const {
    int c = static_cast<int>((x - lo[a]) * inv_size[a]);
    return c < 0 ? 0 : (c >= n[a] ? n[a] - 1 : c);
  }
  std::uint32_t cell(real x, real y, real z) const {
    return static_cast<std::uint32_t>(
        (axis_index(0, x) * n[1] + axis_index(1, y)) * n[2] + axis_index(2, z));
  }
  std::size_t count() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
};

class NeighbourList {
 public:
  /// Builds the list from positions x, y, z (the reference positions of this build).
  void build(const Particles& p, const real* x, const real* y, const real* z, const Domain& d,
             real skin, int threads);
  std::size_t rows() const { return start.empty() ? 0 : start.size() - 1; }
  std::size_t slots() const { return nbr.size(); }
  const CellGrid& grid() const { return grid_; }

  std::vector<std::uint32_t> start;  // row i: slots start[i] .. start[i+1]-1
  std::vector<std::uint32_t> nbr;    // the second grain of each slot

 private:
  CellGrid grid_;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
};

/// The order that sorts grains by cell (stable), for memory locality.
std::vector<std::uint32_t> cell_order(const Particles& p, const CellGrid& g);

}  // namespace sandflow::dem
