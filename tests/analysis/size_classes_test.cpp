// Transport by size class against hand-computed fluxes.
#include "analysis/size_classes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../io/io_test_support.hpp"
#include "analysis/csv_table.hpp"

using namespace sandflow;
using namespace sandflow::analysis;

TEST(SizeClasses, FluxShareAndMobilityOfTwoSizes) {
  // 30 fine grains (0.4 mm) at 0.2 m/s and 10 coarse ones (0.6 mm) at 0.05 m/s, plus a fixed
  // grain (ignored), over two samples, on a 10 x 4 mm bed. Half-phi classes from 0.4 mm:
  // [0.4, 0.566), [0.566, 0.8): one size each. Fine volume 30 v(0.4) = 1.005e-9 m^3, coarse 10
  // v(0.6) = 1.131e-9 m^3: shares 0.4706 and 0.5294; fluxes V u / (L W) = 5.027e-6 and
  // 1.414e-6 m^2/s; mobility (q_i / q_t) / f_i = 1.6607 and 0.4150.
  const real L = 10e-3, W = 4e-3;
  SizeClassTransport t(L, W);
  for (int s = 0; s < 2; ++s) {
    dem::Particles p;
    for (int g = 0; g < 30; ++g) p.add(g, dem::Kind::mobile, 0, 0.2e-3, 2500, {1e-3 * g / 3, 1e-3, 0}, {0.2, 0, 0});
    for (int g = 0; g < 10; ++g) p.add(30 + g, dem::Kind::mobile, 0, 0.3e-3, 2500, {1e-3 * g, 2e-3, 0}, {0.05, 0, 0});
    p.add(99, dem::Kind::fixed, 0, 0.5e-3, 2500, {1e-3, 0, 0}, {1.0, 0, 0});
    t.add(p);
  }
  ASSERT_TRUE(t.graded());
  ASSERT_EQ(t.classes(), 2u);
  const real vf = 30 * 4.0 / 3.0 * pi * std::pow(0.2e-3, 3), vc = 10 * 4.0 / 3.0 * pi * std::pow(0.3e-3, 3);
  const real qf = vf * 0.2 / (L * W), qc = vc * 0.05 / (L * W);
  EXPECT_NEAR(t.flux(0), qf, 1e-12 * qf);
  EXPECT_NEAR(t.flux(1), qc, 1e-12 * qc);
  EXPECT_NEAR(t.volume_share(0), vf / (vf + vc), 1e-12);
  EXPECT_NEAR(t.relative_mobility(0), qf / (qf + qc) / (vf / (vf + vc)), 1e-12);
  EXPECT_NEAR(t.relative_mobility(1), qc / (qf + qc) / (vc / (vf + vc)), 1e-12);
  // Share-weighted mobilities average to one.
  EXPECT_NEAR(t.volume_share(0) * t.relative_mobility(0) + t.volume_share(1) * t.relative_mobility(1), 1, 1e-12);
  io::test::ScratchDir dir;
  t.write(dir.path(), 1e-5);
  const auto csv = read_csv(dir.path() / "loads_by_size.csv");
  const auto grains = csv.values("grains");
  ASSERT_EQ(grains.size(), 2u);
  EXPECT_EQ(grains[0], 30);
  EXPECT_EQ(grains[1], 10);
  EXPECT_NEAR(csv.values("q_star")[0], qf / 1e-5, 1e-9);
}

TEST(SizeClasses, EqualGrainsAreOneClass) {
  SizeClassTransport t(1e-2, 1e-2);
  dem::Particles p;
  for (int g = 0; g < 5; ++g) p.add(g, dem::Kind::mobile, 0, 0.25e-3 * (1 + 0.001 * g), 2500, {1e-3 * g, 1e-3, 0}, {0.1, 0, 0});
  t.add(p);
  EXPECT_FALSE(t.graded());
  EXPECT_EQ(t.classes(), 1u);
  EXPECT_NEAR(t.relative_mobility(0), 1, 1e-12);
}
