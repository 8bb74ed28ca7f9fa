#pragma once
// Volume-weighted mean of a cell field over the interior of a stretched grid (cell volume
// dx dyf dz; dx dz is common to all cells).
#include "field/field.hpp"
#include "grid/grid.hpp"

namespace sandflow::test {

inline real volume_mean(const field::Field& f, const grid::Grid& g) {
  real s = 0, vol = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        s += f(i, j, k) * g.dyf(j);
        vol += g.dyf(j);
      }
  return s / vol;
}

}  // namespace sandflow::test
