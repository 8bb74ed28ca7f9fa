// Random insertion: no overlaps (fixed grains and periodic seams included), the region is
// honoured, and an impossible request fails with a clear message.
#include "cases/insertion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cases/fixed_bed.hpp"

using namespace sandflow;
using namespace sandflow::cases;

namespace {
constexpr real d = 0.5e-3;
}

TEST(Insertion, NoOverlapsAndInsideRegion) {
  Box dom{{0, 0, 0}, {10e-3, 12e-3, 4e-3}, {true, false, true}};
  FixedBedParams fb;
  fb.layers = 1;
  fb.diameter = d;
  dem::Particles p;
  build_fixed_bed(p, fb, dom, 2500, 0);
  const std::size_t nfixed = p.size();
  InsertParams ip;
  ip.count = 1500;  // solid fraction 0.25 of the region below
  ip.lo = {0, 1e-3, 0};
  ip.hi = {10e-3, 1e-3 + 1500 * pi / 6 * d * d * d / (0.25 * 10e-3 * 4e-3), 4e-3};
  ip.size.d_min = ip.size.d_max = d;
  ip.min_gap = 0.05;
  insert_random(p, ip, dom, 2500, 1000);
  ASSERT_EQ(p.size(), nfixed + 1500);
  const real gap = 0.05 * d;
  for (std::size_t i = nfixed; i < p.size(); ++i) {
    EXPECT_EQ(p.kind[i], static_cast<std::uint8_t>(dem::Kind::mobile));
    EXPECT_EQ(p.id[i], 1000 + static_cast<std::int64_t>(i - nfixed));
    // Whole grains inside the region in y (walls); x and z span the periodic domain.
    EXPECT_GE(p.y[i] - p.radius[i], ip.lo.y);
    EXPECT_LE(p.y[i] + p.radius[i], ip.hi.y);
    EXPECT_GE(p.x[i], 0.0);
    EXPECT_LT(p.x[i], 10e-3);
    for (std::size_t j = 0; j < i; ++j) {
      real dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      dx -= dom.length(0) * std::round(dx / dom.length(0));
      dz -= dom.length(2) * std::round(dz / dom.length(2));
      // Exact check of the minimum gap (the insertion tests the same inequality).
      EXPECT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), p.radius[i] + p.radius[j] + gap)
          << i << " " << j;
    }
  }
}

TEST(Insertion, PolydisperseDiametersSpanTheRange) {
  Box dom{{0, 0, 0}, {8e-3, 8e-3, 8e-3}, {false, false, false}};
  InsertParams ip;
  ip.count = 800;
  ip.lo = dom.lo;
  ip.hi = dom.hi;
  ip.size.kind = SizeDistribution::Kind::uniform;
  ip.size.d_min = 0.4e-3;
  ip.size.d_max = 0.6e-3;
  dem::Particles p;
  insert_random(p, ip, dom, 2500, 0);
  real lo = 1, hi = 0, mean = 0;
  for (auto r : p.radius) {
    lo = std::min(lo, 2 * r);
    hi = std::max(hi, 2 * r);
    mean += 2 * r / 800;
  }
  EXPECT_GE(lo, 0.4e-3);
  EXPECT_LE(hi, 0.6e-3);
  // 800 uniform draws: the mean is 0.5 mm with standard error 0.2/sqrt(12*800) = 0.002 mm;
  // 0.01 mm is five standard errors.
  EXPECT_NEAR(mean, 0.5e-3, 0.01e-3);
  EXPECT_LT(lo, 0.41e-3);
  EXPECT_GT(hi, 0.59e-3);
}

TEST(Insertion, ImpossibleRequestIsAClearInputError) {
  Box dom{{0, 0, 0}, {5e-3, 5e-3, 5e-3}, {false, false, false}};
  InsertParams ip;
  ip.lo = dom.lo;
  ip.hi = dom.hi;
  ip.size.d_min = ip.size.d_max = d;
  ip.count = 1200;  // fraction 0.63 of the box: above what random insertion reaches
  dem::Particles p;
  try {
    insert_random(p, ip, dom, 2500, 0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("[bed.mobile]"), std::string::npos) << m;
    EXPECT_NE(m.find("0.628"), std::string::npos) << m;  // the fraction asked for
    EXPECT_NE(m.find("enlarge the region"), std::string::npos) << m;
  }
  // Below the jamming limit but beyond what a few attempts achieve: the error says how many
  // fitted and the fraction reached.
  ip.count = 340;  // fraction 0.178 of the box's volume but the walls leave less for centres
  ip.max_attempts = 3;
  ip.min_gap = 0.5;
  try {
    insert_random(p, ip, dom, 2500, 0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("only"), std::string::npos) << m;
    EXPECT_NE(m.find("fraction"), std::string::npos) << m;
  }
}
