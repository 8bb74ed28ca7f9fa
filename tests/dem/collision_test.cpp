// Binary collisions against the exact solution of the clamped linear spring-dashpot:
// restitution e and contact duration t_c (docs/dem.md), grain-grain, grain-fixed grain and
// grain-wall; oblique sliding impacts against the Coulomb limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dem_fixtures.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

struct Outcome {
  real e;         // measured restitution
  real duration;  // measured contact duration [s]
};

// Two grains approach head-on along x at +-v0/2 (or one grain hits a fixed grain / the bottom
// wall at v0). dt = t_c / 2000 unless given: contact onset and end fall inside a step, so the
// measured duration is uncertain by one step (5e-4 t_c) and e by O(dt/t_c); both far inside 1 %.
// rho_b: the second grain's density (grain-grain only).
Outcome collide(real e, int target /*0 grain, 1 fixed grain, 2 wall*/, real step = 0,
                real gap = 1e-6, real rho_b = 2500) {
  System s;
  setup(s, paper_material(e), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, target == 2,
        false);
  const real v0 = 0.1;
  const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
  const real mb = m * rho_b / 2500;
  const real meff = target == 0 ? m * mb / (m + mb) : m;
  const real tc = contact_time(s.materials()[0], meff);
  const real dt = step > 0 ? step : tc / 2000;
  s.set_dt(dt);
  s.set_allow_large_dt(step > 0);
  s.set_sort_interval(0);
  Particles& p = s.particles();
  if (target == 2) {
    p.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p, r_p + gap, 5 * d_p}, {0, -v0, 0});
  } else {
    const Kind k = target == 1 ? Kind::fixed : Kind::mobile;
    const real vb = target == 1 ? 0 : -0.5 * v0;
    const real va = target == 1 ? v0 : 0.5 * v0;
    p.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p - r_p - gap, 5 * d_p, 5 * d_p}, {va, 0, 0});
    p.add(2, k, 0, r_p, rho_b, {5 * d_p + r_p + gap, 5 * d_p, 5 * d_p}, {vb, 0, 0});
  }
  s.init();
  long in_contact = 0;
  bool touched = false;
  for (long n = 0; n < 20000; ++n) {
    s.step();
    if (s.contacts() > 0) { ++in_contact; touched = true; }
    else if (touched) break;
  }
  EXPECT_TRUE(touched);
  const Particles& q = s.particles();
  real vrel;
  if (target == 2) vrel = q.vy[0];
  else {
    const std::size_t a = index_of(q, 1), b = index_of(q, 2);
    vrel = q.vx[b] - q.vx[a];
  }
  return {vrel / v0, static_cast<real>(in_contact) * dt};
}

}  // namespace

TEST(DemCollision, RestitutionAndContactTimeGrainGrain) {
  for (real e : {0.3, 0.6, 0.9}) {
    const Outcome o = collide(e, 0);
    const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
    const real tc = contact_time(paper_material(e), 0.5 * m);
    // 1 % as asked of the model; the discretisation error at t_c/2000 is ~1e-3 (see above).
    EXPECT_NEAR(o.e, e, 0.01 * e) << "e = " << e;
    EXPECT_NEAR(o.duration, tc, 0.01 * tc) << "e = " << e;
  }
}

TEST(DemCollision, RestitutionHoldsForFixedGrainsAndWalls) {
  // Damping from the contact's own effective mass (m_eff = m for a fixed grain or a wall)
  // keeps e; a fixed damping rate would give e ~ 0.15 there.
  for (int target : {1, 2}) {
    const Outcome o = collide(0.3, target);
    EXPECT_NEAR(o.e, 0.3, 0.003) << "target " << target;
  }
}

