// Rolling resistance ([material] rolling_friction; contact.hpp, rolling_torque): the torque of
// each contact against the EPSD law's formula (grain-grain in the vector kernel, fixed grain,
// wall), its limit mu_r R* F_n, and a sphere rolling on a wall against the exact stopping
// distance 7 v0^2 / (10 mu_r g).
#include <gtest/gtest.h>

#include <cmath>

#include "config/config.hpp"
#include "dem_fixtures.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

constexpr real g0 = 9.81;
const real m_p = 2500 * 4.0 / 3.0 * pi * r_p * r_p * r_p;

Material rolling_material(real mu_r, real eta_r, real mu = 0.4) {
  Material m = paper_material(0.3, mu);
  m.rolling_friction = mu_r;
  m.rolling_damping = eta_r;
  return m;
}

enum class Target { grain, fixed_grain, wall };

// Grain 1 above its target along y (n = +y from the target to grain 1), overlap delta; grain
// 2 (grain or fixed grain) below it. A 10 d_p box, periodic in x and z.
System& pair_on(System& s, const Material& mat, Target t, real delta, Vec3 w, Vec3 g = {0, 0, 0}) {
  setup(s, mat, {0, 0, 0}, {10 * d_p, 10 * d_p, 10 * d_p}, true, true, t == Target::wall, false, g);
  s.set_dt(1e-6);
  s.set_sort_interval(0);
  Particles& p = s.particles();
  const real y1 = t == Target::wall ? r_p - delta : 5 * d_p;
  p.add(1, Kind::mobile, 0, r_p, 2500, {5 * d_p, y1, 5 * d_p});
  p.wx[0] = w.x, p.wy[0] = w.y, p.wz[0] = w.z;
  if (t != Target::wall)
    p.add(2, t == Target::grain ? Kind::mobile : Kind::fixed, 0, r_p, 2500,
          {5 * d_p, 5 * d_p - 2 * r_p + delta, 5 * d_p});
  s.init();
  return s;
}

// The rolling torque on grain i: its torque less that of the tangential force, T + r_i n x F
// (no other force acts), n the unit normal from its partner (+y for a wall).
Vec3 rolling_part(const System& s, Target t, std::int64_t id) {
  const Particles& p = s.particles();
  const std::size_t i = index_of(p, id);
  Vec3 n{0, 1, 0};
  if (t != Target::wall) {
    const std::size_t j = index_of(p, 3 - id);
    n = Vec3{p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
    n = n * (1 / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z));
  }
  const Vec3 F{p.fx[i], p.fy[i], p.fz[i]};
  const real r = p.radius[i];
  return {p.tx[i] + r * (n.y * F.z - n.z * F.y), p.ty[i] + r * (n.z * F.x - n.x * F.z),
          p.tz[i] + r * (n.x * F.y - n.y * F.x)};
}

// The part of w in the plane normal to y.
Vec3 tangential(Vec3 w) { return {w.x, 0, w.z}; }

}  // namespace

