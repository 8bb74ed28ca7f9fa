#include "coupling/settling.hpp"

#include "core/error.hpp"
#include "coupling/root.hpp"

namespace sandflow::coupling {

real settling_velocity(DragLaw law, real eps_f, Grain grain, FluidProps fluid, real g) {
  if (!(grain.rho_s > fluid.rho_f) || !(g > 0))
    throw RunError("settling_velocity needs rho_s > rho_f and g > 0");
  const real weight = (grain.rho_s - fluid.rho_f) * sphere_volume(grain.d) * g;
  return with_drag_law(law, [&](auto drag) {
    // K(w) w grows with w: double the upper end until it brackets the balance.
    const auto excess = [&](real w) {
      return drag(eps_f, w, grain.d, fluid.rho_f, fluid.nu) * w - weight;
    };
    real hi = 1e-3;
    while (excess(hi) < 0 && hi < 1e6) hi *= 2;
    return bracketed_root(excess, 0, hi, 1e-12 * hi);
  });
}

}  // namespace sandflow::coupling
