// The CFL stop of a fixed-step run names where the CFL number peaks: on the stretched grid of
// the paper's open channel the fine rows near the wall, crossed by the wall-normal velocity,
// set it rather than the fastest flow at the top (docs/fluid.md, the open channel of Case 1).
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "fluid/flow_solver.hpp"

using namespace sandflow;

TEST(TimeStep, CflStopNamesTheRowAndTheTermsOfThePeak) {
  const grid::Grid g(8, 12, 8, 1.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0);
  fluid::FlowParams p;
  p.walls = {fluid::Wall::no_slip, fluid::Wall::free_slip};
  p.sgs.model = fluid::SgsModel::none;
  p.forcing = fluid::Forcing::pressure_gradient;
  p.dt = 0.1;
  fluid::FlowSolver s(g, p);
  // Everywhere |u| dt/dx = 0.08; the fastest flow, in row 9, gives 0.72; one wall-normal
  // velocity in the fine row 2 gives |v| dt/dy = 1.5 and, with its row's u, the peak 1.58.
  s.u.fill(0.1);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) s.u(i, 9, k) = 0.9;
  s.v(3, 2, 5) = 1.5 / (p.dt * g.dyfi(2));
  try {
    s.step();
    FAIL() << "a CFL number of 1.58 passed cfl_max = 1";
  } catch (const RunError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("CFL number 1.58 exceeds"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cell row j = 2 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("the x, y, z terms are 0.08, 1.5, 0"), std::string::npos) << msg;
  }
}
