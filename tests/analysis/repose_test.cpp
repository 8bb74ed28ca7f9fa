// The repose-angle measurement on synthetic heaps of known slope.
#include "analysis/repose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace sandflow;
using namespace sandflow::analysis;

namespace {
constexpr real d = 0.5e-3;

// Grains (overlaps allowed: the analysis only reads positions) filling the region under the
// surface y = h(x) densely, their tops at most the surface; a flat fixed floor beneath.
template <class H>
dem::Particles heap(real length, real width, H h, std::uint64_t seed) {
  dem::Particles p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> ux(0, length), uz(0, width), u01(0, 1);
  std::int64_t id = 0;
  for (real x = 0.5 * d; x < length; x += d)
    for (real z = 0.5 * d; z < width; z += d)
      p.add(id++, dem::Kind::fixed, 0, 0.5 * d, 2500, {x, 0.5 * d, z});
  for (int k = 0; k < 200000; ++k) {
    const real x = ux(rng), z = uz(rng);
    const real top = h(x);
    if (top < 2 * d) continue;
    const real y = d + (top - 1.5 * d) * u01(rng);  // centre + radius <= surface
    p.add(id++, dem::Kind::mobile, 0, 0.5 * d, 2500, {x, y, z});
  }
  return p;
}
}  // namespace

TEST(Repose, WedgeOfThirtyDegreesAgainstAWall) {
  // A heap against the left wall falling at 30 degrees to the floor. Tolerance 1 degree: the
  // tops of 200,000 random grains approach the plane to a fraction of d_p in every cell, and an
  // offset common to all bins does not change a slope.
  const real t = std::tan(30 * pi / 180);
  auto p = heap(80e-3, 4e-3, [t](real x) { return std::max(d, 16e-3 - t * x); }, 3);
  const auto r = repose_angle(p, ReposeParams{});
  EXPECT_NEAR(r.falling_deg, 30.0, 1.0);
  EXPECT_NEAR(r.steepest_deg, 30.0, 1.0);
  EXPECT_LT(r.rising_deg, 5.0);  // the flat floor beyond the toe
  EXPECT_NEAR(r.diameter, d, 1e-15);
}

TEST(Repose, CentralHeapReportsBothFlanks) {
  // A central heap, 25 degrees on the left flank and 20 on the right (1 degree, as above).
  const real a = std::tan(25 * pi / 180), b = std::tan(20 * pi / 180);
  auto p = heap(80e-3, 4e-3, [a, b](real x) {
    return std::max(d, std::min(8e-3 + a * (x - 40e-3), 8e-3 - b * (x - 40e-3)));
  }, 5);
  const auto r = repose_angle(p, ReposeParams{});
  EXPECT_NEAR(r.rising_deg, 25.0, 1.0);
  EXPECT_NEAR(r.falling_deg, 20.0, 1.0);
  EXPECT_LT(r.rising_x, 40e-3);
  EXPECT_GT(r.falling_x, 40e-3);
}

TEST(Repose, ProfileAveragesStripsAndUsesTheFloorForEmptyOnes) {
  dem::Particles p;
  // One grain in one of two strips of the only bin: the profile is the mean of its top and
  // the floor (exact arithmetic).
  p.add(0, dem::Kind::mobile, 0, 0.5 * d, 2500, {0.5 * d, 3 * d, 0.5 * d});
  const auto s = surface_profile(p, 0, d, 0, 2 * d, d, d, 1 * d);
  ASSERT_EQ(s.h.size(), 1u);
  EXPECT_DOUBLE_EQ(s.h[0], 0.5 * (3.5 * d + 1 * d));
}
