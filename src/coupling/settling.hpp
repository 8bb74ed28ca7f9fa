#pragma once
// Settling velocity from the drag law's own force balance: a grain falling at w relative to the
// fluid, in a suspension of fluid fraction eps_f, feels K(eps_f, w) w = (rho_s - rho_f) V_p g
// (drag against submerged weight: buoyancy with the fluid's weight, as in the fluid's model B,
// drag.hpp). For eps_f = 1 this is the lone grain's terminal velocity (paper Table 1: 0.06 m/s).
#include "core/types.hpp"
#include "coupling/drag.hpp"

namespace sandflow::coupling {

struct Grain {
  real d, rho_s;
};

/// The slip w > 0 of the force balance, to 1e-12 relative (RunError if rho_s <= rho_f).
real settling_velocity(DragLaw law, real eps_f, Grain grain, FluidProps fluid, real g);

}  // namespace sandflow::coupling
