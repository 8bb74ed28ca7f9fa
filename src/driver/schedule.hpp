#pragma once
// When a run stops and when it writes: the [run] and [output] sections.
#include "config/config.hpp"

namespace sandflow {

struct Schedule {
  double t_end = 0;               // [run] t_end: simulated time at which the run stops [s]
  long max_steps = 0;             // [run] max_steps: stop after this many steps (0: no limit)
  double snapshot_interval = 0;   // [output] snapshot_interval [s] (0: only the final one)
  long diagnostics_every = 100;   // [output] diagnostics_every [steps]
  double checkpoint_interval = 0; // [output] checkpoint_interval [s] (0: only the final one)
  long checkpoint_keep = 3;       // [output] checkpoint_keep: newest checkpoints kept
  double progress_interval = 10;  // [output] progress_interval: wall seconds between lines

  static Schedule from_config(Config& cfg);
};

/// True when the step from t_prev to t crossed a multiple of `interval` (interval > 0).
/// Depends on the simulated times only, so a restarted run writes at the same steps.
bool crossed(double t_prev, double t, double interval);

}  // namespace sandflow
