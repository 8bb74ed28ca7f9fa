#include "driver/schedule.hpp"

#include <cmath>

namespace sandflow {

Schedule Schedule::from_config(Config& cfg) {
  Schedule s;
  auto run = cfg.section("run");
  s.t_end = run.require_real("t_end", positive());
  s.max_steps = run.integer("max_steps", 0, non_negative());
  auto out = cfg.section("output");
  s.snapshot_interval = out.real("snapshot_interval", 0.0, non_negative());
  s.diagnostics_every = out.integer("diagnostics_every", 100, at_least(1));
  s.checkpoint_interval = out.real("checkpoint_interval", 0.0, non_negative());
  s.checkpoint_keep = out.integer("checkpoint_keep", 3, at_least(1));
  s.progress_interval = out.real("progress_interval", 10.0, positive());
  return s;
}

bool crossed(double t_prev, double t, double interval) {
  // A relative slack of 1e-9 steps keeps t = k * interval reached by rounding on the right side.
  const double slack = 1e-9 * (t - t_prev);
  return std::floor((t + slack) / interval) > std::floor((t_prev + slack) / interval);
}

}  // namespace sandflow
