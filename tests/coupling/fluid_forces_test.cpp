// Per-grain fluid forces against hand-computed values, and the flat kernel: switches, fixed
// grains, the drag law reached through the enum, the same bits on 1 and 2 threads.
#include "coupling/fluid_forces.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/error.hpp"

using namespace sandflow;
using namespace sandflow::coupling;

namespace {

constexpr real rho_f = 1000, nu = 1e-6, mu = rho_f * nu, d = 0.5e-3;
const real vp = pi / 6 * d * d * d;  // 6.5449847e-11 m^3

// Relative tolerance of hand-computed values: a few operations in double, 1e-14.
void expect_vec(Vec3 a, Vec3 b, real scale) {
  EXPECT_NEAR(a.x, b.x, 1e-14 * scale);
  EXPECT_NEAR(a.y, b.y, 1e-14 * scale);
  EXPECT_NEAR(a.z, b.z, 1e-14 * scale);
}

}  // namespace

// A grain lagging a shear flow du/dy = 50 1/s (vorticity -50 e_z) by 0.1 m/s is lifted (+y):
// 1.6 sqrt(1000 * 1e-3) (5e-4)^2 * (0.1 * 50) / sqrt(50) = 2.8284271e-7 N.
TEST(FluidForces, SaffmanLiftHandValue) {
  const Vec3 f = saffman_lift(1.6, rho_f, mu, d, {0.1, 0, 0}, {0, 0, -50});
  expect_vec(f, {0, 4e-7 * 5 / std::sqrt(50.0), 0}, 3e-7);
  EXPECT_NEAR(f.y, 2.8284271247e-7, 1e-16);
  // Lift is perpendicular to slip and vorticity, and zero without vorticity.
  const Vec3 g = saffman_lift(1.6, rho_f, mu, d, {0.1, 0.02, -0.03}, {3, -4, 12});
  EXPECT_NEAR(dot(g, Vec3{0.1, 0.02, -0.03}), 0, 1e-20);
  EXPECT_NEAR(dot(g, Vec3{3, -4, 12}), 0, 1e-18);
  const Vec3 z = saffman_lift(1.6, rho_f, mu, d, {0.1, 0, 0}, {0, 0, 0});
  EXPECT_EQ(z.x, 0);
  EXPECT_EQ(z.y, 0);
  EXPECT_EQ(z.z, 0);
}

// The hydrostatic gradient dp/dy = -rho_f g pushes the grain up with exactly its buoyancy.
TEST(FluidForces, PressureGradientPushesDownTheGradient) {
  const Vec3 f = pressure_gradient_force(vp, {0, -rho_f * 9.81, 0});
  expect_vec(f, {0, vp * rho_f * 9.81, 0}, 1e-6);
  const Vec3 b = buoyancy(vp, rho_f, {0, -9.81, 0});
  expect_vec(b, f, 1e-6);
  EXPECT_NEAR(b.y, 6.42063e-7, 1e-12);  // 1000 * 6.5449847e-11 * 9.81
  const Vec3 x = pressure_gradient_force(vp, {200, 0, -50});
  expect_vec(x, {-200 * vp, 0, 50 * vp}, 2e-8);
}

// Stokes: a grain spinning with the fluid's rotation (half the vorticity) feels no torque; one at
// rest in vorticity -50 e_z feels pi mu d^3 (-25) = -9.8174770e-12 N m.
TEST(FluidForces, RotationalDragTorqueHandValue) {
  const Vec3 t = rotational_drag_torque(mu, d, {0, 0, -50}, {0, 0, 0});
  EXPECT_NEAR(t.z, -9.8174770425e-12, 1e-21);
  EXPECT_EQ(t.x, 0);
  const Vec3 co = rotational_drag_torque(mu, d, {4, -6, 10}, {2, -3, 5});
  expect_vec(co, {0, 0, 0}, 1e-12);
  const Vec3 spin = rotational_drag_torque(mu, d, {0, 0, 0}, {10, 0, 0});
  EXPECT_NEAR(spin.x, -10 * pi * mu * d * d * d, 1e-24);
}