TEST(DemRolling, TorqueIsTheEpsdLawOfTheContact) {
  // mu_r 0.3, eta_r 0.3, overlap 2 um: k_r = 2.25 k_n mu_r^2 R*^2, c_r = eta_r 2 sqrt(I_r k_r),
  // I_r = 7/5 m r^2 against a fixed grain or a wall and half of it between two equal grains.
  // At the first force pass theta_r = 0: M = -c_r w_t (the twist w_y about n is not resisted).
  // One step later M = -k_r theta_r - c_r w_t with theta_r = w_t dt at the half step. The
  // tangential dashpot's force (eta_t r w, ~4e-6 N) moves the grain ~1e-11 m in that step and
  // tilts n by ~4e-8, which w_t = w - (w . n) n feels: 2e-7 relative.
  const real mu_r = 0.3, eta_r = 0.3, delta = 2e-6;
  const Vec3 w0{3, 5, 7};
  for (const Target t : {Target::grain, Target::fixed_grain, Target::wall}) {
    SCOPED_TRACE(::testing::Message() << "target " << static_cast<int>(t));
    System s;
    pair_on(s, rolling_material(mu_r, eta_r), t, delta, w0);
    ASSERT_TRUE(s.rolling());
    const real r_eff = t == Target::wall ? r_p : 0.5 * r_p;
    const real i_r = (t == Target::grain ? 0.7 : 1.4) * m_p * r_p * r_p;
    const real k_r = 2.25 * 200 * mu_r * mu_r * r_eff * r_eff;
    const real c_r = eta_r * 2 * std::sqrt(i_r * k_r);
    const Vec3 m0 = rolling_part(s, t, 1);
    const Vec3 e0 = tangential(w0) * -c_r;
    EXPECT_NEAR(m0.x, e0.x, 1e-12 * std::abs(e0.x));
    EXPECT_EQ(m0.y, 0) << "twisting about the normal is not resisted";
    EXPECT_NEAR(m0.z, e0.z, 1e-12 * std::abs(e0.z));
    if (t == Target::grain) {  // the partner receives the opposite torque
      const Vec3 mj = rolling_part(s, t, 2);
      EXPECT_NEAR(mj.x, -m0.x, 1e-12 * std::abs(m0.x));
      EXPECT_NEAR(mj.z, -m0.z, 1e-12 * std::abs(m0.z));
    }
    // One step: the relative w at the half step from the first pass's total torques (the
    // partner turns too when it is a mobile grain), then the spring.
    const Particles& p = s.particles();
    const real inertia = 0.4 * m_p * r_p * r_p, dt = s.dt();
    const auto half_kick = [&](std::int64_t id, Vec3 w) {
      const std::size_t k = index_of(p, id);
      return Vec3{w.x + 0.5 * dt * p.tx[k] / inertia, 0, w.z + 0.5 * dt * p.tz[k] / inertia};
    };
    const Vec3 wh = half_kick(1, w0) - (t == Target::grain ? half_kick(2, {0, 0, 0}) : Vec3{});
    s.step();
    s.init();  // forces at the new state, springs kept (not advanced)
    const auto spin = [&](std::int64_t id) {
      const std::size_t k = index_of(p, id);
      return Vec3{p.wx[k], p.wy[k], p.wz[k]};
    };
    const Vec3 w1 = spin(1) - (t == Target::grain ? spin(2) : Vec3{});
    const Vec3 e1 = tangential(wh) * (-k_r * dt) - tangential(w1) * c_r;
    const Vec3 m1 = rolling_part(s, t, 1);
    EXPECT_NEAR(m1.x, e1.x, 2e-7 * std::abs(e1.x));
    EXPECT_NEAR(m1.z, e1.z, 2e-7 * std::abs(e1.z));
    if (t != Target::wall) {
      const Vec3 th = s.rolling_history(1, 2);
      EXPECT_NEAR(th.x, wh.x * dt, 2e-7 * std::abs(wh.x * dt));
      EXPECT_NEAR(th.z, wh.z * dt, 2e-7 * std::abs(wh.z * dt));
    }
  }
}

TEST(DemRolling, SpringTorqueIsHeldAtMuRRStarFn) {
  // A spinning grain resting under gravity on a fixed grain below it or on the wall, without
  // sliding friction (mu = 0: no tangential force, the grain's whole torque is the rolling
  // one). mu_r 0.01: the spring reaches the limit after ~0.14 ms at 10 rad/s; from then on, with
  // spring and dashpot held at the limit, |M| = mu_r R* F_n (F_n = F . n, the whole contact force) and M
  // opposes w, to round-off, while w falls at the rate the limit allows.
  for (const Target t : {Target::fixed_grain, Target::wall}) {
    SCOPED_TRACE(::testing::Message() << "target " << static_cast<int>(t));
    const real mu_r = 0.01, delta0 = m_p * g0 / 200;
    System s;
    pair_on(s, rolling_material(mu_r, 0.3, 0.0), t, delta0, {0, 0, 10}, {0, -g0, 0});
    const real r_eff = t == Target::wall ? r_p : 0.5 * r_p;
    const Particles& p = s.particles();
    s.run(500);
    const real w_start = p.wz[0];
    int held = 0;
    for (int k = 0; k < 1500; ++k) {
      s.step();
      // n = +y: the grain stays on top (no lateral force acts); fy holds gravity too.
      const real fn = p.fy[0] + m_p * g0;
      ASSERT_GT(fn, 0);
      const real m = std::sqrt(p.tx[0] * p.tx[0] + p.ty[0] * p.ty[0] + p.tz[0] * p.tz[0]);
      ASSERT_NEAR(m, mu_r * r_eff * fn, 1e-9 * m) << "step " << k;
      ASSERT_LT(p.tz[0], 0) << "the torque opposes the spin";
      ++held;
    }
    EXPECT_EQ(held, 1500);
    // dw/dt = -mu_r R* m g / I over 1.5 ms (the normal force is m g within the bounce).
    const real rate = mu_r * r_eff * m_p * g0 / (0.4 * m_p * r_p * r_p);
    EXPECT_NEAR(w_start - p.wz[0], rate * 1500 * s.dt(), 0.02 * rate * 1500 * s.dt());
  }
}

