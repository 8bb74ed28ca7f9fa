// The selection of tracked grains follows the paper's rule on a bed of known shape.
#include "analysis/trajectories.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace sandflow;
using namespace sandflow::analysis;

namespace {
constexpr real d = 0.5e-3, L = 0.04;
constexpr int n = 40;
real bed(real x) { return 5e-3 + 1e-3 * std::sin(2 * pi * x / L); }  // rises for x < L/4, x > 3L/4
}  // namespace

TEST(Trajectories, StossSideFastGrainsAndSurfaceGrains) {
  std::vector<real> eta;
  for (int i = 0; i < n; ++i) eta.push_back(bed((i + 0.5) * L / n));
  // Grains at every (x, height above the bed, speed) combination, ids encoding them.
  dem::Particles p;
  std::int64_t id = 0;
  for (int i = 0; i < 400; ++i)
    for (int h = 0; h < 3; ++h)
      for (int s = 0; s < 2; ++s, ++id) {
        const real x = (i + 0.5) * L / 400,
                   y = bed(x) + (h == 0 ? 0.2 * d : (h == 1 ? 3 * d : -3 * d));
        p.add(id, dem::Kind::mobile, 0, 0.5 * d, 2500, {x, y, 0}, {s ? 0.2 : 0.05, 0, 0});
      }
  p.add(id, dem::Kind::fixed, 0, 0.5 * d, 2500, {0.001, bed(0.001), 0}, {1, 0, 0});  // never chosen
  TrajectoryRule rule;
  rule.fast_count = 15;
  rule.surface_count = 30;
  const auto t = select_tracked(p, eta, L, d, rule);
  ASSERT_EQ(t.fast.size(), 15u);
  ASSERT_EQ(t.surface.size(), 30u);
  EXPECT_EQ(std::set<std::int64_t>(t.fast.begin(), t.fast.end()).size(), 15u);  // no repeats
  for (auto g : t.fast) {
    const real x = p.x[static_cast<std::size_t>(g)];
    EXPECT_GT(p.vx[static_cast<std::size_t>(g)], rule.speed);
    // Stoss side of the sinusoid (slope > 0), one cell of margin at the crest and trough
    // where the discrete slope changes sign.
    EXPECT_TRUE(x < L / 4 + L / n || x > 3 * L / 4 - L / n) << x;
  }
  for (auto g : t.surface) EXPECT_EQ(g % 6 / 2, 0) << g;  // the grains 0.2 d_p above the bed
  EXPECT_EQ(std::count(t.surface.begin(), t.surface.end(), id), 0);
  // Reproducible for a seed, different for another.
  EXPECT_EQ(select_tracked(p, eta, L, d, rule).fast, t.fast);
  rule.seed = 2;
  EXPECT_NE(select_tracked(p, eta, L, d, rule).fast, t.fast);
}
