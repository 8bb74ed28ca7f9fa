#pragma once
// Cell-list binning and a full Verlet list with skin, laid out for the vector kernel. Rows are
// built in parallel, each in a fixed order, so the list does not depend on threads.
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

/// Full Verlet list in sliced-ELL layout, the vector kernel's: the rows of `lanes` consecutive
/// grains form a group whose slots are interleaved, slot(i, m) = group start + m lanes + i %
/// lanes, so that one vector load brings the m-th neighbour of every grain of the group. Row i
/// holds every j != i within r_i + r_j + skin (minimum image across periodic boundaries),
/// nearest surface first; rows of fixed grains are empty (they need no force), so a mobile-mobile pair is
/// listed twice and a mobile-fixed pair once. Padding slots (m >= length(i)) hold i itself.
class NeighbourList {
 public:
  /// Builds the rows of grains 0 .. rows - 1 (kind: theirs) over the grains 0 .. n - 1 (radius
  /// r, positions x, y, z: the reference positions of this build); grains past `rows` (ghosts of
  /// other ranks' grains, dem/decomposition.hpp) appear only as neighbours.
  void build(std::size_t rows, std::size_t n, const std::uint8_t* kind, const real* r,
             const real* x, const real* y, const real* z, const Domain& d, real skin,
             std::size_t lanes, int threads);
  std::size_t rows() const { return rows_; }
  std::size_t lanes() const { return lanes_; }
  std::size_t groups() const { return group_length.size(); }
  /// Slots, padding included.
  std::size_t slots() const { return nbr.size(); }
  /// Listed (i, j) entries, padding excluded.
  std::size_t entries() const { return entries_; }
  std::size_t slot(std::size_t i, std::size_t m) const {
    return group_start[i / lanes_] + m * lanes_ + i % lanes_;
  }
  const CellGrid& grid() const { return grid_; }

  std::vector<std::uint32_t> length;        // per row: its neighbours (0 past the last row)
  std::vector<std::uint32_t> group_length;  // per group: its longest row
  std::vector<std::uint32_t> group_start;   // per group: its first slot
  std::vector<std::uint32_t> nbr;           // per slot: the second grain

 private:
  CellGrid grid_;
  std::size_t rows_ = 0, lanes_ = 1, entries_ = 0;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
};

/// The order that sorts grains by cell (stable), for memory locality.
std::vector<std::uint32_t> cell_order(const Particles& p, const CellGrid& g);

}  // namespace sandflow::dem
