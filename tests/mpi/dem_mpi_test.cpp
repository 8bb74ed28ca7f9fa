// The grains decomposed in z slabs over the ranks (dem/decomposition.hpp) against the same grains
// on one rank: a falling bed with migration across every slab boundary and the periodic end (no
// grain lost or duplicated at any step), a sliding contact carried across a boundary with its
// spring, and checkpoints written on N ranks restarted on one and the other way round.
#include <gtest/gtest.h>

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>

#include "../dem/dem_fixtures.hpp"
#include "cases/bed_seed.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "dem/system.hpp"
#include "io/checkpoint.hpp"

namespace sandflow {
namespace {

using namespace dem;
using namespace dem::testing;

const Comm& world() { return Comm::world(); }

constexpr real box_x = 10 * d_p, box_y = 30 * d_p, box_z = 12 * d_p;

// 1,320 grains dropped from a jittered lattice onto a fixed layer and a bottom wall, periodic in
// x and z, drifting in z at 0.5 m/s (two diameters in 2,000 steps): collisions, fixed grains, the
// wall, rebuilds, re-sorts, and grains crossing every slab boundary and the periodic end.
// rolling: with rolling resistance (mu_r 0.2), whose springs travel with the tangential ones.
void falling_bed(System& s, bool rolling = false) {
  Material mat = paper_material();
  if (rolling) mat.rolling_friction = 0.2;
  setup(s, mat, {0, 0, 0}, {box_x, box_y, box_z}, true, true, true, false, {0, -9.81, 0});
  s.set_dt(1e-6);
  s.set_skin(0.05);  // thin: many rebuilds, so many migrations
  s.set_sort_interval(50);
  s.set_threads(omp_get_max_threads());  // 2 in the hybrid test: the same bits
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> u(-0.1, 0.1);
  Particles& p = s.particles();
  long id = 0;
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 12; ++k)
      p.add(id++, Kind::fixed, 0, r_p, 2500, {(i + 0.5) * d_p, r_p, (k + 0.5) * d_p});
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      for (int k = 0; k < 12; ++k)
        p.add(id++, Kind::mobile, 0, r_p, 2500,
              {(i + 0.5 + u(rng)) * d_p, (1.5 + 1.02 * j + u(rng)) * d_p, (k + 0.5 + u(rng)) * d_p},
              {2 * u(rng), 2 * u(rng), 0.5 + 2 * u(rng)});
}

std::shared_ptr<const Decomposition> slabs() {
  return std::make_shared<Decomposition>(world(), Decomposition::equal_cuts(0, box_z, world().size()));
}

// Largest difference of positions and velocities by id, relative to d_p and to 1 m/s.
struct Mismatch {
  real position = 0, velocity = 0;
};
Mismatch compare(const Particles& a, const Particles& b) {
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t i = 0; i < b.size(); ++i) at[b.id[i]] = i;
  Mismatch m;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t k = at.at(a.id[i]);
    // Positions are compared modulo the periodic lengths (one run may have wrapped a grain
    // that the other has not yet).
    real dx = std::abs(a.x[i] - b.x[k]), dz = std::abs(a.z[i] - b.z[k]);
    dx = std::min(dx, std::abs(dx - box_x));
    dz = std::min(dz, std::abs(dz - box_z));
    m.position = std::max({m.position, dx / d_p, std::abs(a.y[i] - b.y[k]) / d_p, dz / d_p});
    m.velocity = std::max({m.velocity, std::abs(a.vx[i] - b.vx[k]), std::abs(a.vy[i] - b.vy[k]),
                           std::abs(a.vz[i] - b.vz[k]), r_p * std::abs(a.wx[i] - b.wx[k]),
                           r_p * std::abs(a.wz[i] - b.wz[k])});
  }
  return m;
}

