// Seeded beds ([bed.seed], cases/bed_seed.hpp) through the path of a run: a bed read from
// [bed.initial] from, carved as the water starts, its surface recorded in bed_surface.csv and
// decomposed by the modes analysis. The bed is an fcc block (3 fixed and 8 mobile layers, no
// settling, the mobile layers jittered), so the test is fast; a settled bed is carved the same way.
#include "cases/bed_seed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <random>

#include "../input_error.hpp"
#include "../io/io_test_support.hpp"
#include "analysis/bed_modes.hpp"
#include "analysis/bed_surface.hpp"
#include "cases/coupled.hpp"
#include "cases/fixed_bed.hpp"
#include "core/log.hpp"
#include "io/particle_snapshot.hpp"

using namespace sandflow;

namespace {

constexpr real d = 0.5e-3;
constexpr real lx = 96 * d, lz = 4 * d;

// 11 fcc layers over the 96 x 4 d_p footprint; the lowest 3 stay fixed, the 8 above are mobile.
std::filesystem::path write_block(const std::filesystem::path& dir) {
  dem::Particles p;
  cases::FixedBedParams prm;
  prm.layers = 11;
  prm.diameter = d;
  prm.perturb = 0;
  const Box box{{0, 0, 0}, {lx, 0.0165, lz}, {true, false, true}};
  cases::build_fixed_bed(p, prm, box, 2500.0, 0);
  // The mobile grains are jittered by up to 0.4 of the layer spacing in y and a quarter grain in
  // x, as a random packing has no lattice planes: a carved lattice would cut its surface into
  // steps of one layer (0.82 d_p), whose harmonics reach 0.14 d_p. The grains never move here
  // (the test ends in the frozen stage), so the overlaps this makes do not matter.
  const real layer = std::sqrt(2.0 / 3.0) * d, third = p.y[0] + 2.5 * layer;  // above layer 3
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(-1, 1);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] > third) {
      p.kind[i] = static_cast<std::uint8_t>(dem::Kind::mobile);
      p.y[i] += 0.4 * layer * u(rng);
      p.x[i] = std::fmod(p.x[i] + 0.25 * d * u(rng) + lx, lx);
    }
  io::write_particle_snapshot(dir, 0, 0.0, p);
  return dir / "particles_000000.h5";
}

std::string seeded_case(const std::filesystem::path& bed, const std::string& seed) {
  return R"(
[case]
name = "seeded"
type = "coupled"
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.048, 0.0165, 0.002]
[dem]
dt = 2e-6
allow_large_dt = true
[material]
density = 2500.0
k_n = 200.0
restitution = 0.3
friction = 0.4
[bed.initial]
from = ")" + bed.string() + R"("
[bed.seed]
)" + seed + R"(
[grid]
nx = 96
ny = 40
nz = 4
stretching = "tanh_bottom"
beta = 1.6
[fluid]
nu = 1.5e-6
rho = 1000.0
sgs = "vreman"
top = "free_slip"
u_bulk = 0.5
dt = 2e-4
[coupling]
flow_depth = 0.0115
drag = "syamlal_obrien"
eps_s_max = 0.8   # an fcc block packs at 0.74, above a settled bed's 0.6 that the default caps
frozen_duration = 0.1
[run]
t_end = 0.1
[output]
bed_interval = 2e-4
)";
}

struct Seeded {
  dem::Particles before, after;
  analysis::BedSurfaceSeries bed;
};

// Prepares the case, starts its first wet stage (where the bed is carved) and records the bed
// surface of two fluid steps (a bed table holds two rows or more).
Seeded run_seeded(const std::filesystem::path& dir, const std::string& seed) {
  log::set_quiet(true);
  Config cfg = Config::from_string(seeded_case(write_block(dir), seed));
  cfg.section("case").string("name", "");
  cfg.section("case").string("type", "");
  cases::CoupledSimulation sim(cfg, Comm::self());
  cfg.finish();
  sim.prepare();
  Seeded s;
  s.before = sim.system().particles();
  sim.open_records(dir, false, 0);
  sim.begin_stage(0);
  s.after = sim.system().particles();
  sim.advance();
  sim.advance();
  log::set_quiet(false);
  s.bed = analysis::read_bed_surface(dir / "bed_surface.csv");
  return s;
}

}  // namespace

