// Sleeping grains ([dem] sleep): a bed at rest falls asleep and skips its contacts without
// moving, wakes where it is struck or pushed, and sleeping keeps the step's determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "config/config.hpp"
#include "dem_fixtures.hpp"
#include "io/checkpoint.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

constexpr int side = 8, layers = 6;
constexpr real g = 9.81;

std::string bed_config(bool sleep) {
  std::string c = "[dem]\ndt = 1e-6\nsort_interval = 200\ngravity = [0.0, -9.81, 0.0]\n";
  if (sleep) c += "sleep = true\n";
  return c + "[material]\nk_n = 200.0\n[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [0.004, 0.008, 0.004]\n";
}

// 6 layers of 8 x 8 grains, each in the pockets of the layer below (a square lattice of
// spacing d_p: layer j at y = r + j d_p / sqrt 2, every other one shifted by d_p / 2), on a
// fixed layer; periodic in x and z. Every mobile grain starts with a random velocity of up to
// 1 cm/s, so that the bed first rattles, then settles.
void pocket_bed(System& s, Config& cfg) {
  s.set_from_config(cfg);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> u(-0.01, 0.01);
  long id = 0;
  for (int j = 0; j <= layers; ++j) {
    const real shift = j % 2 ? 0.5 : 0.0;
    for (int i = 0; i < side; ++i)
      for (int k = 0; k < side; ++k)
        s.particles().add(id++, j == 0 ? Kind::fixed : Kind::mobile, 0, r_p, 2500,
                          {(i + 0.25 + shift) * d_p, r_p + j * d_p / std::sqrt(2.0),
                           (k + 0.25 + shift) * d_p},
                          j == 0 ? Vec3{} : Vec3{u(rng), u(rng), u(rng)});
  }
}

void pocket_bed(System& s, bool sleep) {
  Config c = Config::from_string(bed_config(sleep), "case.toml");
  pocket_bed(s, c);
}

real max_distance(const Particles& a, const Particles& b) {
  real worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t k = index_of(b, a.id[i]);
    worst = std::max(worst, std::hypot(a.x[i] - b.x[k], a.y[i] - b.y[k], a.z[i] - b.z[k]));
  }
  return worst;
}

std::filesystem::path temp_checkpoint(const char* tag) {
  return std::filesystem::temp_directory_path() /
         (std::string("sandflow_sleep_") + tag + std::to_string(::getpid()) + ".chk");
}

// The bed of `from` continued in a new System, with or without sleeping: restarted from its
// checkpoint, as `sandflow restart` would.
void continue_bed(const System& from, System& to, bool sleep) {
  const auto path = temp_checkpoint("copy");
  {
    io::CheckpointWriter w;
    from.save(w);
    w.write(path);
  }
  Config c = Config::from_string(bed_config(sleep), "case.toml");
  to.set_from_config(c);
  to.load(io::CheckpointReader(path));
  std::filesystem::remove(path);
}

constexpr long settle_steps = 10000;  // 10 ms: the bed falls asleep at 3-3.5 ms

}  // namespace

TEST(DemSleep, SettledBedSleepsWhereTheAwakeBedRests) {
  // After 10 ms the rattling has died out. With sleeping every mobile grain sleeps and every
  // group of the list is skipped; the bed rests where the awake bed rests, within 1e-3 d_p
  // (a sleeper stops at |v| < 0.01 sqrt(g d) = 0.7 mm/s: what the awake bed still moves after
  // that is far below a micron), with the same contacts.
  System awake, asleep;
  pocket_bed(awake, false);
  pocket_bed(asleep, true);
  for (System* s : {&awake, &asleep}) {
    s->init();
    s->run(settle_steps);
  }
  const Diagnostics d = asleep.diagnostics();
  EXPECT_EQ(d.mobile, static_cast<std::size_t>(side * side * layers));
  EXPECT_EQ(d.sleeping, d.mobile);
  EXPECT_EQ(asleep.skipped_groups(), asleep.neighbours().groups());
  EXPECT_EQ(d.kinetic_translational, 0.0);
  EXPECT_EQ(awake.diagnostics().sleeping, 0u);
  EXPECT_LT(max_distance(awake.particles(), asleep.particles()), 1e-3 * d_p);
  // The skipped groups' tallies are the contacts a full pass counts (init passes them all);
  // against the awake bed a few of the 2000 contacts, touching by nanometres, differ.
  System recount;
  continue_bed(asleep, recount, true);
  recount.init();
  EXPECT_EQ(asleep.contacts(), recount.contacts());
  EXPECT_NEAR(static_cast<real>(asleep.contacts()), static_cast<real>(awake.contacts()),
              0.005 * awake.contacts());
  // Asleep, nothing moves: 1000 more steps leave the grains exactly where they were.
  const Particles before = asleep.particles();
  asleep.run(1000);
  EXPECT_EQ(before.x, asleep.particles().x);
  EXPECT_EQ(before.y, asleep.particles().y);
}

