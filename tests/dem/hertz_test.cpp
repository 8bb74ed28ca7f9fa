// [dem] contact_model = "hertz_mindlin" against the exact Hertzian impact: the dimensionless
// impact equation (hertz_impact) against Hertz's closed form, and head-on collisions in the DEM
// over two decades of impact speed against the restitution asked for and t_c ∝ v0^(-1/5).
#include <gtest/gtest.h>

#include <cmath>

#include "dem_fixtures.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

// Softened sand, as DEM runs of sediment use it: Y 5 MPa (quartz: 70 GPa), nu 0.3; a 0.5 mm
// grain pair meets for ~1e-4 s at 0.1 m/s, as the paper's linear springs do.
Material hertz_material(real e, real mu = 0.4) {
  Material m = paper_material(e, mu);
  m.youngs_modulus = 5e6;
  m.poisson_ratio = 0.3;
  return m;
}

struct Outcome {
  real e, duration;
};

// Two grains meet head-on along x at +-v0/2, or one grain hits a fixed grain or the bottom
// wall at v0. dt = t_c / 2000 of the exact solution: onset and end fall inside a step, so the
// duration is uncertain by one step (5e-4 t_c) and e by O(dt / t_c).
// size: the second grain's radius over the first's (grain and fixed grain).
Outcome collide(real e, real v0, int target /*0 grain, 1 fixed grain, 2 wall*/, real size = 1) {
  System s;
  const Material mat = hertz_material(e);
  setup(s, mat, {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, target == 2, false);
  DemParams p = s.params();
  p.contact_model = ContactModel::hertz_mindlin;
  p.impact_speed = v0;
  s.set_params(p);
  const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p, mb = m * size * size * size;
  const real rb = size * r_p;
  const real meff = target == 0 ? m * mb / (m + mb) : m, reff = target == 2 ? r_p : r_p * rb / (r_p + rb);
  const real tc = hertz_contact_time(hertz_damping(e), 4.0 / 3.0 * effective_youngs(mat, mat),
                                     reff, meff, v0);
  s.set_dt(tc / 2000);
  s.set_sort_interval(0);
  const real gap = 1e-3 * v0 * tc;  // touch within the first steps
  Particles& q = s.particles();
  if (target == 2) {
    q.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p, r_p + gap, 5 * d_p}, {0, -v0, 0});
  } else {
    const Kind k = target == 1 ? Kind::fixed : Kind::mobile;
    const real vb = target == 1 ? 0 : -0.5 * v0, va = target == 1 ? v0 : 0.5 * v0;
    q.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p - r_p - gap, 5 * d_p, 5 * d_p}, {va, 0, 0});
    q.add(2, k, 0, rb, 2500, {5 * d_p + rb + gap, 5 * d_p, 5 * d_p}, {vb, 0, 0});
  }
  s.init();
  long in_contact = 0;
  bool touched = false;
  for (long n = 0; n < 40000; ++n) {
    s.step();
    if (s.contacts() > 0) ++in_contact, touched = true;
    else if (touched) break;
  }
  EXPECT_TRUE(touched);
  real vrel;
  if (target == 2) vrel = q.vy[0];
  else vrel = q.vx[index_of(q, 2)] - q.vx[index_of(q, 1)];
  return {vrel / v0, static_cast<real>(in_contact) * s.dt() / tc};
}

}  // namespace

TEST(DemHertz, ElasticImpactIsHertzs) {
  // tau(0) = 2 x_max (2/5) B(2/5, 1/2), x_max = (5/4)^(2/5) (energy: x_max^(5/2) = 5/4), i.e.
  // Hertz's t_c = 2.8683 (m_eff^2 / (R* Y*^2 v0))^(1/5); the integrator's step gives ~1e-10.
  const real beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const HertzImpact h = hertz_impact(0);
  EXPECT_NEAR(h.duration, 2 * std::pow(1.25, 0.4) * 0.4 * beta, 1e-8);
  EXPECT_NEAR(h.restitution, 1, 1e-8);
  // hertz_damping inverts hertz_impact (to its bisection's 1e-10), and e falls with alpha.
  for (real e : {0.2, 0.3, 0.6, 0.9}) EXPECT_NEAR(hertz_impact(hertz_damping(e)).restitution, e, 1e-8);
  EXPECT_GT(hertz_damping(0.3), hertz_damping(0.6));
}