TEST(DemCollision, RestitutionAndContactTimeOfUnequalGrains) {
  // Grains of unequal mass (densities 2500 and 5000 kg/m^3, as quartz against magnetite): the
  // damping from the pair's own m_eff = m_a m_b / (m_a + m_b) keeps e and gives the contact time
  // of that m_eff; the tolerances of the equal-grain test.
  const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
  for (real e : {0.3, 0.9}) {
    const Outcome o = collide(e, 0, 0, 1e-6, 5000);
    const real tc = contact_time(paper_material(e), m * 2 * m / (3 * m));
    EXPECT_NEAR(o.e, e, 0.01 * e) << "e = " << e;
    EXPECT_NEAR(o.duration, tc, 0.01 * tc) << "e = " << e;
  }
}

TEST(DemCollision, PaperGrainContactTime) {
  // The paper's grains: t_c = 6.91e-5 s for the clamped model (6.80e-5 s for the unclamped
  // model the paper quotes); the 1e-6 s step is below t_c / 50 = 1.38e-6 s.
  const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
  const real tc = contact_time(paper_material(), 0.5 * m);
  EXPECT_NEAR(tc, 6.91e-5, 0.01e-5);
  EXPECT_GT(tc / 50, 1e-6);
  // The damping ratio inverts the clamped restitution to round-off.
  for (real e : {0.2, 0.3, 0.6, 0.9, 1.0})
    EXPECT_NEAR(clamped_restitution(damping_ratio(e)), e, 1e-12);
}

TEST(DemCollision, RestitutionAtTheRippleCasesStep) {
  // cases/ripples.toml steps the paper's grains at dt_p = 2e-6 s = t_c / 35 (Table 1: 1e-6 s,
  // t_c / 69). At such steps e of one impact depends on where in a step the contact begins:
  // over 16 onsets spread across a step (the gap), e ranges over 0.289-0.302 at 1e-6 s and
  // 0.282-0.309 at 2e-6 s grain-grain (measured). What a bed feels is the mean over onsets: at
  // Table 1's step it is within 2 % of e = 0.3 (measured 1.5 % below at worst), and the larger
  // step moves it by less than half the spread of single impacts at Table 1's step (measured
  // 0.0005, 0.0044 and 0.0021 for grain, fixed grain and wall, against 0.0065, 0.0046, 0.0049).
  for (int target : {0, 1, 2}) {
    real mean[2], spread[2];
    for (int s = 0; s < 2; ++s) {
      const real dt = s == 0 ? 1e-6 : 2e-6;
      real sum = 0, lo = 1, hi = 0;
      for (int k = 0; k < 16; ++k) {
        const real e = collide(0.3, target, dt, 1e-6 + 0.1 * dt * k / 16).e;
        sum += e, lo = std::min(lo, e), hi = std::max(hi, e);
      }
      mean[s] = sum / 16, spread[s] = 0.5 * (hi - lo);
    }
    EXPECT_NEAR(mean[0], 0.3, 0.006) << "target " << target;
    EXPECT_LT(std::abs(mean[1] - mean[0]), spread[0]) << "target " << target;
  }
}