TEST(DemSleep, DroppedGrainReboundsAsOnAnAwakeBed) {
  // A grain dropped at 0.2 m/s into a pocket of the top layer, once onto the sleeping bed and
  // once onto the same bed awake. The struck sleepers wake within a step or two of the impact
  // (their net force passes 0.1 m g at once), so the rebound speed agrees within 1 % (measured:
  // 0.02685 m/s on both, 6e-5 apart; frozen pocket grains, unwoken, give 0.0328). The
  // impact's stress wave (a peak force of hundreds of m g) then wakes much of this small bed.
  System settled;
  pocket_bed(settled, true);
  settled.init();
  settled.run(settle_steps);
  ASSERT_EQ(settled.diagnostics().sleeping, settled.diagnostics().mobile);
  real rebound[2] = {0, 0};
  std::size_t woken[2] = {0, 0};
  for (const bool sleep : {false, true}) {
    System s;
    continue_bed(settled, s, sleep);
    real top = 0;
    for (real y : s.particles().y) top = std::max(top, y);
    // Above a pocket of the top layer (layer 6 is unshifted: a pocket at (i + 0.75, k + 0.75)).
    s.particles().add(9999, Kind::mobile, 0, r_p, 2500,
                      {3.75 * d_p, top + d_p / std::sqrt(2.0) + 0.05 * d_p, 3.75 * d_p},
                      {0, -0.2, 0});
    s.init();
    const std::size_t before = s.diagnostics().sleeping;
    real best = -1;
    for (int k = 0; k < 20; ++k) {  // 0.4 ms (contact time 0.13 ms), in runs of 20 steps
      s.run(20);
      const std::size_t i = index_of(s.particles(), 9999);
      best = std::max(best, s.particles().vy[i]);
    }
    rebound[sleep] = best;
    woken[sleep] = before - s.diagnostics().sleeping;
  }
  EXPECT_GT(rebound[0], 0.02);  // it does rebound (e = 0.3 on a bed that gives a little)
  EXPECT_NEAR(rebound[1], rebound[0], 0.01 * rebound[0]);
  EXPECT_GE(woken[1], 4u);  // the four grains of the pocket at least
}

TEST(DemSleep, ExternalForceWakesASleeperAboveTheThreshold) {
  // A top grain of the sleeping bed lifted by an external (fluid) force: at 0.05 m g, below
  // wake_force = 0.1, it sleeps on and does not move at all; at 3 m g it wakes at the next run
  // and rises out of its pocket.
  System settled;
  pocket_bed(settled, true);
  settled.init();
  settled.run(settle_steps);
  ASSERT_EQ(settled.diagnostics().sleeping, settled.diagnostics().mobile);
  for (const real push : {0.05, 3.0}) {
    SCOPED_TRACE(::testing::Message() << "push " << push << " m g");
    System s;
    continue_bed(settled, s, true);
    const long top_id = (side * side) * layers + 3 * side + 3;  // a grain of layer 6
    std::size_t i = index_of(s.particles(), top_id);
    const real y0 = s.particles().y[i];
    s.withdraw_external();
    s.particles().fey[i] = push * s.particles().mass[i] * g;
    s.restore_external();
    s.run(2000);
    i = index_of(s.particles(), top_id);
    if (push < 0.1) {
      EXPECT_GE(s.particles().rest[i], 200);
      EXPECT_EQ(s.particles().y[i], y0);
    } else {
      EXPECT_LT(s.particles().rest[i], 200);
      EXPECT_GT(s.particles().y[i] - y0, 0.01 * d_p);
    }
  }
}

