// [bed.fixed] with a size distribution: a poured, settled and then held graded bed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/solid_fraction.hpp"
#include "cases/bed_preparation.hpp"
#include "cases/fixed_bed.hpp"
#include "core/log.hpp"

using namespace sandflow;

namespace {
std::string config(const std::string& fixed) {
  return R"(
[dem]
dt = 1e-6
allow_large_dt = true
[material]
density = 2500.0
k_n = 200.0
restitution = 0.3
friction = 0.4
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.005, 0.012, 0.005]
periodic_x = true
periodic_z = true
[bed.fixed]
)" + fixed + R"(
[bed.mobile]
count = 150
diameter = 0.5e-3
[bed.settle]
ke_relative = 1e-4
t_max = 0.3
)";
}
}  // namespace

TEST(GradedFixedBed, PouredSettledAndHeld) {
  // A lognormal fixed bed (d50 0.5 mm, sigma_g 1.3, 0.30-0.85 mm) 1.5 mm thick over a 10 x 10
  // d_p periodic footprint: thickness x area x 0.6 / (pi/6 <d^3>) grains, all held at rest, of
  // graded sizes, packed as a poured bed (0.606 measured for this sand, SettledBed tests), with a
  // rough top; the mobile grains settle on it.
  auto cfg = Config::from_string(config("distribution = \"lognormal\"\nd50 = 0.5e-3\nsigma_g = 1.3\nthickness = 1.5e-3"));
  log::set_quiet(true);
  dem::System sys;
  sys.set_from_config(cfg);
  const auto rep = cases::prepare_bed(sys, cfg);
  cfg.finish();
  log::set_quiet(false);
  cases::SizeDistribution size;
  size.kind = cases::SizeDistribution::Kind::lognormal;
  size.d50 = 0.5e-3;
  size.sigma_g = 1.3;
  size.d_min = 0.5e-3 / (1.3 * 1.3);
  size.d_max = 0.5e-3 * 1.3 * 1.3;
  const long expected = std::lround(1.5e-3 * 25e-6 * cases::graded_packing / (pi / 6 * size.mean_cube()));
  EXPECT_EQ(rep.fixed, expected);
  EXPECT_EQ(rep.mobile, 150);
  const auto& p = sys.particles();
  long fixed = 0;
  real dmin = 1, dmax = 0, top_max = 0, mobile_low = 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fixed(i)) {
      mobile_low = std::min(mobile_low, p.y[i]);
      continue;
    }
    ++fixed;
    EXPECT_EQ(p.vx[i], 0);
    EXPECT_EQ(p.vy[i], 0);
    EXPECT_EQ(p.wz[i], 0);
    dmin = std::min(dmin, 2 * p.radius[i]);
    dmax = std::max(dmax, 2 * p.radius[i]);
    top_max = std::max(top_max, p.y[i] + p.radius[i]);
  }
  EXPECT_EQ(fixed, expected);
  EXPECT_LT(dmin, 0.4e-3);
  EXPECT_GT(dmax, 0.65e-3);
  // Packed as poured: the solid fraction of the bed's interior, 1 d_p above the wall (its
  // ordering) to 1 d_p below the nominal top.
  Box slab{{0, 0.5e-3, 0}, {0.005, 1.0e-3, 0.005}, {true, false, true}};
  const real phi = analysis::solid_fraction(p, slab, sys.domain().box(), 64);
  EXPECT_GT(phi, 0.55);
  EXPECT_LT(phi, 0.66);
  // Its top: near the thickness asked for (the highest grain a grain or so above it).
  EXPECT_GT(top_max, 1.5e-3);
  EXPECT_LT(top_max, 1.5e-3 + 2 * dmax);
  // The mobile grains rest on it, not inside it.
  EXPECT_GT(mobile_low, 1.0e-3);
  std::printf("graded fixed bed: %ld grains, %.3g-%.3g mm, solid fraction %.4f, top %.3g mm, "
              "lowest mobile centre %.3g mm\n", fixed, 1e3 * dmin, 1e3 * dmax, phi, 1e3 * top_max,
              1e3 * mobile_low);
}

TEST(GradedFixedBed, KeysOfTheLatticeAreErrors) {
  for (const char* bad : {"distribution = \"lognormal\"\nd50 = 0.5e-3\nsigma_g = 1.3\nthickness = 1e-3\nlayers = 2",
                          "distribution = \"lognormal\"\nd50 = 0.5e-3\nsigma_g = 1.3",
                          "diameter = 0.5e-3\nthickness = 1e-3"}) {
    auto cfg = Config::from_string(config(bad));
    dem::System sys;
    sys.set_from_config(cfg);
    EXPECT_THROW(cases::prepare_bed(sys, cfg, false), InputError) << bad;
  }
}
