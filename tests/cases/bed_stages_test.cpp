// The set-up stages through prepare_bed: the gate holds the grains while they settle and its
// removal restores the whole domain at t = 0; a particle snapshot starts a run as it was.
#include <gtest/gtest.h>

#include <algorithm>

#include "cases/bed_preparation.hpp"
#include "prepared_bed.hpp"
#include "io/particle_snapshot.hpp"

using namespace sandflow;

namespace {
const char* small_case = R"(
[dem]
dt = 2e-6
allow_large_dt = true
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.010, 0.006, 0.002]
periodic_x = false
periodic_z = true
[bed.fixed]
layers = 1
diameter = 0.5e-3
[bed.gate]
lo = 0.0
hi = 0.003
[bed.mobile]
count = 60
diameter = 0.5e-3
[bed.settle]
ke_relative = 1e-3
t_max = 0.2
)";
}  // namespace

TEST(BedStages, GateHoldsTheGrainsWhileTheySettleAndIsRemoved) {
  auto cfg = Config::from_string(small_case);
  dem::System sys;
  const auto rep = test::prepare_quietly(sys, cfg);
  ASSERT_TRUE(rep.settled.has_value());
  EXPECT_TRUE(rep.settled->converged);
  EXPECT_EQ(rep.mobile, 60);
  // 20 grains along x in 10 mm, 4 rows in the 2 mm periodic z (rows along z fit best).
  EXPECT_GT(rep.fixed, 60);
  const auto& p = sys.particles();
  EXPECT_EQ(static_cast<long>(p.size()), rep.fixed + rep.mobile);  // every fixed grain is back
  EXPECT_EQ(sys.time(), 0.0);
  EXPECT_DOUBLE_EQ(sys.domain().hi.x, 0.010);  // the whole domain again
  real x_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed(i)) x_max = std::max(x_max, p.x[i] + p.radius[i]);
  // Settled against the gate wall at x = 3 mm: no grain beyond it, up to the contact overlap
  // (below 1 % of d for these grains and this stiffness).
  EXPECT_LE(x_max, 0.003 + 0.01 * 0.5e-3);
}

TEST(BedStages, InitialStateFromASnapshot) {
  const auto dir = std::filesystem::temp_directory_path() / "sandflow_initial_state";
  std::filesystem::remove_all(dir);
  dem::Particles src;
  src.add(7, dem::Kind::fixed, 0, 0.25e-3, 2500, {1e-3, 0.25e-3, 1e-3});
  src.add(9, dem::Kind::mobile, 0, 0.25e-3, 2500, {2e-3, 1e-3, 1e-3}, {0.1, 0, 0});
  io::write_particle_snapshot(dir, 0, 0.5, src);
  auto cfg = Config::from_string(std::string(small_case) + "[bed.initial]\nfrom = \"" +
                                 (dir / "particles_000000.h5").string() + "\"\n");
  dem::System sys;
  // Every [bed] key is read (prepare_quietly finishes the config) although the stages do not run.
  const auto rep = test::prepare_quietly(sys, cfg);
  EXPECT_FALSE(rep.settled.has_value());
  EXPECT_EQ(rep.fixed, 1);
  EXPECT_EQ(rep.mobile, 1);
  const auto& p = sys.particles();
  ASSERT_EQ(p.size(), 2u);
  const std::size_t m = p.id[0] == 9 ? 0 : 1;
  EXPECT_EQ(p.x[m], 2e-3);  // the grain as written (init() before any step moves nothing)
  EXPECT_EQ(p.vx[m], 0.1);
  // Mass from [material] density (default 2500) and the radius: 4/3 pi r^3 rho.
  EXPECT_NEAR(p.mass[m], 2500 * 4.0 / 3.0 * pi * 0.25e-3 * 0.25e-3 * 0.25e-3, 1e-20);
  EXPECT_EQ(sys.time(), 0.0);
  std::filesystem::remove_all(dir);
}
