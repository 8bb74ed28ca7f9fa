// The whole bed preparation with the DEM engine: a randomly settled monodisperse frictional bed
// (mu = 0.4) has the solid fraction of a poured random packing, and a graded one (lognormal,
// sigma_g 1.3) packs at least as densely.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/repose.hpp"
#include "analysis/solid_fraction.hpp"
#include "cases/bed_preparation.hpp"
#include "cases/fixed_bed.hpp"
#include "prepared_bed.hpp"

using namespace sandflow;

namespace {
// The bed stages' config over a 10 x 10 d_p periodic footprint: `fixed` and `mobile` are the
// bodies of [bed.fixed] and [bed.mobile].
std::string bed_config(const std::string& fixed, const std::string& mobile, real dt) {
  return R"(
[dem]
dt = )" + std::to_string(dt) + R"(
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
)" + mobile + R"(
[bed.settle]
ke_relative = 1e-4
t_max = 0.3
)";
}

// 800 grains of 0.5 mm (or their volume of a graded sand) over a 10 x 10 d_p periodic footprint
// with one perturbed fixed layer, dropped from random positions and settled with the paper's
// contact parameters; the solid fraction of a central slab, 1.5 d_p above the fixed bed (its
// lattice order) and 2 d_p below the surface (its roughness), periodic in x and z.
real settled_solid_fraction(const char* label, const std::string& mobile, int count, real dt) {
  auto cfg = Config::from_string(
      bed_config("layers = 1\ndiameter = 0.5e-3\nperturb = 0.3",
                 "count = " + std::to_string(count) + "\n" + mobile + "\nregion_hi = [0.005, 0.0105, 0.005]", dt));
  dem::System sys;
  const auto rep = test::prepare_quietly(sys, cfg);
  EXPECT_TRUE(rep.settled && rep.settled->converged);
  EXPECT_EQ(rep.mobile, count);
  constexpr real d = 0.5e-3;
  const auto& p = sys.particles();
  // The free surface: laterally averaged top of the mobile grains.
  const auto prof = analysis::surface_profile(p, 0, 0.005, 0, 0.005, 2 * d, 2 * d, rep.bed_top);
  real surface = 0;
  for (real h : prof.h) surface += h / static_cast<real>(prof.h.size());
  Box slab{{0, rep.bed_top + 1.5 * d, 0}, {0.005, surface - 2 * d, 0.005}, {true, false, true}};
  EXPECT_GT(slab.length(1), 2 * d);
  const real phi = analysis::solid_fraction(p, slab, sys.domain().box(), 64);
  std::printf("settled bed (%s): solid fraction %.4f in y = [%.3g, %.3g] m, surface %.3g m, t %.3g s\n",
              label, phi, slab.lo.y, slab.hi.y, surface, rep.settled ? rep.settled->time : 0.0);
  return phi;
}
// The equal grains' bed, settled once for both tests. dt = 2e-6 s is still t_c / 28 (contact
// time 5.6e-5 s), which keeps the test short.
real equal_grains_solid_fraction() {
  static const real phi = settled_solid_fraction("equal grains", "diameter = 0.5e-3", 800, 2e-6);
  return phi;
}
}  // namespace

TEST(SettledBed, SolidFractionOfAPouredFrictionalPacking) {
  const real phi = equal_grains_solid_fraction();
  // Poured random packings of frictional monodisperse spheres lie between random loose (0.55
  // at high friction) and random close (0.64) packing; with mu = 0.4 simulations and
  // experiments give 0.57-0.62 (e.g. Silbert et al. 2002; Song, Wang & Makse 2008).
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.62);
  RecordProperty("solid_fraction", std::to_string(phi));
}

TEST(SettledBed, AGradedBedPacksAtLeastAsDenselyAsEqualGrains) {
  // The same volume of a lognormal sand, d50 0.5 mm, sigma_g 1.3 (0.30-0.85 mm; 1,012 grains),
  // at dt 1e-6 s (t_c / 31 of the smallest pair). Small grains fill the large ones' voids:
  // random packings grow denser with the spread of sizes (random close packing from 0.64 to
  // about 0.65-0.66 at this spread, a relative standard deviation of 0.26; Desmond & Weeks
  // 2014), so the poured graded bed lies in the frictional band above the equal grains'
  // fraction. Measured: 0.606 against 0.589 (the slab's sampling noise: ~0.005).
  const real mono = equal_grains_solid_fraction();
  const real graded = settled_solid_fraction(
      "lognormal, sigma_g 1.3", "distribution = \"lognormal\"\nd50 = 0.5e-3\nsigma_g = 1.3\nmax_attempts = 100000", 1012, 1e-6);
  EXPECT_GT(graded, 0.57);
  EXPECT_LT(graded, 0.64);
  EXPECT_GT(graded, mono);
  RecordProperty("solid_fraction_graded", std::to_string(graded));
}

// [bed.fixed] with a size distribution: a poured, settled and then held graded bed, under 150
// mobile grains of 0.5 mm.
namespace {
const std::string mobile = "count = 150\ndiameter = 0.5e-3";
}  // namespace

TEST(GradedFixedBed, PouredSettledAndHeld) {
  // A lognormal fixed bed (d50 0.5 mm, sigma_g 1.3, 0.30-0.85 mm) 1.5 mm thick over a 10 x 10
  // d_p periodic footprint: thickness x area x 0.6 / (pi/6 <d^3>) grains, all held at rest, of
  // graded sizes, packed as a poured bed (0.606 measured for this sand, SettledBed tests), with a
  // rough top; the mobile grains settle on it.
  auto cfg = Config::from_string(bed_config("distribution = \"lognormal\"\nd50 = 0.5e-3\nsigma_g = 1.3\nthickness = 1.5e-3", mobile, 1e-6));
  dem::System sys;
  const auto rep = test::prepare_quietly(sys, cfg);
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
    auto cfg = Config::from_string(bed_config(bad, mobile, 1e-6));
    dem::System sys;
    sys.set_from_config(cfg);
    EXPECT_THROW(cases::prepare_bed(sys, cfg, false), InputError) << bad;
  }
}