TEST(BedSeed, SurfaceAnalysisRecoversEachSeededModeAndTheFixedLayersAreUntouched) {
  io::test::ScratchDir dir;
  // Two modes of 96 and 48 d_p: the averaging's kernel (b = 3 d_p) passes them at 0.995 and
  // 0.98 of their amplitude (exp(-kappa^2 b^2 / 4)); the 0.1 d_p tolerance is left to the
  // grain-scale roughness of the carved surface.
  const auto s = run_seeded(dir.path(), "modes = [1, 2]\namplitudes = [0.6e-3, 0.4e-3]\nphases = [30.0, -100.0]");
  ASSERT_EQ(s.bed.time.size(), 2u);
  const auto h = analysis::bed_modes(s.bed.x, s.bed.eta[0], s.bed.length());
  const std::map<int, std::pair<real, real>> seeded{{1, {0.6e-3, 30.0}}, {2, {0.4e-3, -100.0}}};
  for (std::size_t k = 1; k + 1 < h.size(); ++k) {
    const auto it = seeded.find(static_cast<int>(k));
    if (it == seeded.end()) {
      // Every other mode: what the lattice's steps leave, a small fraction of a grain.
      EXPECT_LT(std::abs(h[k]), 0.1 * d) << "mode " << k;
      continue;
    }
    EXPECT_NEAR(std::abs(h[k]), it->second.first, 0.1 * d) << "mode " << k;
    const real phase = std::arg(h[k]) * 180 / pi;
    EXPECT_NEAR(std::remainder(phase - it->second.second, 360.0), 0.0, 3.0) << "mode " << k;
  }
  // The fixed grains keep their places; the mobile grains left are a subset, unmoved.
  std::map<std::int64_t, std::size_t> after;
  for (std::size_t i = 0; i < s.after.size(); ++i) after[s.after.id[i]] = i;
  long fixed = 0, removed = 0;
  for (std::size_t i = 0; i < s.before.size(); ++i) {
    const auto it = after.find(s.before.id[i]);
    if (s.before.is_fixed(i)) {
      ++fixed;
      ASSERT_NE(it, after.end()) << "fixed grain " << s.before.id[i] << " removed";
      EXPECT_EQ(s.after.y[it->second], s.before.y[i]);
      EXPECT_TRUE(s.after.is_fixed(it->second));
    } else if (it == after.end()) {
      ++removed;
    } else {
      EXPECT_EQ(s.after.y[it->second], s.before.y[i]);
    }
  }
  EXPECT_GT(fixed, 0);
  EXPECT_GT(removed, 0);
}

TEST(BedSeed, ATroughDeeperThanTheMobileLayerNamesTheKeyAndTheLimit) {
  io::test::ScratchDir dir;
  // 8 mobile layers: 6.0 d_p from the top centres down to the fixed grains' top, so the
  // carving allows 6.0 - 1 - 0.5 = 4.5 d_p of relief; a wave of 2.5 d_p amplitude spans 5.
  const auto msg = test::input_error_of([&] {
    run_seeded(dir.path(), "modes = [1]\namplitudes = [1.25e-3]");
  });
  EXPECT_NE(msg.find("[bed.seed] amplitudes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of relief at most"), std::string::npos) << msg;
}

TEST(BedSeed, ADeeperCrestLowersTheMeanBedByTheDifference) {
  auto mean_bed = [](const std::string& depth) {
    io::test::ScratchDir dir;
    const auto s = run_seeded(dir.path(), "modes = [2]\namplitudes = [0.4e-3]\n" + depth);
    real m = 0;
    for (real e : s.bed.eta[0]) m += e / static_cast<real>(s.bed.eta[0].size());
    return m;
  };
  // 1.5 d_p deeper than the default one diameter; the surface is a grain-scale-rough carving, so
  // its mean follows within a tenth of a grain.
  EXPECT_NEAR(mean_bed("") - mean_bed("crest_depth = 1.25e-3"), 1.5 * d, 0.1 * d);
}

TEST(BedSeed, MalformedSeedsNameTheirKey) {
  auto error = [](const std::string& body) {
    return test::input_error_of([&] {
      Config cfg = Config::from_string("[bed.seed]\n" + body);
      cases::read_bed_seed(cfg.section("bed"));
    });
  };
  EXPECT_NE(error("modes = [1, 2]\namplitudes = [1e-3]").find("amplitudes"), std::string::npos);
  EXPECT_NE(error("modes = [1, 1]\namplitudes = [1e-3, 1e-3]").find("given twice"), std::string::npos);
  EXPECT_NE(error("modes = [1.5]\namplitudes = [1e-3]").find("whole number"), std::string::npos);
  EXPECT_NE(error("modes = [0]\namplitudes = [1e-3]").find("modes"), std::string::npos);
  EXPECT_NE(error("modes = [1]\namplitudes = [-1e-3]").find("amplitudes"), std::string::npos);
  EXPECT_NE(error("modes = [1, 2]\namplitudes = [1e-3, 1e-3]\nphases = [0]").find("phases"), std::string::npos);
  EXPECT_NE(error("modes = [1]\namplitudes = [1e-3]\ncrest_depth = -1e-3").find("crest_depth"), std::string::npos);
}