// Grains on all ranks: the count, and on the root that the ids are 0 .. n-1 once each.
void expect_every_grain_once(const System& s, std::size_t n, long step) {
  ASSERT_EQ(s.global_count(), n) << "step " << step;
  const Particles all = s.gathered();
  if (!world().is_root()) return;
  std::vector<std::int64_t> ids = all.id;
  std::sort(ids.begin(), ids.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(ids[i], static_cast<std::int64_t>(i)) << "step " << step;
}

// The comparisons with one rank are exact. A rank's rows hold the same pairs as on one rank,
// each sorted by the gap between the surfaces, its ghosts carry the owners' exact values and the
// springs travel exactly, so every grain sums the same terms in the same order. (Two neighbours
// at exactly the same gap would be ordered by index, which the decomposition changes: a tie
// would show as a round-off difference, 1e-16 relative, amplified by the collisions.)
constexpr real tolerance = 0;

TEST(DecomposedGrains, SeededBedKeepsTheGrainsOfOneRank) {
  // [bed.seed]'s carving (cases/bed_seed.hpp) on the slabs: the cells of the settled top straddle
  // the slab ends, and the top, the fixed grains' height and the count removed are reductions
  // over the ranks, so N ranks must keep exactly the grains that one rank keeps. A reduction
  // left local moves the level (another top) or keeps grains one rank removes.
  cases::BedSeed seed;
  seed.modes = {1, 2};
  seed.amplitude = {1.0 * d_p, 0.5 * d_p};
  seed.phase = {0.3, -1.0};
  System one, many;
  falling_bed(one);
  falling_bed(many);
  one.init();
  many.set_decomposition(slabs());
  many.init();
  const auto r1 = cases::seed_bed(one, seed, Comm::self());
  const auto rn = cases::seed_bed(many, seed, world());
  EXPECT_GT(r1.removed, 100);
  EXPECT_EQ(rn.removed, r1.removed);
  EXPECT_EQ(rn.level, r1.level);
  const Particles kept = many.gathered();
  if (!world().is_root()) return;
  std::set<std::int64_t> a(one.particles().id.begin(), one.particles().id.end());
  std::set<std::int64_t> b(kept.id.begin(), kept.id.end());
  EXPECT_EQ(a, b);
}

TEST(DecomposedGrains, FallingBedMatchesOneRankAndKeepsEveryGrain) {
  for (const bool rolling : {false, true}) {
  SCOPED_TRACE(::testing::Message() << "rolling resistance " << rolling);
  System one;
  falling_bed(one, rolling);
  one.init();
  System many;
  falling_bed(many, rolling);  // every rank sets up every grain: init keeps one copy, at its owner
  many.set_decomposition(slabs());
  many.init();
  const std::size_t n = one.particles().size();
  const auto ids0 = many.particles().id;
  const long steps = 2000;
  for (long s = 0; s < steps; ++s) {
    one.step();
    many.step();
    expect_every_grain_once(many, n, s + 1);
    if (HasFatalFailure()) return;
  }
  // Grains that changed rank on the way: the test exercised migration.
  const std::set<std::int64_t> before(ids0.begin(), ids0.end());
  std::int64_t moved = 0;
  for (auto id : many.particles().id) moved += before.count(id) == 0;
  moved = world().sum(moved);
  EXPECT_GT(moved, 100) << "too few grains crossed a boundary to test migration";
  EXPECT_GT(many.rebuilds(), 20);
  const Particles all = many.gathered();
  const auto dm = many.diagnostics();
  const auto d1 = one.diagnostics();
  if (world().is_root()) {
    const Mismatch m = compare(all, one.particles());
    std::printf("[falling bed on %d ranks] %lld grains changed rank, %ld rebuilds; largest "
                "difference from one rank: position %.3g d, velocity %.3g m/s\n",
                world().size(), static_cast<long long>(moved), many.rebuilds(), m.position,
                m.velocity);
    EXPECT_LE(m.position, tolerance);
    EXPECT_LE(m.velocity, tolerance);
  }
  EXPECT_EQ(dm.mobile, d1.mobile);
  EXPECT_NEAR(dm.contacts, d1.contacts, 1);
  // The sums over the ranks add the same terms in another grouping: round-off.
  EXPECT_NEAR(dm.kinetic_translational, d1.kinetic_translational, 1e-12 * d1.kinetic_translational);
  EXPECT_NEAR(dm.elastic, d1.elastic, 1e-12 * d1.elastic);
  }
}

// Grains sliding in z over fixed grains, across a slab boundary and across the periodic end,
// pressed down by gravity, and one sliding on the bottom wall across the boundary: the springs
// (grain-grain and wall) travel with the mobile grain when it changes rank.
void sliders(System& s) {
  setup(s, paper_material(0.3, 0.4), {0, 0, 0}, {box_x, box_y, box_z}, true, true, true, false,
        {0, -9.81, 0});
  s.set_dt(1e-6);
  s.set_threads(omp_get_max_threads());  // 2 in the hybrid test: the same bits
  Particles& p = s.particles();
  const real cut = box_z / world().size();  // the first slab boundary
  // Resting on the fixed grain (overlap 2e-8 m, about its weight's), 0.1 r before its top.
  const real y = r_p + std::sqrt((d_p - 2e-8) * (d_p - 2e-8) - 0.01 * r_p * r_p);
  p.add(0, Kind::fixed, 0, r_p, 2500, {2 * d_p, r_p, cut});
  p.add(1, Kind::mobile, 0, r_p, 2500, {2 * d_p, y, cut - 0.1 * r_p}, {0, 0, 0.05});
  p.add(2, Kind::fixed, 0, r_p, 2500, {6 * d_p, r_p, 0});
  p.add(3, Kind::mobile, 0, r_p, 2500, {6 * d_p, y, box_z - 0.1 * r_p}, {0, 0, 0.05});
  // Rolling on the wall with a slip of 1e-5 m/s: its wall spring grows for the whole test (it
  // would take 3,000 steps to reach the Coulomb limit), so losing it on the way would show.
  p.add(4, Kind::mobile, 0, r_p, 2500, {4 * d_p, r_p - 2e-8, cut - 0.1 * r_p}, {0, 0, 0.05});
  p.wx[4] = (0.05 - 1e-5) / r_p;
}

TEST(DecomposedGrains, ASlidingContactKeepsItsSpringAcrossABoundary) {
  // The pair is evaluated from the same inputs on either rank and its spring travels exactly:
  // forces and springs equal those of one rank to the bit, step by step.
  System one, many;
  sliders(one);
  sliders(many);
  many.set_decomposition(slabs());
  one.init();
  many.init();
  const auto rank_of = [&](std::int64_t id) {
    const auto& q = many.particles().id;
    const bool here = std::find(q.begin(), q.end(), id) != q.end();
    return static_cast<int>(world().sum(static_cast<std::int64_t>(here ? world().rank() + 1 : 0))) - 1;
  };
  int owner[5];
  for (int id = 0; id < 5; ++id) owner[id] = rank_of(id);
  int moved_in_contact = 0;
  for (int s = 0; s < 2000; ++s) {
    one.step();
    many.step();
    const Particles all = many.gathered();
    const Vec3 h1 = many.tangential_history(1, 0), h3 = many.tangential_history(3, 2);
    std::vector<double> hv{h1.x, h1.y, h1.z, h3.x, h3.y, h3.z};
    world().sum(hv);  // the spring lives on the rank that owns the mobile grain
    const Vec3 e1 = one.tangential_history(1, 0), e3 = one.tangential_history(3, 2);
    for (int id : {1, 3, 4}) {
      const int r = rank_of(id);
      if (r != owner[id] && (id == 4 || (id == 1 ? e1.z : e3.z) != 0)) ++moved_in_contact;
      owner[id] = r;
    }
    if (!world().is_root()) continue;
    const Particles& p = one.particles();
    for (std::int64_t id : {1, 3, 4}) {
      const std::size_t a = index_of(p, id), b = index_of(all, id);
      ASSERT_EQ(p.fx[a], all.fx[b]) << "grain " << id << ", step " << s;
      ASSERT_EQ(p.fy[a], all.fy[b]) << "grain " << id << ", step " << s;
      ASSERT_EQ(p.fz[a], all.fz[b]) << "grain " << id << ", step " << s;
      ASSERT_EQ(p.tx[a], all.tx[b]) << "grain " << id << ", step " << s;
      ASSERT_EQ(p.z[a], all.z[b]) << "grain " << id << ", step " << s;
    }
    ASSERT_EQ(e1.z, hv[2]) << "step " << s;
    ASSERT_EQ(e3.z, hv[5]) << "step " << s;
  }
  // Grain 1 crossed the slab boundary, grain 3 the periodic end, grain 4 the boundary on the
  // wall, each while in contact (the ranks' count as well: on two ranks grain 3 goes to rank 0).
  EXPECT_EQ(moved_in_contact, 3);
  EXPECT_EQ(many.diagnostics().contacts, 3u);
}

TEST(DecomposedGrains, RefusesSlabsThinnerThanTheCutoff) {
  // Ghosts come from the next slab only: a slab thinner than d_max + skin is refused, on every
  // rank alike, naming the limit.
  System s;
  falling_bed(s);
  std::vector<real> cuts = Decomposition::equal_cuts(0, box_z, world().size());
  cuts[1] = 0.5 * d_p;
  s.set_decomposition(std::make_shared<Decomposition>(world(), cuts));
  try {
    s.init();
    FAIL() << "a slab of half a diameter was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thinner than the neighbour cut-off"), std::string::npos)
        << e.what();
  }
}

