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

SettleMonitor::SettleMonitor(const dem::System& sys, const SettleParams& prm)
    : check_every_(prm.check_every) {
  const auto& p = sys.particles();
  std::vector<double> sums(3, 0.0);  // mass, diameter, count of the mobile grains of all ranks
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed(i)) {
      sums[0] += p.mass[i];
      sums[1] += 2 * p.radius[i];
      sums[2] += 1;
    }
  if (sys.decomposed()) sys.comm().sum(sums);
  const real m_sum = sums[0], d_sum = sums[1];
  mobile_ = static_cast<long>(sums[2]);
  if (mobile_ == 0) {
    settled_ = true;
    return;
  }
  const real g = norm(sys.gravity());
  const real n = static_cast<real>(mobile_);
  threshold_ = std::isnan(prm.ke_per_grain) ? prm.ke_relative * (m_sum / n) * g * (d_sum / n)
                                            : prm.ke_per_grain;
}

bool SettleMonitor::after_step(const dem::System& sys, const std::string& label) {
  if (settled_) return true;
  if (++steps_ % check_every_ != 0) return false;
  const auto dg = sys.diagnostics();
  ke_ = (dg.kinetic_translational + dg.kinetic_rotational) / static_cast<real>(dg.mobile);
  if (!std::isfinite(ke_))
    throw RunError(fmt::format("[{}] kinetic energy is {} at t = {:.6g} s", label, ke_, sys.time()));
  if (ke_ > threshold_) fallen_ = true;
  settled_ = fallen_ && ke_ < threshold_;
  return settled_;
}

void SettleMonitor::save(ArchiveWriter& w, const std::string& pre) const {
  w.put(pre + "steps", steps_);
  w.put(pre + "ke", ke_);
  w.put(pre + "fallen", static_cast<int>(fallen_));
  w.put(pre + "settled", static_cast<int>(settled_));
}

void SettleMonitor::load(const ArchiveReader& r, const std::string& pre) {
  steps_ = r.get<long>(pre + "steps");
  ke_ = r.get<real>(pre + "ke");
  fallen_ = r.get<int>(pre + "fallen") != 0;
  settled_ = r.get<int>(pre + "settled") != 0;
}

SettleResult settle(dem::System& sys, const SettleParams& prm, const std::string& label) {
  SettleMonitor mon(sys, prm);
  SettleResult res;
  if (mon.mobile() == 0) return res;
  res.threshold = mon.threshold();
  const real t0 = sys.time();
  const long s0 = sys.step_count();
  Progress progress(label, t0, t0 + prm.t_max, prm.progress_s);
  log::info("[{}] settling {} grains until KE per grain < {:.3g} J or {:.3g} s", label,
            mon.mobile(), res.threshold, prm.t_max);
  while (sys.time() - t0 < prm.t_max) {
    sys.step();
    if (mon.after_step(sys, label)) break;
    if ((sys.step_count() - s0) % prm.check_every == 0 && sys.comm().any(progress.due(sys.step_count())))
      progress.update(sys.time(), sys.step_count(),
                      fmt::format("KE/grain {:.3g} J (target {:.3g})", mon.ke_per_grain(),
                                  res.threshold));
  }
  res.converged = mon.settled();
  res.ke_per_grain = mon.ke_per_grain();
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
