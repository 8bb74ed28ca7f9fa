#include "cases/channel_config.hpp"

#include <cmath>

namespace sandflow::cases {

ChannelSpec read_channel_spec(Config& cfg, const Box* domain) {
  ChannelSpec c;
  {
    Section s = cfg.section("grid");
    c.grid.nx = static_cast<int>(s.require_integer("nx", between(1, 1 << 14)));
    c.grid.ny = static_cast<int>(s.require_integer("ny", between(2, 1 << 14)));
    c.grid.nz = static_cast<int>(s.require_integer("nz", between(1, 1 << 14)));
    if (domain) {  // one description of the box: the lengths are those of [domain]
      for (const char* key : {"lx", "ly", "lz"})
        if (s.has(key)) s.fail(key, "the grid's lengths come from [domain] lo and hi in this case");
      c.grid.lx = domain->length(0);
      c.grid.ly = domain->length(1);
      c.grid.lz = domain->length(2);
    } else {
      c.grid.lx = s.require_real("lx", positive());
      c.grid.ly = s.require_real("ly", positive());
      c.grid.lz = s.require_real("lz", positive());
    }
    c.grid.law = grid::stretch_from_string(
        s.choice("stretching", "tanh_bottom", {"uniform", "tanh_bottom", "tanh_both"}));
    c.grid.beta = s.real("beta", 2.0, {0.0, 10.0, true, false});
  }
  {
    Section s = cfg.section("fluid");
    FlowParams& f = c.flow;
    f.nu = s.real("nu", 1.5e-6, positive());
    c.rho = s.real("rho", 1000, positive());
    f.sgs.model =
        fluid::sgs_model_from_string(s.choice("sgs", "k_equation", fluid::sgs_model_names()));
    f.sgs.ck = s.real("ck", 0.094, positive());
    f.sgs.ce = s.real("ce", 1.048, positive());
    f.sgs.cs = s.real("cs", 0.1, positive());
    f.sgs.a_plus = s.real("a_plus", 26, positive());
    f.sgs.cv = s.real("cv", 0.025, positive());
    f.sgs.cw = s.real("cw", 0.325, positive());
    f.sgs.dynamic_interval = static_cast<int>(s.integer("dynamic_interval", 5, between(1, 1000)));
    f.sgs.van_driest_delta = s.choice("delta", "van_driest", {"van_driest", "cube_root"}) == "van_driest";
    const std::string top = s.choice("top", "free_slip", {"free_slip", "no_slip", "periodic"});
    f.walls.top = fluid::wall_from_string(top);
    f.walls.bottom = top == "periodic" ? Wall::periodic : Wall::no_slip;
    c.grid.periodic_y = top == "periodic";
    if (c.grid.periodic_y && c.grid.law != grid::Stretch::uniform)
      cfg.section("grid").fail("stretching", "must be \"uniform\" when [fluid] top = \"periodic\"");
    const bool has_ub = s.has("u_bulk"), has_dpdx = s.has("dpdx");
    if (has_ub == has_dpdx)
      s.fail(has_ub ? "dpdx" : "u_bulk",
             "give exactly one of u_bulk (constant discharge) and dpdx (fixed pressure gradient)");
    if (has_ub) {
      f.forcing = Forcing::bulk_velocity;
      f.u_bulk = s.require_real("u_bulk", non_negative());
    } else {
      f.forcing = Forcing::pressure_gradient;
      f.f_fixed = -s.require_real("dpdx", any_value()) / c.rho;
    }
    f.dt = s.real("dt", 5e-4, positive());
    f.adapt_dt = s.boolean("adapt_dt", false);
    f.cfl = s.real("cfl", 0.5, {0.0, 2.0, true, false});
    f.cfl_max = s.real("cfl_max", 1.0, {0.0, 10.0, true, false});
    if (f.adapt_dt && f.cfl > f.cfl_max) s.fail("cfl", "must not exceed cfl_max");
  }
  {
    Section s = cfg.section("initial");
    c.initial.seed = s.integer("seed", 1, non_negative());
    c.initial.amplitude = s.real("amplitude", 0.1, between(0, 2));
    c.initial.profile =
        s.choice("profile", "turbulent", {"turbulent", "laminar"}) == "laminar"
            ? InitialProfile::laminar
            : InitialProfile::turbulent;
    if (c.flow.forcing == Forcing::bulk_velocity)
      c.initial.velocity = s.real("velocity", c.flow.u_bulk, non_negative());
    else
      c.initial.velocity = s.require_real("velocity", non_negative());
  }
  {
    Section s = cfg.section("statistics");
    c.statistics.start = s.real("start", 0, non_negative());
    c.statistics.interval = s.integer("interval", 10, at_least(1));
  }
  return c;
}

}  // namespace sandflow::cases
