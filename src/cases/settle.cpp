#include "cases/settle.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"

namespace sandflow::cases {

SettleParams read_settle(Section s) {
  SettleParams p;
  if (s.has("ke_per_grain")) {
    p.ke_per_grain = s.real("ke_per_grain", 0.0, positive());
    if (s.has("ke_relative")) s.fail("ke_relative", "give ke_per_grain or ke_relative, not both");
  } else {
    p.ke_relative = s.real("ke_relative", p.ke_relative, positive());
  }
  p.t_max = s.real("t_max", p.t_max, positive());
  p.check_every = s.integer("check_every", p.check_every, between(1, 1e9));
  p.progress_s = s.real("progress_interval", p.progress_s, positive());
  return p;
}

SettleResult settle(dem::System& sys, const SettleParams& prm, const std::string& label) {
  const auto& p = sys.particles();
  real m_sum = 0, d_sum = 0;
  long mobile = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed(i)) {
      m_sum += p.mass[i];
      d_sum += 2 * p.radius[i];
      ++mobile;
    }
  SettleResult res;
  if (mobile == 0) return res;
  const real g = norm(sys.gravity());
  res.threshold = std::isnan(prm.ke_per_grain)
                      ? prm.ke_relative * (m_sum / static_cast<real>(mobile)) * g *
                            (d_sum / static_cast<real>(mobile))
                      : prm.ke_per_grain;
  const real t0 = sys.time();
  const long s0 = sys.step_count();
  Progress progress(label, t0, t0 + prm.t_max, prm.progress_s);
  log::info("[{}] settling {} grains until KE per grain < {:.3g} J or {:.3g} s", label, mobile,
            res.threshold, prm.t_max);
  bool fallen = false;
  while (sys.time() - t0 < prm.t_max) {
    sys.run(prm.check_every);
    const auto dg = sys.diagnostics();
    res.ke_per_grain =
        (dg.kinetic_translational + dg.kinetic_rotational) / static_cast<real>(dg.mobile);
    if (!std::isfinite(res.ke_per_grain))
      throw RunError(fmt::format("[{}] kinetic energy is {} at t = {:.6g} s", label,
                                 res.ke_per_grain, sys.time()));
    if (res.ke_per_grain > res.threshold) fallen = true;
    progress.update(sys.time(), sys.step_count(),
                    fmt::format("KE/grain {:.3g} J (target {:.3g}), {} contacts",
                                res.ke_per_grain, res.threshold, dg.contacts));
    if (fallen && res.ke_per_grain < res.threshold) {
      res.converged = true;
      break;
    }
  }
  res.time = sys.time() - t0;
  res.steps = sys.step_count() - s0;
  if (res.converged)
    log::info("[{}] settled after {:.4g} s ({} steps): KE per grain {:.3g} J", label, res.time,
              res.steps, res.ke_per_grain);
  else
    log::warn("[{}] not settled within t_max = {:.4g} s: KE per grain {:.3g} J > {:.3g} J; "
              "going on with this state",
              label, prm.t_max, res.ke_per_grain, res.threshold);
  return res;
}

}  // namespace sandflow::cases
