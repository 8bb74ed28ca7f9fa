// Whole-motion checks: a sliding sphere ends rolling at 5/7 v0; an elastic, frictionless gas
// conserves energy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem_fixtures.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

TEST(DemMotion, SlidingSphereEndsRollingAtFiveSevenths) {
  // A solid sphere launched without spin on a plane: friction decelerates it and spins it up
  // until the contact point sticks, at v = 5/7 v0 (angular momentum about the contact point is
  // conserved). The tangential spring then oscillates, damped by the tangential dashpot; after
  // 25 ms (3.4x the sliding time 2 v0 / (7 mu g)) the residual is far below the 1 % allowed.
  System s;
  setup(s, paper_material(), {0, 0, 0}, {20 * d_p, 10 * d_p, 10 * d_p}, true, true, true, false,
        {0, -9.81, 0});
  s.set_dt(1e-6);
  const real v0 = 0.1;
  s.particles().add(1, Kind::mobile, 0, r_p, 2500, {2 * d_p, r_p, 5 * d_p}, {v0, 0, 0});
  s.init();
  s.run(25000);
  const Particles& p = s.particles();
  EXPECT_NEAR(p.vx[0], 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  // Rolling without slip: w_z r = -v_x.
  EXPECT_NEAR(-p.wz[0] * r_p, p.vx[0], 0.01 * p.vx[0]);
}

TEST(DemMotion, ElasticGasConservesEnergy) {
  // 216 grains, e = 1 (no damping), mu = 0 (no tangential force), no gravity, in a periodic
  // box closed by walls in y, at solid fraction 0.1 with speeds ~0.3 m/s: every grain collides
  // about 15 times over 1e5 steps of dt = t_c/50. Velocity Verlet does not conserve energy
  // exactly at the kink of the contact force (onset/end inside a step); the measured relative
  // drift is 2.0e-4; the bound 1e-3 leaves a factor of 5.
  System s;
  const real L = 12 * d_p;
  setup(s, paper_material(1.0, 0.0), {0, 0, 0}, {L, L, L}, true, true, true, true);
  const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
  s.set_dt(contact_time(s.materials()[0], 0.5 * m) / 50);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<real> u(-1, 1);
  long id = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        s.particles().add(id++, Kind::mobile, 0, r_p, 2500,
                          {(i + 0.5) * 2 * d_p, (j + 0.5) * 2 * d_p, (k + 0.5) * 2 * d_p},
                          {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)});
  s.init();
  const auto energy = [&s] {
    const Diagnostics d = s.diagnostics();
    return d.kinetic_translational + d.kinetic_rotational + d.elastic;
  };
  const real e0 = energy();
  real worst = 0;
  for (int block = 0; block < 100; ++block) {
    s.run(1000);
    worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(s.rebuilds(), 1);
  // mu = 0: no grain spins up.
  EXPECT_EQ(s.diagnostics().kinetic_rotational, 0);
}

TEST(DemMotion, WallsCanChangeBetweenInits) {
  // Bed preparation settles with one set of walls and continues with another: the wall
  // springs are reset when the walls change, and a grain resting on the bottom stays put
  // (its static overlap is m g / k_n = 8e-9 m; 1e-9 m allows for the settling transient).
  System s;
  setup(s, paper_material(), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, true, true,
        {0, -9.81, 0});
  s.particles().add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p, r_p, 5 * d_p});
  s.init();
  s.run(2000);
  const real y0 = s.particles().y[0];
  Domain d = s.domain();
  d.wall_top = false;
  d.periodic_x = false;  // two x walls instead
  s.set_domain(d);
  s.init();
  s.run(2000);
  EXPECT_NEAR(s.particles().y[0], y0, 1e-9);
  EXPECT_NEAR(s.particles().x[0], 5 * d_p, 1e-9);
  EXPECT_EQ(s.contacts(), 1u);
}
