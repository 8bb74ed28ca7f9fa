#pragma once
// Small set-ups shared by the DEM tests: the paper's grains (d 0.5 mm, rho 2500, k_n 200 N/m,
// e 0.3, mu 0.4) in a box.
#include <gtest/gtest.h>

#include "dem/system.hpp"

namespace sandflow::dem::testing {

inline constexpr real d_p = 0.5e-3;
inline constexpr real r_p = 0.5 * d_p;

inline Material paper_material(real e = 0.3, real mu = 0.4) {
  Material m;
  m.density = 2500;
  m.k_n = 200;
  m.k_t = 2.0 / 7.0 * 200;
  m.restitution = e;
  m.friction = mu;
  m.tangential_damping = 0.5;
  return m;
}

/// A System with one material, the given box and flags, no gravity unless asked.
inline void setup(System& s, const Material& m, Vec3 lo, Vec3 hi, bool px, bool pz, bool bottom,
                  bool top, Vec3 g = {0, 0, 0}) {
  s.materials().clear();
  s.materials().add(m);
  Domain d;
  d.lo = lo;
  d.hi = hi;
  d.periodic_x = px;
  d.periodic_z = pz;
  d.wall_bottom = bottom;
  d.wall_top = top;
  s.set_domain(d);
  s.set_gravity(g);
}

/// Index of the grain with id `gid` (indices change at re-sorts).
inline std::size_t index_of(const Particles& p, std::int64_t gid) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == gid) return i;
  return p.size();
}

/// Every array of the grains that a step changes, compared exactly.
inline void expect_identical(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.x, b.x); EXPECT_EQ(a.y, b.y); EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.vx, b.vx); EXPECT_EQ(a.vy, b.vy); EXPECT_EQ(a.vz, b.vz);
  EXPECT_EQ(a.wx, b.wx); EXPECT_EQ(a.wy, b.wy); EXPECT_EQ(a.wz, b.wz);
  EXPECT_EQ(a.fx, b.fx); EXPECT_EQ(a.fy, b.fy); EXPECT_EQ(a.fz, b.fz);
  EXPECT_EQ(a.tx, b.tx); EXPECT_EQ(a.ty, b.ty); EXPECT_EQ(a.tz, b.tz);
  EXPECT_EQ(a.rest, b.rest);
}

}  // namespace sandflow::dem::testing