TEST(DemSleep, AMovingGrainWakesWhatItTouchesHoweverGently) {
  // A grain laid on top of a sleeping top grain, overlapping by 5e-11 m (a force of 0.006 m g,
  // far below wake_force): sliding across it at 2 mm/s (above sleep_speed sqrt(g d) = 0.7 mm/s)
  // it wakes the sleeper at its first step, where the net force is still 0.02 m g; laid at
  // rest, it leaves the sleeper asleep over those steps. (Sliding slower, at 0.1 mm/s, its
  // tangential dashpot alone pushes with 0.16 m g, and that wakes the sleeper by force.)
  System settled;
  pocket_bed(settled, true);
  settled.init();
  settled.run(settle_steps);
  ASSERT_EQ(settled.diagnostics().sleeping, settled.diagnostics().mobile);
  const long top_id = (side * side) * layers + 3 * side + 3;
  for (const real speed : {0.002, 0.0}) {
    SCOPED_TRACE(::testing::Message() << "speed " << speed << " m/s");
    System s;
    continue_bed(settled, s, true);
    const std::size_t i = index_of(s.particles(), top_id);
    const Vec3 at{s.particles().x[i], s.particles().y[i] + d_p * (1 - 1e-7), s.particles().z[i]};
    s.particles().add(9999, Kind::mobile, 0, r_p, 2500, at, {speed, 0, 0});
    s.init();
    s.run(2);
    const std::size_t k = index_of(s.particles(), top_id);
    if (speed > 0.001) EXPECT_LT(s.particles().rest[k], 200);  // awake (counting again)
    else EXPECT_GE(s.particles().rest[k], 200);
  }
}

TEST(DemSleep, RunOfNStepsIsNCallsOfStepWithSleeping) {
  // Through the settling, while grains fall asleep and wake: the fused steps of run(N) and N
  // calls of step() (closing into the structure of arrays) agree to the bit.
  System together, apart;
  for (System* s : {&together, &apart}) {
    pocket_bed(*s, true);
    s->init();
    s->run(2900);
  }
  ASSERT_LT(together.diagnostics().sleeping, together.diagnostics().mobile / 2);
  const long N = 600;
  together.run(N);
  for (long n = 0; n < N; ++n) apart.step();
  EXPECT_GT(together.diagnostics().sleeping, together.diagnostics().mobile / 2);
  EXPECT_EQ(together.rebuilds(), apart.rebuilds());
  EXPECT_EQ(together.contacts(), apart.contacts());
  expect_identical(together.particles(), apart.particles());
}

TEST(DemSleep, RestartIsBitForBitWithSleeping) {
  // 2N steps versus N, checkpoint, restart, N: the rest counters and the skipped groups'
  // tallies are in the checkpoint, so the restarted run skips what the run skipped.
  const long N = 3000;  // the checkpoint as the bed falls asleep
  System full, first;
  pocket_bed(full, true);
  pocket_bed(first, true);
  full.init();
  full.run(2 * N);
  first.init();
  first.run(N);
  ASSERT_GT(first.diagnostics().sleeping, 0u);
  System second;
  continue_bed(first, second, true);
  second.run(N);
  EXPECT_GT(full.skipped_groups(), full.neighbours().groups() / 2);
  EXPECT_EQ(second.time(), full.time());
  EXPECT_EQ(second.contacts(), full.contacts());
  EXPECT_EQ(second.skipped_groups(), full.skipped_groups());
  expect_identical(full.particles(), second.particles());
}

TEST(DemSleep, ConfigKeysAreCheckedAndOffWakesEveryGrain) {
  const auto error_of = [](const std::string& extra) {
    try {
      Config c = Config::from_string("[dem]\n" + extra + "[domain]\nlo = [0, 0, 0]\nhi = [0.004, 0.004, 0.004]\n");
      System s;
      s.set_from_config(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("sleep_steps = 10\n").find("[dem] sleep_steps"), std::string::npos);
  EXPECT_NE(error_of("sleep = true\nsleep_force = 0.2\n").find("[dem] wake_force"), std::string::npos);
  EXPECT_NE(error_of("sleep = true\nsleep_steps = 70000\n").find("[dem] sleep_steps"), std::string::npos);
  EXPECT_NE(error_of("sleep = true\nsleep_speed = 0\n").find("[dem] sleep_speed"), std::string::npos);
  EXPECT_EQ(error_of("sleep = true\nsleep_steps = 10\nwake_force = 0.3\n"), "");
  // A sleeping bed restarted without sleeping: every grain awake, and it moves again.
  System settled;
  pocket_bed(settled, true);
  settled.init();
  settled.run(settle_steps);
  System s;
  continue_bed(settled, s, false);
  s.run(10);
  EXPECT_EQ(s.diagnostics().sleeping, 0u);
  EXPECT_GT(s.diagnostics().kinetic_translational, 0.0);
}