std::filesystem::path checkpoint_path(const std::string& tag) {
  // One name for every rank (the root's process id), so that all ranks read the root's file.
  const auto pid = static_cast<std::int64_t>(world().sum(static_cast<std::int64_t>(world().is_root() ? ::getpid() : 0)));
  return std::filesystem::temp_directory_path() /
         ("sandflow_dem_mpi_" + tag + "_" + std::to_string(pid) + ".chk");
}

void save(const System& s, const std::filesystem::path& path) {
  io::CheckpointWriter w;
  s.save(w);
  if (world().is_root()) w.write(path);
  world().barrier();
}

TEST(DecomposedGrains, CheckpointsRestartOnAnotherNumberOfRanks) {
  const long N = 700, M = 700;
  System ref;  // one rank, uninterrupted
  falling_bed(ref);
  ref.init();
  ref.run(N + M);

  // N ranks -> the same N ranks: bit for bit; N ranks -> 1 rank; 1 rank -> N ranks.
  System a;
  falling_bed(a);
  a.set_decomposition(slabs());
  a.init();
  a.run(N);
  const auto pa = checkpoint_path("many");
  save(a, pa);
  a.run(M);

  System b;  // the same ranks
  falling_bed(b);
  b.particles().clear();
  b.set_decomposition(slabs());
  b.load(io::CheckpointReader(pa));
  b.run(M);
  System c;  // one rank
  falling_bed(c);
  c.particles().clear();
  c.load(io::CheckpointReader(pa));
  c.run(M);

  System d;  // one rank, then N ranks
  falling_bed(d);
  d.init();
  d.run(N);
  const auto pd = checkpoint_path("one");
  {
    io::CheckpointWriter w;
    d.save(w);
    if (world().is_root()) w.write(pd);
    world().barrier();
  }
  System e;
  falling_bed(e);
  e.particles().clear();
  e.set_decomposition(slabs());
  e.load(io::CheckpointReader(pd));
  e.run(M);
  world().barrier();
  if (world().is_root()) {
    std::filesystem::remove(pa);
    std::filesystem::remove(pd);
  }

  // Same ranks: each rank holds the same grains in the same order, exactly.
  ASSERT_EQ(a.particles().id, b.particles().id);
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vz, b.particles().vz);
  EXPECT_EQ(a.particles().wx, b.particles().wx);
  const Particles ea = a.gathered(), ee = e.gathered();
  EXPECT_EQ(e.global_count(), ref.particles().size());
  EXPECT_EQ(c.particles().size(), ref.particles().size());
  if (world().is_root()) {
    const Mismatch ma = compare(ea, ref.particles()), mc = compare(c.particles(), ref.particles()),
                   me = compare(ee, ref.particles());
    std::printf("[restart on %d ranks] against one rank uninterrupted: N ranks %.3g d / %.3g m/s, "
                "N -> 1 %.3g d / %.3g m/s, 1 -> N %.3g d / %.3g m/s\n",
                world().size(), ma.position, ma.velocity, mc.position, mc.velocity, me.position,
                me.velocity);
    EXPECT_LE(ma.position, tolerance);
    EXPECT_LE(mc.position, tolerance);
    EXPECT_LE(mc.velocity, tolerance);
    EXPECT_LE(me.position, tolerance);
    EXPECT_LE(me.velocity, tolerance);
  }
}

}  // namespace
}  // namespace sandflow
