#include "driver/driver.hpp"

#include <atomic>
#include <cmath>
#include <csignal>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"

namespace sandflow {

namespace {
std::atomic<bool> stop_requested{false};
extern "C" void on_stop_signal(int) { stop_requested = true; }
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

const char* describe(RunOutcome o) {
  switch (o) {
    case RunOutcome::reached_end: return "reached t_end";
    case RunOutcome::finished: return "the case's stop criterion was met";
    case RunOutcome::max_steps: return "reached max_steps";
    case RunOutcome::interrupted: return "interrupted by a signal (checkpoint written)";
  }
  return "?";
}

Driver::Driver(Simulation& sim, Schedule schedule, io::RunDir& dir)
    : sim_(sim), sched_(schedule), dir_(dir) {}

void Driver::write_checkpoint() {
  if (sim_.step_count() == last_checkpoint_step_) return;
  last_checkpoint_step_ = sim_.step_count();
  io::CheckpointWriter w;
  w.put("driver/snapshot_index", snapshot_index_);
  w.put("driver/step", sim_.step_count());
  sim_.save(w);
  w.write(dir_.checkpoint_file(sim_.step_count()));
  dir_.prune_checkpoints(static_cast<std::size_t>(sched_.checkpoint_keep));
}

void Driver::load(const io::CheckpointReader& r) {
  snapshot_index_ = r.get<int>("driver/snapshot_index");
  // Nothing is written again for the checkpoint's own step.
  last_snapshot_step_ = last_checkpoint_step_ = r.get<long>("driver/step");
}

void Driver::write_snapshot(bool provisional) {
  if (sim_.step_count() == last_snapshot_step_) return;
  last_snapshot_step_ = sim_.step_count();
  sim_.write_snapshot(dir_.snapshot_dir(), provisional ? snapshot_index_ : snapshot_index_++);
}

void Driver::record_diagnostics() {
  auto cols = sim_.diagnostics();
  for (const auto& [name, v] : cols)
    if (!std::isfinite(v))
      throw RunError(fmt::format("diagnostic '{}' is {} at t = {:.9g} s (step {}); the last good "
                                 "checkpoint is kept in {}",
                                 name, v, sim_.time(), sim_.step_count(),
                                 dir_.checkpoint_dir().string()));
  cols.insert(cols.begin(), {"step", static_cast<double>(sim_.step_count())});
  series_.append(sim_.time(), cols);
}

RunOutcome Driver::run(bool resumed) {
  if (resumed)
    series_.open(dir_.diagnostics_file(), sim_.time());
  else
    series_.create(dir_.diagnostics_file());
  if (resumed) {
    log::info("resuming at t = {:.9g} s, step {}", sim_.time(), sim_.step_count());
  } else {
    record_diagnostics();
    write_snapshot();
  }
  Progress progress("run", sim_.time(), sched_.t_end, sched_.progress_interval);
  const long step0 = sim_.step_count();
  RunOutcome outcome = RunOutcome::reached_end;
  // Stop at the step closest to t_end: half a step of slack avoids one extra step from rounding.
  while (sim_.time() + 0.5 * sim_.dt() < sched_.t_end) {
    const double t_prev = sim_.time();
    sim_.advance();
    const double t = sim_.time();
    if (sim_.step_count() % sched_.diagnostics_every == 0) record_diagnostics();
    if (sched_.snapshot_interval > 0 && crossed(t_prev, t, sched_.snapshot_interval))
      write_snapshot();
    if (sched_.checkpoint_interval > 0 && crossed(t_prev, t, sched_.checkpoint_interval))
      write_checkpoint();
    progress.update(t, sim_.step_count(), sim_.status());
    if (sim_.finished()) {
      outcome = RunOutcome::finished;
      break;
    }
    if (sched_.max_steps > 0 && sim_.step_count() - step0 >= sched_.max_steps) {
      outcome = RunOutcome::max_steps;
      break;
    }
    if (stop_requested) {
      outcome = RunOutcome::interrupted;
      break;
    }
  }
  // The state at the last step is always recorded: a row of diagnostics.csv (a restart keeps
  // it: the series is cut back to the checkpoint's time) and a snapshot. A stop before the end
  // (max_steps, signal) writes its snapshot under the next number without taking that number:
  // the continued run's next scheduled snapshot replaces it, so that the snapshots, and the
  // numbering in the checkpoints, are those of the uninterrupted run.
  if (sim_.step_count() % sched_.diagnostics_every != 0) record_diagnostics();
  write_snapshot(outcome == RunOutcome::max_steps || outcome == RunOutcome::interrupted);
  write_checkpoint();
  progress.finish(sim_.time(), sim_.step_count());
  log::info("run ended: {}", describe(outcome));
  return outcome;
}

}  // namespace sandflow
