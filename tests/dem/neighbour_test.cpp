// The neighbour list against brute force, with periodic boundaries and re-sorting; contact
// history across rebuilds, re-sorts and periodic wraps.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "dem_fixtures.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

using PairSet = std::set<std::pair<std::int64_t, std::int64_t>>;

// Minimum-image distance between grains a and b.
real distance(const System& s, std::size_t a, std::size_t b) {
  const Particles& p = s.particles();
  const Vec3 L = s.domain().length();
  real dx = p.x[a] - p.x[b], dy = p.y[a] - p.y[b], dz = p.z[a] - p.z[b];
  if (s.domain().periodic_x) dx -= L.x * std::round(dx / L.x);
  if (s.domain().periodic_z) dz -= L.z * std::round(dz / L.z);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Pairs closer than r_a + r_b + extra, fixed-fixed left out, by brute force over all pairs.
PairSet brute_force(const System& s, real extra) {
  const Particles& p = s.particles();
  PairSet out;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      if (p.is_fixed(a) && p.is_fixed(b)) continue;
      if (distance(s, a, b) < p.radius[a] + p.radius[b] + extra)
        out.insert(std::minmax(p.id[a], p.id[b]));
    }
  return out;
}

// The pairs of the full list, each checked to appear once per mobile grain of the pair (both
// rows for two mobile grains, the mobile one's row for a mobile-fixed pair, never in a fixed
// grain's row), and the padding of every row to hold the row's own grain.
PairSet listed(const System& s) {
  const Particles& p = s.particles();
  const NeighbourList& nl = s.neighbours();
  std::map<std::pair<std::int64_t, std::int64_t>, int> seen;
  for (std::size_t i = 0; i < nl.rows(); ++i) {
    if (p.is_fixed(i)) EXPECT_EQ(nl.length[i], 0u) << "a fixed grain has a row";
    for (std::size_t m = 0; m < nl.group_length[i / nl.lanes()]; ++m) {
      const std::uint32_t j = nl.nbr[nl.slot(i, m)];
      if (m >= nl.length[i]) {
        EXPECT_EQ(j, i) << "padding";
        continue;
      }
      ++seen[std::minmax(p.id[i], p.id[j])];
    }
  }
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < p.size(); ++i) index[p.id[i]] = i;
  PairSet out;
  for (const auto& [pr, count] : seen) {
    const int mobile = !p.is_fixed(index[pr.first]) + !p.is_fixed(index[pr.second]);
    EXPECT_EQ(count, mobile) << "pair (" << pr.first << ", " << pr.second << ") listed " << count
                             << " times";
    out.insert(pr);
  }
  return out;
}

}  // namespace

TEST(DemNeighbours, ListEqualsBruteForceWithPeriodicBoundaries) {
  // 1500 polydisperse grains at random (overlapping) positions, some fixed, in a box periodic
  // in x and z: the list is exactly the brute-force set of pairs within r_i + r_j + skin; after
  // random displacements below skin/2 (no rebuild) it still holds every pair in contact; after
  // a rebuild triggered by a larger move (grains leave the box and are wrapped) it is again
  // the brute-force set.
  System s;
  setup(s, paper_material(), {0, 0, 0}, {8 * d_p, 6 * d_p, 7 * d_p}, true, true, true, false);
  s.set_sort_interval(1);
  s.set_dt(5e-7);  // below t_c/50 of the smallest grains
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<real> u(0, 1);
  Particles& p = s.particles();
  for (int i = 0; i < 1500; ++i)
    p.add(100 + 7 * i, u(rng) < 0.2 ? Kind::fixed : Kind::mobile, 0, r_p * (0.7 + 0.6 * u(rng)),
          2500, {8 * d_p * u(rng), 6 * d_p * u(rng), 7 * d_p * u(rng)});
  s.init();
  real rmax = 0;
  for (real r : p.radius) rmax = std::max(rmax, r);
  const real skin = s.params().skin * 2 * rmax;
  EXPECT_EQ(listed(s), brute_force(s, skin));

  // Move every mobile grain by up to 0.49 skin/2 without rebuilding: the list must still
  // hold every pair in contact.
  Particles& q = s.particles();
  std::uniform_real_distribution<real> dirn(-1, 1);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.is_fixed(i)) continue;
    Vec3 v{dirn(rng), dirn(rng), dirn(rng)};
    v = v * (0.49 * skin * u(rng) / norm(v));
    q.x[i] += v.x;
    q.y[i] += v.y;
    q.z[i] += v.z;
  }
  const PairSet in_list = listed(s);
  for (const auto& pr : brute_force(s, 0)) EXPECT_TRUE(in_list.count(pr)) << pr.first << " " << pr.second;

  // Larger moves (up to 3 d, across the periodic faces), then re-initialise: wrapped and
  // rebuilt, the list is the brute-force set again.
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.is_fixed(i)) continue;
    q.x[i] += 3 * d_p * dirn(rng);
    q.z[i] += 3 * d_p * dirn(rng);
  }
  s.init();
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_GE(q.x[i], 0);
    EXPECT_LT(q.x[i], 8 * d_p);
    EXPECT_GE(q.z[i], 0);
    EXPECT_LT(q.z[i], 7 * d_p);
  }
  EXPECT_EQ(listed(s), brute_force(s, skin));
}