TEST(DemCollision, ObliqueSlidingImpactObeysCoulomb) {
  // A grain hits a fixed grain with tangential speed 5x the normal speed: it slides through
  // the whole contact, so |F_t| = mu F_n every step and the tangential impulse is mu times the
  // normal impulse. Checked every step with a round-off allowance of 1e-12 relative.
  System s;
  const real mu = 0.4;
  setup(s, paper_material(0.3, mu), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, false,
        false);
  const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
  const real dt = contact_time(s.materials()[0], m) / 2000;
  s.set_dt(dt);
  Particles& p = s.particles();
  const real vn = 0.1, vt = 0.5;
  p.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p - 2 * r_p - 1e-7, 5 * d_p, 5 * d_p}, {vn, 0, vt});
  p.add(2, Kind::fixed, 0, r_p, 2500, {5 * d_p, 5 * d_p, 5 * d_p});
  s.init();
  real Jn = 0, Jt = 0, worst = 0;
  bool touched = false;
  for (long n = 0; n < 20000; ++n) {
    s.step();
    const Particles& q = s.particles();
    const std::size_t a = index_of(q, 1), b = index_of(q, 2);
    if (s.contacts() == 0) {
      if (touched) break;
      continue;
    }
    touched = true;
    real nx = q.x[a] - q.x[b], ny = q.y[a] - q.y[b], nz = q.z[a] - q.z[b];
    const real l = std::sqrt(nx * nx + ny * ny + nz * nz);
    nx /= l; ny /= l; nz /= l;
    const real fn = q.fx[a] * nx + q.fy[a] * ny + q.fz[a] * nz;
    const real tx = q.fx[a] - fn * nx, ty = q.fy[a] - fn * ny, tz = q.fz[a] - fn * nz;
    const real ft = std::sqrt(tx * tx + ty * ty + tz * tz);
    EXPECT_GE(fn, 0);
    EXPECT_LE(ft, mu * fn * (1 + 1e-12) + 1e-300);
    worst = std::max(worst, ft - mu * fn);
    Jn += fn * dt;
    Jt += ft * dt;
  }
  ASSERT_TRUE(touched);
  // Sliding throughout: the impulses' ratio is mu to round-off; 1e-6 allows for the force
  // being sampled at step ends while the normal direction turns slightly.
  EXPECT_NEAR(Jt / Jn, mu, 1e-6 * mu);
}

TEST(DemCollision, ObliqueSlidingImpactOnEachWallObeysCoulomb) {
  // The same impact against each of the six walls (x, y and z, lower and upper): the grain slides
  // through the whole contact, so the tangential force is mu times the normal force every step
  // (1e-12 relative) and the tangential impulse mu times the normal one. The wall's normal does
  // not turn, so the impulses' ratio holds to 1e-9.
  const real mu = 0.4, vn = 0.1, vt = 0.5, L = 10 * d_p;
  for (int axis = 0; axis < 3; ++axis)
    for (real normal : {1.0, -1.0}) {
      System s;
      setup(s, paper_material(0.3, mu), {0, 0, 0}, {L, L, L}, axis != 0, axis != 2,
            axis == 1 && normal > 0, axis == 1 && normal < 0);
      const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
      const real dt = contact_time(s.materials()[0], m) / 2000;
      s.set_dt(dt);
      const int ta = (axis + 1) % 3;  // the sliding direction
      real x[3] = {0.5 * L, 0.5 * L, 0.5 * L}, v[3] = {0, 0, 0};
      x[axis] = normal > 0 ? r_p + 1e-7 : L - r_p - 1e-7;
      v[axis] = -normal * vn;
      v[ta] = vt;
      s.particles().add(1, Kind::mobile, 0, r_p, 2500, {x[0], x[1], x[2]}, {v[0], v[1], v[2]});
      s.init();
      real Jn = 0, Jt = 0;
      bool touched = false;
      for (long n = 0; n < 20000; ++n) {
        s.step();
        const Particles& q = s.particles();
        if (s.contacts() == 0) {
          if (touched) break;
          continue;
        }
        touched = true;
        const real f[3] = {q.fx[0], q.fy[0], q.fz[0]};
        const real fn = normal * f[axis];  // along the normal into the box
        const real ft = std::hypot(f[ta], f[(axis + 2) % 3]);
        ASSERT_GE(fn, 0) << "axis " << axis << ", normal " << normal;
        EXPECT_LE(ft, mu * fn * (1 + 1e-12) + 1e-300) << "axis " << axis << ", normal " << normal;
        Jn += fn * dt;
        Jt += ft * dt;
      }
      ASSERT_TRUE(touched) << "axis " << axis << ", normal " << normal;
      EXPECT_NEAR(Jt / Jn, mu, 1e-9 * mu) << "axis " << axis << ", normal " << normal;
    }
}
