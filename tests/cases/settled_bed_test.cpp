// The whole bed preparation with the DEM engine: a randomly settled monodisperse frictional bed
// (mu = 0.4) has the solid fraction of a poured random packing.
#include <gtest/gtest.h>

#include <algorithm>

#include "analysis/repose.hpp"
#include "analysis/solid_fraction.hpp"
#include "cases/bed_preparation.hpp"
#include "core/log.hpp"

using namespace sandflow;

TEST(SettledBed, SolidFractionOfAPouredFrictionalPacking) {
  // 800 grains of 0.5 mm over a 10 x 10 d_p periodic footprint with one perturbed fixed layer,
  // dropped from random positions (solid fraction 0.23 of the insertion region) and settled
  // with the paper's contact parameters. dt = 2e-6 s is still t_c / 28 (contact time 5.6e-5
  // s), which keeps the test short.
  auto cfg = Config::from_string(R"(
[dem]
dt = 2e-6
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
layers = 1
diameter = 0.5e-3
perturb = 0.3
[bed.mobile]
count = 800
diameter = 0.5e-3
region_hi = [0.005, 0.0105, 0.005]
[bed.settle]
ke_relative = 1e-4
t_max = 0.3
)");
  log::set_quiet(true);
  dem::System sys;
  sys.set_from_config(cfg);
  const auto rep = cases::prepare_bed(sys, cfg);
  cfg.finish();
  log::set_quiet(false);
  ASSERT_TRUE(rep.settled && rep.settled->converged);
  EXPECT_EQ(rep.mobile, 800);
  constexpr real d = 0.5e-3;
  const auto& p = sys.particles();
  // The free surface: laterally averaged top of the mobile grains.
  const auto prof = analysis::surface_profile(p, 0, 0.005, 0, 0.005, 2 * d, 2 * d, rep.bed_top);
  real surface = 0;
  for (real h : prof.h) surface += h / static_cast<real>(prof.h.size());
  // A central slab: 1.5 d_p above the fixed bed (its lattice order) and 2 d_p below the
  // surface (its roughness); periodic in x and z, so no side walls.
  Box slab{{0, rep.bed_top + 1.5 * d, 0}, {0.005, surface - 2 * d, 0.005}, {true, false, true}};
  ASSERT_GT(slab.length(1), 2 * d);
  const real phi = analysis::solid_fraction(p, slab, sys.domain().box(), 64);
  // Poured random packings of frictional monodisperse spheres lie between random loose (0.55
  // at high friction) and random close (0.64) packing; with mu = 0.4 simulations and
  // experiments give 0.57-0.62 (e.g. Silbert et al. 2002; Song, Wang & Makse 2008).
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.62);
  RecordProperty("solid_fraction", std::to_string(phi));
  std::printf("settled bed: solid fraction %.4f in y = [%.3g, %.3g] m, surface %.3g m, t %.3g s\n",
              phi, slab.lo.y, slab.hi.y, surface, rep.settled->time);
}