namespace {

// Two grains in a long sliding contact, both moving at 5 m/s along x so that the list is
// rebuilt (and the grains re-sorted) several times during the contact; started at x0.
std::vector<std::array<real, 6>> sliding_pair(real x0) {
  System s;
  setup(s, paper_material(0.3, 0.4), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, false,
        false);
  s.set_dt(2e-8);
  s.set_sort_interval(1);
  Particles& p = s.particles();
  // Overlapping slightly, approaching slowly in y, sliding in z, spinning: the tangential
  // spring loads, sticks and slips.
  p.add(1, Kind::mobile, 0, r_p, 2500, {x0, 5 * d_p, 5 * d_p}, {5.0, 0.05, 0.02});
  p.add(2, Kind::mobile, 0, r_p, 2500, {x0, 5 * d_p + 2 * r_p - 1e-6, 5 * d_p}, {5.0, -0.05, -0.02});
  p.wx[0] = 30;
  s.init();
  std::vector<std::array<real, 6>> f;
  for (int n = 0; n < 1500; ++n) {
    s.step();
    const Particles& q = s.particles();
    const std::size_t a = index_of(q, 1);
    f.push_back({q.fx[a], q.fy[a], q.fz[a], q.tx[a], q.ty[a], q.tz[a]});
  }
  EXPECT_GE(s.rebuilds(), 3);
  EXPECT_GT(s.contacts(), 0u);  // still in contact: the history is in use throughout
  // The spring, looked up by id pair, is loaded and antisymmetric in the pair's order.
  const Vec3 h12 = s.tangential_history(1, 2), h21 = s.tangential_history(2, 1);
  EXPECT_GT(norm(h12), 0);
  EXPECT_EQ(h12.x, -h21.x);
  EXPECT_EQ(h12.z, -h21.z);
  return f;
}

}  // namespace

TEST(DemNeighbours, HistorySurvivesRebuildsAndPeriodicWraps) {
  // The pair starts 0.05 d before the periodic face at x = 10 d and crosses it (150 um in
  // 30 us): the forces equal those of the same pair far from the face. Positions differ only by
  // round-off of the shift (1e-16 m on 2.5e-3 m), so forces agree to ~1e-9 relative; 1e-7 of
  // the largest force allows for the stick-slip switch amplifying it.
  const auto near = sliding_pair(10 * d_p - 0.05 * d_p);
  const auto away = sliding_pair(4 * d_p);
  real fmax = 0, tmax = 0;
  for (const auto& f : away) {
    for (int c = 0; c < 3; ++c) fmax = std::max(fmax, std::abs(f[c]));
    for (int c = 3; c < 6; ++c) tmax = std::max(tmax, std::abs(f[c]));
  }
  ASSERT_GT(fmax, 0);
  ASSERT_GT(tmax, 0);
  for (std::size_t n = 0; n < near.size(); ++n) {
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(near[n][c], away[n][c], 1e-7 * fmax) << n;
    for (int c = 3; c < 6; ++c) ASSERT_NEAR(near[n][c], away[n][c], 1e-7 * tmax) << n;
  }
}