namespace {

// Three mobile grains and one fixed one with varied states.
struct Scene {
  dem::Particles p;
  FluidAtGrains at;
  Scene() {
    p.add(0, dem::Kind::mobile, 0, d / 2, 2500, {0.01, 0.002, 0.003}, {0.01, -0.05, 0.002});
    p.add(1, dem::Kind::mobile, 0, 0.3e-3, 2500, {0.02, 0.004, 0.001}, {-0.02, 0.01, 0.0});
    p.add(2, dem::Kind::fixed, 0, d / 2, 2500, {0.03, 0.0002, 0.002});
    p.add(3, dem::Kind::mobile, 0, d / 2, 2500, {0.04, 0.001, 0.004}, {0.2, 0.0, -0.01});
    p.wx = {1, 0, 0, -3};
    p.wy = {0, 2, 0, 4};
    p.wz = {-20, 5, 0, 0};
    at.resize(4);
    at.ux = {0.15, 0.1, 0.1, 0.25};
    at.uy = {0.01, -0.02, 0, 0.0};
    at.uz = {0.0, 0.01, 0, 0.02};
    at.eps = {1.0, 0.7, 0.45, 0.55};
    at.gpx = {-2, -2, -2, -2};
    at.gpy = {30, -10, 5, 0};
    at.gpz = {0, 1, 0, 0};
    at.ox = {0, 3, 1, 0};
    at.oy = {0, 0, 1, -7};
    at.oz = {-60, -40, 1, -10};
  }
};

Vec3 slip_of(const Scene& s, std::size_t i) {
  return {s.at.ux[i] - s.p.vx[i], s.at.uy[i] - s.p.vy[i], s.at.uz[i] - s.p.vz[i]};
}
Vec3 omega_of(const Scene& s, std::size_t i) { return {s.at.ox[i], s.at.oy[i], s.at.oz[i]}; }

}  // namespace

// Every switch combination: the kernel's force is the sum of the switched-on terms (each the
// function tested above), to round-off of a 4-term sum (1e-13 of the largest term).
TEST(FluidForces, KernelSumsSwitchedTerms) {
  const Vec3 gravity{0, -9.81, 0};
  for (int mask = 0; mask < 32; ++mask) {
    Scene s;
    FluidForceSwitches sw;
    sw.drag = mask & 1, sw.lift = mask & 2, sw.pressure_gradient = mask & 4;
    sw.buoyancy = mask & 8, sw.torque = mask & 16;
    sw.law = DragLaw::gidaspow;
    std::vector<real> k;
    fluid_forces(sw, {rho_f, nu}, gravity, s.at, s.p, k);
    ASSERT_EQ(k.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      const real di = 2 * s.p.radius[i], vi = pi / 6 * di * di * di;
      const Vec3 sl = slip_of(s, i), om = omega_of(s, i);
      const real ki = sw.drag ? Gidaspow{}(s.at.eps[i], norm(sl), di, rho_f, nu) : 0;
      EXPECT_EQ(k[i], ki);
      Vec3 f = sl * ki;
      if (sw.lift) f += saffman_lift(1.6, rho_f, mu, di, sl, om);
      if (sw.pressure_gradient) f += pressure_gradient_force(vi, {-2, s.at.gpy[i], s.at.gpz[i]});
      if (sw.buoyancy) f += buoyancy(vi, rho_f, gravity);
      const Vec3 t = sw.torque ? rotational_drag_torque(mu, di, om, {s.p.wx[i], s.p.wy[i], s.p.wz[i]})
                               : Vec3{};
      const real fs = 1e-13 * 1e-5, ts = 1e-13 * 1e-9;
      EXPECT_NEAR(s.p.fex[i], f.x, fs) << mask << " " << i;
      EXPECT_NEAR(s.p.fey[i], f.y, fs) << mask << " " << i;
      EXPECT_NEAR(s.p.fez[i], f.z, fs) << mask << " " << i;
      EXPECT_NEAR(s.p.tex[i], t.x, ts);
      EXPECT_NEAR(s.p.tey[i], t.y, ts);
      EXPECT_NEAR(s.p.tez[i], t.z, ts);
      if (mask == 0) EXPECT_EQ(s.p.fex[i], 0);
    }
  }
}

