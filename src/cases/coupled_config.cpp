#include "cases/coupled_config.hpp"

#include <fmt/format.h>

#include <cmath>

namespace sandflow::cases {

CoupledSpec read_coupled_spec(Config& cfg, const dem::DemSetup& dem, real d_p) {
  CoupledSpec c;
  c.dem = dem;
  c.mobile_diameter = d_p;
  const Box box = dem.domain.box();
  {
    Section s = cfg.section("domain");
    if (box.lo.x != 0 || box.lo.y != 0 || box.lo.z != 0)
      s.fail("lo", "must be [0, 0, 0] in a coupled case: the fluid grid starts at the origin");
  }
  c.fluid = read_channel_spec(cfg, &box);
  FlowParams& f = c.fluid.flow;
  CouplingParams& k = c.coupling;
  Section fl = cfg.section("fluid");
  Section s = cfg.section("coupling");
  if (f.walls.periodic() && s.has("flow_depth"))
    s.fail("flow_depth", "an all-periodic box has no flow depth");
  if (f.adapt_dt) fl.fail("adapt_dt", "must be false in a coupled case (dt_f is fixed)");
  // The discharge: [fluid] u_bulk is the paper's U_b over the flow depth H_b; the solver holds
  // the superficial mean over the whole height ly at U_b H_b / ly.
  if (f.forcing == Forcing::bulk_velocity) {
    k.u_bulk = f.u_bulk;
    k.flow_depth = f.u_bulk > 0 ? s.require_real("flow_depth", positive())
                                : s.real("flow_depth", box.length(1), positive());
    if (k.flow_depth > box.length(1))
      s.fail("flow_depth", fmt::format("{} m exceeds the domain height {} m", k.flow_depth,
                                       box.length(1)));
    f.u_bulk = k.u_bulk * k.flow_depth / box.length(1);
    c.fluid.initial.velocity = f.u_bulk;
  }
  // Forces (paper eqs. 3-9).
  coupling::FluidForceSwitches& sw = k.forces;
  sw.law = coupling::drag_law_from_string(
      s.choice("drag", "syamlal_obrien", {"syamlal_obrien", "di_felice", "gidaspow", "beetstra"}));
  sw.drag = s.boolean("drag_force", true);
  sw.lift = s.boolean("lift", true);
  sw.c_lift = s.real("lift_coefficient", 1.6, non_negative());
  sw.pressure_gradient = s.boolean("pressure_gradient", true);
  sw.buoyancy = s.boolean("buoyancy", true);
  sw.torque = s.boolean("torque", true);
  sw.model_a = true;
  // Averaging (Sun & Xiao 2015): bandwidths in grain diameters.
  k.bandwidth_h = d_p * s.real("bandwidth", 3.0, positive());
  k.bandwidth_v = d_p * s.real("bandwidth_vertical", 2.0, positive());
  k.smoothing_steps = static_cast<int>(s.integer("smoothing_steps", 4, between(1, 1000)));
  // The cap: the densest packing of equal spheres (the fixed fcc layers reach it), so only the
  // averaging's artefacts are cut.
  k.eps_s_max = s.real("eps_s_max", 0.74, {0.0, 1.0, true, true});
  k.implicit_drag = s.boolean("implicit_drag", true);
  // Sub-cycling: dt_f must be a whole number of DEM steps.
  const real ratio = f.dt / dem.params.dt;
  const real whole = std::round(ratio);
  if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio)
    fl.fail("dt", fmt::format("dt_f = {:g} s must be a whole multiple of [dem] dt = {:g} s "
                              "(ratio {:.9g})", f.dt, dem.params.dt, ratio));
  k.substeps = static_cast<long>(whole);
  // The frozen-bed stage: default 20 flow-through times lx / U_b (paper section 4).
  const real through = k.u_bulk > 0 ? box.length(0) / k.u_bulk : 0.0;
  k.frozen_duration = s.real("frozen_duration", 20 * through, non_negative());
  // Its end: once the flow over the bed has developed (u*' steady over two windows of two
  // flow-through times, v' near the bed at least 0.3 u*'), or at the limit (warned then).
  k.frozen_until_developed =
      s.choice("frozen_end", "developed", {"developed", "duration"}) == "developed";
  DevelopmentCriterion& dc = k.development;
  dc.window = s.real("frozen_window", through > 0 ? 2 * through : 0.1 * k.frozen_duration,
                     non_negative());
  if (k.frozen_duration > 0 && !(dc.window > 0))
    s.fail("frozen_window", "must be > 0 with a frozen-bed stage");
  dc.tolerance = s.real("frozen_tolerance", 0.05, positive());
  dc.v_floor = s.real("frozen_v_floor", 0.3, non_negative());
  return c;
}

}  // namespace sandflow::cases
