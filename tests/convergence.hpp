#pragma once
// Observed order of convergence between successive grid halvings, checked against a band.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/types.hpp"

namespace sandflow::test {

/// errs[r] is the error on grid r, each grid twice as fine as the one before; every observed
/// order log2(errs[r-1] / errs[r]) must lie in [lo, hi].
inline void expect_order(const std::vector<real>& errs, real lo, real hi) {
  for (std::size_t r = 1; r < errs.size(); ++r) {
    const real order = std::log2(errs[r - 1] / errs[r]);
    EXPECT_GE(order, lo) << "errors " << errs[r - 1] << " -> " << errs[r];
    EXPECT_LE(order, hi) << "errors " << errs[r - 1] << " -> " << errs[r];
  }
}

}  // namespace sandflow::test