TEST(DemNeighbours, ContactThatReopensBetweenRebuildsStartsFromAZeroSpring) {
  // A spring is forgotten when its contact opens, and the kernel then skips the rows whose
  // springs it knows to be zero; a contact that closes again before the next rebuild must start
  // from zero, as a new one does. A sliding pair loads its spring and separates by 0.01 d (the
  // list keeps it: skin 0.1 d); a fresh system takes over that open state; both pairs close again
  // at the same place and must then give the same bits.
  const auto pair = [](System& s) {
    setup(s, paper_material(0.3, 0.4), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true,
          false, false);
    s.set_dt(2e-8);
    Particles& p = s.particles();
    p.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p, 5 * d_p, 5 * d_p}, {0, 0, 0.02});
    p.add(2, Kind::mobile, 0, r_p, 2500, {5 * d_p, 5 * d_p + 2 * r_p - 1e-6, 5 * d_p},
          {0, 0, -0.02});
  };
  System s;
  pair(s);
  s.init();
  s.run(200);
  ASSERT_GT(norm(s.tangential_history(1, 2)), 0) << "the spring has loaded";
  Particles& p = s.particles();
  const real y_closed = p.y[index_of(p, 2)];
  p.y[index_of(p, 2)] += 0.01 * d_p;  // open
  s.run(1);
  EXPECT_EQ(norm(s.tangential_history(1, 2)), 0) << "an open contact forgets its spring";
  System fresh;
  pair(fresh);
  Particles& f = fresh.particles();
  for (std::int64_t id : {1, 2}) {
    const std::size_t k = index_of(f, id), from = index_of(p, id);
    f.x[k] = p.x[from]; f.y[k] = p.y[from]; f.z[k] = p.z[from];
    f.vx[k] = p.vx[from]; f.vy[k] = p.vy[from]; f.vz[k] = p.vz[from];
    f.wx[k] = p.wx[from]; f.wy[k] = p.wy[from]; f.wz[k] = p.wz[from];
  }
  fresh.init();
  const long rebuilds = s.rebuilds();
  p.y[index_of(p, 2)] = y_closed;  // closed again
  f.y[index_of(f, 2)] = y_closed;
  for (int n = 0; n < 20; ++n) {
    s.step();
    fresh.step();
  }
  ASSERT_EQ(s.rebuilds(), rebuilds) << "the contact must close again within one list";
  const std::size_t i = index_of(p, 1), j = index_of(f, 1);
  EXPECT_GT(norm(s.tangential_history(1, 2)), 0);
  EXPECT_EQ(p.fz[i], f.fz[j]) << "the spring after reopening starts from zero";
  EXPECT_EQ(p.fy[i], f.fy[j]);
  EXPECT_EQ(p.tx[i], f.tx[j]);
  EXPECT_EQ(p.z[i], f.z[j]);
}

TEST(DemNeighbours, ReleasedFixedGrainTakesItsSpringsFromItsPartners) {
  // A fixed grain has no row: its contacts' springs live in its mobile partners' rows. Made
  // mobile (as a release does) and re-initialised, its new row must take each spring, opposite,
  // from the partner's previous row; Newton's third law to the bit then holds for the pair's
  // forces, which a missing or unreversed spring breaks.
  System s;
  setup(s, paper_material(0.3, 0.4), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, false,
        false);
  s.set_dt(2e-8);
  Particles& p = s.particles();
  p.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p, 5 * d_p, 5 * d_p}, {0, 0, 0.02});
  p.add(2, Kind::fixed, 0, r_p, 2500, {5 * d_p, 5 * d_p + 2 * r_p - 1e-6, 5 * d_p});
  s.init();
  s.run(200);
  const Vec3 h = s.tangential_history(1, 2);
  ASSERT_GT(norm(h), 0) << "the spring has loaded";
  p.kind[index_of(p, 2)] = static_cast<std::uint8_t>(Kind::mobile);
  s.init();
  const Vec3 kept = s.tangential_history(1, 2);
  EXPECT_EQ(kept.x, h.x);
  EXPECT_EQ(kept.z, h.z);
  for (int n = 0; n < 20; ++n) {
    s.step();
    const std::size_t a = index_of(p, 1), b = index_of(p, 2);
    ASSERT_EQ(p.fx[a], -p.fx[b]) << n;
    ASSERT_EQ(p.fz[a], -p.fz[b]) << n;
    ASSERT_NE(p.fz[a], 0) << n;
  }
}