TEST(DemHertz, RestitutionAndContactTimeOverTwoDecadesOfSpeed) {
  // Tsuji's damping keeps e at every impact speed, and t_c follows the exact solution; 1 % as
  // the linear model's collision test asks (the discretisation error is ~1e-3).
  for (real e : {0.3, 0.9}) {
    real tc_lo = 0, tc_hi = 0;
    for (real v0 : {0.01, 0.1, 1.0}) {
      const Outcome o = collide(e, v0, 0);
      EXPECT_NEAR(o.e, e, 0.01 * e) << "e = " << e << ", v0 = " << v0;
      EXPECT_NEAR(o.duration, 1, 0.01) << "e = " << e << ", v0 = " << v0;
      const real m = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;
      const Material mat = hertz_material(e);
      const real tc = o.duration * hertz_contact_time(hertz_damping(e), 4.0 / 3.0 * effective_youngs(mat, mat),
                                                      0.5 * r_p, 0.5 * m, v0);
      (v0 == 0.01 ? tc_lo : tc_hi) = tc;
    }
    // The measured exponent over two decades: -1/5 (a linear spring would give 0).
    EXPECT_NEAR(std::log(tc_hi / tc_lo) / std::log(100.0), -0.2, 0.005) << "e = " << e;
  }
}

TEST(DemHertz, RestitutionHoldsForFixedGrainsAndWalls) {
  // m_eff = m, and against the flat wall R* = r: e is kept, t_c is the exact one.
  for (int target : {1, 2}) {
    const Outcome o = collide(0.3, 0.1, target);
    EXPECT_NEAR(o.e, 0.3, 0.003) << "target " << target;
    EXPECT_NEAR(o.duration, 1, 0.01) << "target " << target;
  }
}

TEST(DemHertz, UnequalGrainsMeetWithTheirOwnRadiusAndMass) {
  // A grain against one twice its size (mobile and fixed): R* = r_a r_b / (r_a + r_b) = 2r/3 and
  // m_eff from both masses, so e and t_c are still the exact ones. With equal grains R* = r/2
  // cannot tell the harmonic form from, say, (r_a + r_b) / 4; here that would be 2.3 % off in t_c.
  for (int target : {0, 1}) {
    const Outcome o = collide(0.3, 0.1, target, 2.0);
    EXPECT_NEAR(o.e, 0.3, 0.003) << "target " << target;
    EXPECT_NEAR(o.duration, 1, 0.01) << "target " << target;
  }
}

TEST(DemHertz, EnergyIsConservedThroughAnUndampedImpact) {
  // e = 1, a 45-degree impact without friction: kinetic plus elastic energy (2/5 k_n(delta)
  // delta^2, diagnostics) stays constant through the contact; velocity Verlet at t_c / 2000
  // keeps it to ~1e-6. Half the stored energy wrong (1/2 for 2/5) would be 25 % at the turn.
  System s;
  setup(s, hertz_material(1.0, 0.0), {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, false, false);
  DemParams p = s.params();
  p.contact_model = ContactModel::hertz_mindlin;
  s.set_params(p);
  s.set_dt(1e-7);
  Particles& q = s.particles();
  q.add(1, Kind::mobile, 0, r_p, 2500, {4 * d_p, 5 * d_p, 5 * d_p}, {0.1, 0, 0.1});
  q.add(2, Kind::mobile, 0, r_p, 2500, {4 * d_p + 2 * r_p + 1e-7, 5 * d_p, 5 * d_p}, {0, 0, 0});
  s.init();
  const auto energy = [&] {
    const auto d = s.diagnostics();
    return d.kinetic_translational + d.kinetic_rotational + d.elastic;
  };
  const real e0 = energy();
  real worst = 0, stored = 0;
  for (int n = 0; n < 3000; ++n) {
    s.step();
    worst = std::max(worst, std::abs(energy() - e0) / e0);
    stored = std::max(stored, s.diagnostics().elastic / e0);
  }
  EXPECT_GT(stored, 0.2);  // the contact happened and stored a good part of the energy
  EXPECT_LT(worst, 1e-5);
}