TEST(DemRolling, SphereRollingOnAWallStopsAfter7V0SquaredOver10MuRG) {
  // A sphere rolling without slip on a flat wall under a resisting torque mu_r r m g (the
  // torque at its limit) decelerates at 5/7 mu_r g: (I + m r^2) dw/dt = -mu_r r m g, so it stops
  // after 7 v0^2 / (10 mu_r g). The needed friction force 5/7 mu_r m g is below mu m g: no slip.
  // The springs' elastic phases (theta_lim = F_n / (2.25 k_n mu_r R*), 1.4e-4 rad; the
  // tangential spring, 1e-9 m) leave ~1e-6 of the distance (measured: 2e-7 and 1.3e-6); 1e-5.
  for (const real mu_r : {0.05, 0.2}) {
    SCOPED_TRACE(::testing::Message() << "mu_r " << mu_r);
    const real v0 = 0.05, delta0 = m_p * g0 / 200;
    System s;
    pair_on(s, rolling_material(mu_r, 0.3), Target::wall, delta0, {0, 0, -v0 / r_p}, {0, -g0, 0});
    Particles& p = s.particles();
    p.vx[0] = v0;
    s.init();
    const real L = 10 * d_p;  // the box is periodic in x: unwrap the path
    real path = 0, travelled = -1;
    for (long k = 0; k < 400000 && travelled < 0; ++k) {
      const real x = p.x[0];
      s.step();
      path += (p.x[0] - x) - L * std::nearbyint((p.x[0] - x) / L);
      if (p.vx[0] <= 0) travelled = path;
    }
    ASSERT_GT(travelled, 0) << "the sphere must stop";
    const real expected = 7 * v0 * v0 / (10 * mu_r * g0);
    EXPECT_NEAR(travelled, expected, 1e-5 * expected);
  }
}

TEST(DemRolling, ConfigKeys) {
  const auto read = [](const std::string& extra, const std::string& dem = "") {
    Config cfg = Config::from_string("[dem]\n" + dem + "\n[material]\n" + extra +
                                         "\n[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [0.01, 0.01, 0.01]\n",
                                     "case.toml");
    return read_dem_setup(cfg);
  };
  EXPECT_EQ(read("").material.rolling_friction, 0);
  const DemSetup on = read("rolling_friction = 0.1\nrolling_damping = 0.2");
  EXPECT_EQ(on.material.rolling_friction, 0.1);
  EXPECT_EQ(on.material.rolling_damping, 0.2);
  EXPECT_EQ(read("rolling_friction = 0.1").material.rolling_damping, 0.3);
  const auto fails = [&](const std::string& extra, const std::string& dem, const char* what) {
    try {
      read(extra, dem);
      ADD_FAILURE() << "no error for: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails("rolling_friction = -0.1", "", "rolling_friction");
  fails("rolling_friction = 0.1\nrolling_damping = 1.5", "", "rolling_damping");
  fails("rolling_damping = 0.2", "", "rolling_damping");
  fails("rolling_friction = 0.1", "contact_model = \"lammps_hooke_history\"", "rolling_friction");
}

TEST(DemRolling, SwitchedOnBetweenInitsKeepsTheTangentialSprings) {
  // Set-up code may settle a bed without rolling resistance and switch it on before the run:
  // the contacts keep their tangential springs, their rolling springs start from zero, and the
  // next steps load them.
  System s;
  pair_on(s, rolling_material(0, 0.3), Target::grain, 2e-6, {3, 5, 7});
  ASSERT_FALSE(s.rolling());
  s.run(20);
  const Vec3 xi = s.tangential_history(1, 2);
  ASSERT_GT(std::abs(xi.x) + std::abs(xi.z), 0);
  s.materials().clear();
  s.materials().add(rolling_material(0.3, 0.3));
  s.init();
  ASSERT_TRUE(s.rolling());
  const Vec3 kept = s.tangential_history(1, 2);
  EXPECT_EQ(kept.x, xi.x);
  EXPECT_EQ(kept.y, xi.y);
  EXPECT_EQ(kept.z, xi.z);
  const Vec3 th0 = s.rolling_history(1, 2);
  EXPECT_EQ(th0.x, 0);
  EXPECT_EQ(th0.z, 0);
  s.step();
  EXPECT_GT(std::abs(s.rolling_history(1, 2).z), 0);
}
