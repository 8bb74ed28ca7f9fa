// Solid fraction by point sampling against lattices of known packing fraction.
#include "analysis/solid_fraction.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sandflow;

TEST(SolidFraction, SimpleCubicAndFccLattices) {
  constexpr real d = 1e-3;
  // Simple cubic lattice of touching spheres: pi/6 = 0.5236. Tolerance 0.005: 48^3 samples
  // resolve each sphere with ~ 4,000 points in the 4-grain-wide box, a relative error below 1 %.
  {
    dem::Particles p;
    std::int64_t id = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
          p.add(id++, dem::Kind::mobile, 0, 0.5 * d, 1, {(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d});
    Box b{{0, 0, 0}, {4 * d, 4 * d, 4 * d}, {true, false, true}};
    EXPECT_NEAR(analysis::solid_fraction(p, b, b), pi / 6, 0.005);
  }
  // FCC (conventional cubic cell a = sqrt(2) d, 4 grains per cell): pi / (3 sqrt 2) = 0.7405,
  // measured in an inner box so that the periodic images in x and z are exercised.
  {
    const real a = std::sqrt(2.0) * d;
    dem::Particles p;
    std::int64_t id = 0;
    const real basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 4; ++k)
          for (const auto& s : basis)
            p.add(id++, dem::Kind::mobile, 0, 0.5 * d, 1,
                  {(i + s[0]) * a, (j + s[1]) * a, (k + s[2]) * a});
    Box dom{{0, 0, 0}, {4 * a, 6 * a, 4 * a}, {true, false, true}};
    Box probe{{0, 2 * a, 0}, {4 * a, 4 * a, 4 * a}, {true, false, true}};
    EXPECT_NEAR(analysis::solid_fraction(p, probe, dom), pi / (3 * std::sqrt(2.0)), 0.005);
  }
}
