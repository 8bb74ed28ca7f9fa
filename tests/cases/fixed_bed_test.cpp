// The fixed bed: hexagonal close packing (exact neighbour distances, the theoretical number of
// grains per area), stacking heights, and the seeded, bounded perturbation of the top layer.
#include "cases/fixed_bed.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sandflow;
using namespace sandflow::cases;

namespace {
constexpr real d = 0.5e-3;

// Smallest centre distance from grain i to any other grain (minimum image on periodic axes).
real nearest(const dem::Particles& p, std::size_t i, const Box& b, int* touching = nullptr) {
  real best = 1e30;
  int n = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j == i) continue;
    real dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
    if (b.periodic[0]) dx -= b.length(0) * std::round(dx / b.length(0));
    if (b.periodic[2]) dz -= b.length(2) * std::round(dz / b.length(2));
    const real r = std::sqrt(dx * dx + dy * dy + dz * dz);
    best = std::min(best, r);
    if (std::abs(r - d) < 1e-9 * d) ++n;
  }
  if (touching) *touching = n;
  return best;
}
}  // namespace

TEST(FixedBed, HexagonalLayerHasExactSpacingAndDensity) {
  // A periodic footprint that holds the lattice exactly: 10 grains along x, 8 rows along z.
  Box b{{0, 0, 0}, {10 * d, 10 * d, 8 * std::sqrt(3.0) / 2 * d}, {true, false, true}};
  FixedBedParams prm;
  prm.layers = 1;
  prm.diameter = d;
  prm.perturb = 0;
  dem::Particles p;
  const auto info = build_fixed_bed(p, prm, b, 2500, 0);
  ASSERT_EQ(info.count, 80);
  // Every grain touches exactly six neighbours at distance d (to 1e-9 d: round-off of the
  // lattice arithmetic), and none is closer.
  for (std::size_t i = 0; i < p.size(); ++i) {
    int touching = 0;
    EXPECT_NEAR(nearest(p, i, b, &touching), d, 1e-9 * d);
    EXPECT_EQ(touching, 6);
    EXPECT_EQ(p.kind[i], static_cast<std::uint8_t>(dem::Kind::fixed));
    EXPECT_DOUBLE_EQ(p.y[i], 0.5 * d);
  }
  const real density = static_cast<real>(info.count) / (b.length(0) * b.length(2));
  EXPECT_NEAR(density / (2 / (std::sqrt(3.0) * d * d)), 1.0, 1e-12);
}

TEST(FixedBed, AvalancheFootprintDensityWithinOnePercent) {
  // The appendix's bottom, 80 x 4 mm, walls in x, periodic in z: the lattice is stretched to
  // fit, so the count per area is within 1 % of the close-packed 2 / (sqrt(3) d^2), and no two
  // grains come closer than d.
  Box b{{0, 0, 0}, {80e-3, 20e-3, 4e-3}, {false, false, true}};
  FixedBedParams prm;
  prm.layers = 1;
  prm.diameter = d;
  prm.perturb = 0;
  dem::Particles p;
  const auto info = build_fixed_bed(p, prm, b, 2500, 0);
  const real density = static_cast<real>(info.count) / (b.length(0) * b.length(2));
  EXPECT_NEAR(density / (2 / (std::sqrt(3.0) * d * d)), 1.0, 0.01);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(nearest(p, i, b), d * (1 - 1e-9));
    // Walls in x: every grain lies inside the domain.
    EXPECT_GE(p.x[i], 0.5 * d * (1 - 1e-9));
    EXPECT_LE(p.x[i], 80e-3 - 0.5 * d * (1 - 1e-9));
  }
}

TEST(FixedBed, StackedLayersTouchTheLayerBelow) {
  // FCC stacking: layers sqrt(2/3) d apart; each grain above the first rests on three grains
  // of the layer beneath, at exactly d (round-off tolerance).
  Box b{{0, 0, 0}, {6 * d, 10 * d, 6 * std::sqrt(3.0) / 2 * d}, {true, false, true}};
  for (auto st : {Stacking::fcc, Stacking::hcp}) {
    FixedBedParams prm;
    prm.layers = 3;
    prm.diameter = d;
    prm.perturb = 0;
    prm.stacking = st;
    dem::Particles p;
    const auto info = build_fixed_bed(p, prm, b, 2500, 0);
    ASSERT_EQ(info.count, 3 * 36);
    EXPECT_NEAR(info.top, 0.5 * d + 2 * std::sqrt(2.0 / 3.0) * d + 0.5 * d, 1e-12);
    for (std::size_t i = 0; i < p.size(); ++i) {
      int touching = 0;
      EXPECT_NEAR(nearest(p, i, b, &touching), d, 1e-9 * d);
      const bool middle = p.y[i] > d && p.y[i] < 1.5 * d;
      EXPECT_EQ(touching, middle ? 12 : 9);  // 6 in plane + 3 per neighbouring layer
    }
  }
}

TEST(FixedBed, PerturbationIsSeededAndBounded) {
  Box b{{0, 0, 0}, {20 * d, 10 * d, 16 * std::sqrt(3.0) / 2 * d}, {true, false, true}};
  FixedBedParams prm;
  prm.layers = 2;
  prm.diameter = d;
  prm.perturb = 0.3;
  prm.seed = 7;
  dem::Particles a, a2, c;
  build_fixed_bed(a, prm, b, 2500, 0);
  build_fixed_bed(a2, prm, b, 2500, 0);
  prm.seed = 8;
  build_fixed_bed(c, prm, b, 2500, 0);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(a.y, a2.y);  // same seed, same bed, bit for bit
  const real y_top = 0.5 * d + std::sqrt(2.0 / 3.0) * d;
  real max_lift = 0;
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.y[i] < y_top - 1e-12) {
      EXPECT_DOUBLE_EQ(a.y[i], 0.5 * d);  // only the top layer moves
      continue;
    }
    const real lift = a.y[i] - y_top;
    EXPECT_GE(lift, 0.0);
    EXPECT_LE(lift, 0.3 * d);
    max_lift = std::max(max_lift, lift);
    if (a.y[i] != c.y[i]) ++differ;
  }
  // 320 uniform draws on [0, 0.3 d]: the largest is above 0.28 d with probability
  // 1 - (0.28/0.3)^320 > 1 - 1e-9.
  EXPECT_GT(max_lift, 0.28 * d);
  EXPECT_GT(differ, 300);  // another seed, another bed
}
