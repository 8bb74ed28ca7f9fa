// The frozen stage's development criterion (cases/flow_development.hpp): the indicators of a
// flow with known plane statistics, and the criterion on series shaped like the three ways a
// frozen stage goes (developed turbulence, laminarization, a steady laminar flow).
#include "cases/flow_development.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "io/checkpoint.hpp"

using namespace sandflow;
using cases::DevelopmentMonitor;
using cases::FlowIndicators;

namespace {

fluid::FlowParams driven(real f) {
  fluid::FlowParams p;
  p.walls = {fluid::Wall::no_slip, fluid::Wall::free_slip};
  p.sgs.model = fluid::SgsModel::none;
  p.forcing = fluid::Forcing::pressure_gradient;
  p.f_fixed = f;
  return p;
}

}  // namespace

// The reference row is the one nearest 0.15 H_b above the bed top; in it, u = 0.3 + 0.02
// sin(2 pi x / lx), v = 0.01 cos(2 pi z / lz) and w = 0.005 sin(2 pi (x/lx + z/lz)) have rms
// 0.02, 0.01, 0.005 over sqrt 2 exactly on whole periods, whatever their mean (1e-13: <u^2> -
// <u>^2 loses (0.3 / 0.014)^2 = 450 roundings); u*' is sqrt(f H_b).
TEST(FlowDevelopment, IndicatorsArePlaneRmsAtTheReferenceRowAndTheBedShearVelocity) {
  const grid::Grid g(16, 24, 8, 0.1, 0.03, 0.05, grid::Stretch::tanh_bottom, 1.5);
  const real h_b = 0.02, f = 0.4;
  const int row = cases::reference_row(g, h_b);
  const real y_ref = g.ly - 0.85 * h_b;
  EXPECT_LE(std::abs(g.yc(row) - y_ref), 0.5 * std::max(g.dyf(row), g.dyc(row)));
  fluid::FlowSolver flow(g, driven(f));
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const real x = g.xf(i + 1) / g.lx, z = g.zc(k) / g.lz;
      flow.u(i, row, k) = 0.3 + 0.02 * std::sin(2 * pi * x);
      flow.v(i, row, k) = 0.01 * std::cos(2 * pi * z);
      flow.w(i, row, k) = 0.005 * std::sin(2 * pi * (g.xc(i) / g.lx + g.zf(k + 1) / g.lz));
      flow.u(i, row + 1, k) = 5.0;  // other rows do not count
    }
  const FlowIndicators fi = cases::flow_indicators(flow, h_b, row);
  EXPECT_NEAR(fi.u_rms, 0.02 / std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(fi.v_rms, 0.01 / std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(fi.w_rms, 0.005 / std::sqrt(2.0), 1e-13);
  EXPECT_DOUBLE_EQ(fi.u_star, std::sqrt(f * h_b));
}

namespace {

// Feeds a monitor with windows of 0.2 s (the default two flow-through times of the reduced
// Case 2 box of issue 19: lx = 0.052 m at U_b = 0.5 m/s) in steps of 1 ms; u*' and v' at each
// step from `at(t)`.
template <class F>
DevelopmentMonitor feed(real duration, F at) {
  DevelopmentMonitor m({0.2, 0.05, 0.3});
  const real dt = 1e-3;
  for (int s = 0; s * dt < duration - 1e-12; ++s) m.add(dt, at((s + 1) * dt));
  return m;
}

}  // namespace

// Developed turbulence: u*' = 0.045 m/s and v' = 0.9 u*' (channel DNS in the log layer), each
// with 10 % noise; after two windows the window means agree within 1 % and v'/u*' = 0.9: met.
TEST(FlowDevelopment, DevelopedTurbulenceMeetsTheCriterion) {
  std::mt19937_64 rng(3);
  std::normal_distribution<real> noise(0, 0.1);
  const auto m = feed(0.65, [&](real) {
    return FlowIndicators{0.045 * (1 + noise(rng)), 0.08, 0.9 * 0.045 * (1 + noise(rng)), 0.05};
  });
  EXPECT_EQ(m.windows(), 3);
  EXPECT_NEAR(m.u_star(), 0.045, 0.002);
  EXPECT_NEAR(m.v_ratio(), 0.9, 0.05);
  EXPECT_TRUE(m.developed()) << m.status();
  EXPECT_TRUE(m.met());
  // One window is not enough: no change to measure.
  EXPECT_FALSE(feed(0.3, [](real) { return FlowIndicators{0.045, 0, 0.04, 0}; }).developed());
}

// The failure of issue 19's reduced Case 2: u*' falls without a pause (0.035 -> 0.023 m/s over
// 4 s: 2 % a window, within the tolerance), v' from 0.018 to 0.0005 m/s (16 % a window): the
// change of v' fails it from the second window on, and v'/u*' falls below 0.3 after 0.7 s.
TEST(FlowDevelopment, LaminarizingFlowNeverMeetsIt) {
  const auto at = [](real t) {
    const real u = 0.035 * std::exp(-0.105 * t), v = 0.018 * std::exp(-0.9 * t);
    return FlowIndicators{u, 0, v, 0};
  };
  for (real t : {0.4, 0.6, 1.0, 2.0, 4.0}) {
    const auto m = feed(t, at);
    EXPECT_LT(m.change(), 0.05);
    EXPECT_GT(m.v_change(), 0.05);
    EXPECT_EQ(m.developed(), false) << "t = " << t << ": " << m.status();
    EXPECT_FALSE(m.met());
  }
  // A transient whose u*' still moves by 20 % a window is not steady either, with v' high.
  const auto m = feed(0.6, [](real t) { return FlowIndicators{0.035 * (1 + t), 0, 0.03, 0}; });
  EXPECT_GT(m.change(), 0.05);
  EXPECT_FALSE(m.developed());
}

// A developed flow whose window means then jump by 20 % (a small box's large eddies): the
// criterion no longer holds for the last two windows, but it has been met, which is what the
// warning at the release asks (a stage run to its limit, frozen_end = "duration").
TEST(FlowDevelopment, MetOnceStaysMetThroughLaterFluctuations) {
  const auto m = feed(0.85, [](real t) {
    const real u = t > 0.6 ? 0.054 : 0.045;
    return FlowIndicators{u, 0, 0.9 * u, 0};
  });
  EXPECT_EQ(m.windows(), 4);
  EXPECT_FALSE(m.developed()) << m.status();
  EXPECT_TRUE(m.met()) << m.status();
  EXPECT_NE(m.status().find("first met after window 2"), std::string::npos) << m.status();
}

// A steady laminar flow: u*' constant, v' zero: steady but not turbulent.
TEST(FlowDevelopment, SteadyLaminarFlowDoesNotMeetIt) {
  const auto m = feed(1.0, [](real) { return FlowIndicators{0.02, 0, 0, 0}; });
  EXPECT_EQ(m.change(), 0.0);
  EXPECT_EQ(m.v_ratio(), 0.0);
  EXPECT_FALSE(m.developed());
}

// A checkpoint mid-window: the restored monitor closes its windows with the same means.
TEST(FlowDevelopment, RestartKeepsTheOpenWindow) {
  const auto at = [](real t) { return FlowIndicators{0.04 + 0.01 * t, 0, 0.03 + 0.001 * t, 0}; };
  DevelopmentMonitor a({0.1, 0.05, 0.3}), b({0.1, 0.05, 0.3});  // windows of 100 steps
  for (int s = 1; s <= 150; ++s) a.add(1e-3, at(s * 1e-3));
  const auto path = std::filesystem::temp_directory_path() /
                    ("sandflow_development_" + std::to_string(::getpid()) + ".chk");
  {
    io::CheckpointWriter w;
    a.save(w, "d/");
    w.write(path);
  }
  b.load(io::CheckpointReader(path), "d/");
  std::filesystem::remove(path);
  for (int s = 151; s <= 250; ++s) a.add(1e-3, at(s * 1e-3)), b.add(1e-3, at(s * 1e-3));
  EXPECT_EQ(a.windows(), 2);
  EXPECT_EQ(b.windows(), 2);
  EXPECT_EQ(a.u_star(), b.u_star());
  EXPECT_EQ(a.v_ratio(), b.v_ratio());
  EXPECT_EQ(a.change(), b.change());
  EXPECT_EQ(a.v_change(), b.v_change());
  EXPECT_EQ(a.met(), b.met());
}

// A checkpoint of an older layout (its "windows" record had one value before `met` was kept)
// is refused with the entry and the reason named, not with a bounds error from inside.
TEST(FlowDevelopment, CheckpointOfAnotherLayoutIsRefusedByName) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("sandflow_development_old_" + std::to_string(::getpid()) + ".chk");
  {
    io::CheckpointWriter w;
    w.put("d/acc", std::vector<double>(7, 0.0));
    w.put("d/windows", std::vector<int>{3});
    w.write(path);
  }
  DevelopmentMonitor m({0.1, 0.05, 0.3});
  try {
    m.load(io::CheckpointReader(path), "d/");
    ADD_FAILURE() << "an old layout was loaded";
  } catch (const RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'d/windows' has 1 values where this sandflow expects 2"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}