// The law chosen by the switches is the one applied (K differs between laws at eps_f = 0.7).
TEST(FluidForces, KernelUsesTheChosenLaw) {
  for (DragLaw law : {DragLaw::syamlal_obrien, DragLaw::di_felice, DragLaw::gidaspow, DragLaw::beetstra}) {
    Scene s;
    FluidForceSwitches sw;
    sw.law = law;
    std::vector<real> k;
    fluid_forces(sw, {rho_f, nu}, {0, -9.81, 0}, s.at, s.p, k);
    const real expect = with_drag_law(law, [&](auto f) {
      return f(s.at.eps[1], norm(slip_of(s, 1)), 2 * s.p.radius[1], rho_f, nu);
    });
    EXPECT_EQ(k[1], expect) << to_string(law);
  }
  EXPECT_NE(SyamlalOBrien{}(0.7, 0.1, d, rho_f, nu), Gidaspow{}(0.7, 0.1, d, rho_f, nu));
}

// The model-A form: K is eps_f times the law's model-B coefficient, grain by grain (eps_f
// differs per grain in the scene), and the drag force follows it.
TEST(FluidForces, ModelAScalesTheDragByEpsF) {
  Scene a, b;
  FluidForceSwitches sw;
  sw.lift = sw.pressure_gradient = sw.buoyancy = sw.torque = false;
  std::vector<real> kb, ka;
  fluid_forces(sw, {rho_f, nu}, {0, -9.81, 0}, a.at, a.p, kb);
  sw.model_a = true;
  fluid_forces(sw, {rho_f, nu}, {0, -9.81, 0}, b.at, b.p, ka);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(ka[i], b.at.eps[i] * kb[i]) << i;
    EXPECT_NEAR(b.p.fex[i], b.at.eps[i] * a.p.fex[i], 1e-15 * std::abs(a.p.fex[i]) + 1e-300) << i;
  }
  EXPECT_LT(ka[1], kb[1]);  // eps_f = 0.7 at grain 1
}

// Each grain is computed alone: 1 and 2 threads give the same bits, on 1001 grains.
TEST(FluidForces, SameBitsOnOneAndTwoThreads) {
  dem::Particles p;
  FluidAtGrains at;
  const int n = 1001;
  at.resize(n);
  for (int i = 0; i < n; ++i) {
    const real s = std::sin(0.37 * i), c = std::cos(0.11 * i);
    p.add(i, i % 7 == 0 ? dem::Kind::fixed : dem::Kind::mobile, 0, d / 2, 2500, {0, 0, 0},
          {0.1 * s, 0.02 * c, 0.01 * s * c});
    p.wx[i] = 5 * c, p.wy[i] = -3 * s, p.wz[i] = 2;
    at.ux[i] = 0.2 * c, at.uy[i] = 0.01 * s, at.uz[i] = 0;
    at.eps[i] = 0.4 + 0.6 * std::abs(s);
    at.gpx[i] = -1, at.gpy[i] = 10 * c, at.gpz[i] = 0;
    at.ox[i] = s, at.oy[i] = c, at.oz[i] = -30 * s;
  }
  const int saved = omp_get_max_threads();
  std::vector<real> out[2];
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    std::vector<real> k;
    fluid_forces({}, {rho_f, nu}, {0, -9.81, 0}, at, p, k);
    auto& o = out[t - 1];
    for (auto* a : {&p.fex, &p.fey, &p.fez, &p.tex, &p.tey, &p.tez, &k}) o.insert(o.end(), a->begin(), a->end());
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(out[0], out[1]);
}

TEST(FluidForces, RejectsMismatchedSizes) {
  Scene s;
  s.at.resize(3);
  std::vector<real> k;
  EXPECT_THROW(fluid_forces({}, {rho_f, nu}, {0, -9.81, 0}, s.at, s.p, k), RunError);
}
