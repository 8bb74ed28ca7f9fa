#include "driver/driver.hpp"

#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"

namespace sandflow {

namespace {
// Set by the handlers, read by the driver after each step (lock-free atomics: signal-safe).
std::atomic<int> stop_signal{0};
std::atomic<bool> checkpoint_requested{false};

extern "C" void on_stop_signal(int sig) {
  // The first SIGINT/SIGTERM asks for a stop after the step; a second one stops at once, by the
  // default action (the exit status then says which signal).
  if (stop_signal.exchange(sig) != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}
extern "C" void on_checkpoint_signal(int) { checkpoint_requested = true; }

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGUSR1: return "SIGUSR1";
  }
  return "a signal";
}

void handle(int sig, void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // interrupted reads and writes go on
  if (sigaction(sig, &sa, nullptr) != 0)
    throw RunError(fmt::format("cannot install the handler of {}: {}", signal_name(sig),
                               std::strerror(errno)));
}
}  // namespace

void install_stop_handlers() {
  handle(SIGINT, on_stop_signal);
  handle(SIGTERM, on_stop_signal);
  handle(SIGUSR1, on_checkpoint_signal);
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
  // Nothing is written again for the checkpoint's own step: its row of diagnostics.csv, its
  // snapshot and the checkpoint itself are there.
  last_snapshot_step_ = last_checkpoint_step_ = last_diagnostics_step_ =
      r.get<long>("driver/step");
}

void Driver::write_snapshot(bool provisional) {
  if (sim_.step_count() == last_snapshot_step_) return;
  last_snapshot_step_ = sim_.step_count();
  sim_.write_snapshot(dir_.snapshot_dir(), provisional ? snapshot_index_ : snapshot_index_++);
}

void Driver::record_diagnostics() {
  if (sim_.step_count() == last_diagnostics_step_) return;
  last_diagnostics_step_ = sim_.step_count();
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

bool Driver::ended() const {
  // Half a step of slack: the step closest to t_end is the last (no extra step from rounding).
  return sim_.time() + 0.5 * sim_.dt() >= sched_.t_end;
}

RunOutcome Driver::run(bool resumed) {
  if (resumed && (ended() || sim_.finished())) {
    // A finished run restarted unchanged: nothing is stepped or written.
    const RunOutcome o = ended() ? RunOutcome::reached_end : RunOutcome::finished;
    log::info("the run has already ended ({}) at t = {:.9g} s, step {}: nothing to do (extend "
              "it with --set run.t_end=...)",
              describe(o), sim_.time(), sim_.step_count());
    return o;
  }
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
  while (!ended()) {
    const double t_prev = sim_.time();
    sim_.advance();
    const double t = sim_.time();
    if (sim_.step_count() % sched_.diagnostics_every == 0) record_diagnostics();
    if (sched_.snapshot_interval > 0 && crossed(t_prev, t, sched_.snapshot_interval))
      write_snapshot();
    if (sched_.checkpoint_interval > 0 && crossed(t_prev, t, sched_.checkpoint_interval))
      write_checkpoint();
    if (checkpoint_requested.exchange(false)) {
      write_checkpoint();
      log::info("SIGUSR1: checkpoint at step {} (t = {:.9g} s) in {}; the run goes on",
                sim_.step_count(), t, dir_.checkpoint_dir().string());
    }
    progress.update(t, sim_.step_count(), sim_.status());
    if (sim_.finished()) {
      outcome = RunOutcome::finished;
      break;
    }
    if (sched_.max_steps > 0 && sim_.step_count() - step0 >= sched_.max_steps) {
      outcome = RunOutcome::max_steps;
      break;
    }
    if (stop_signal != 0) {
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
  if (outcome == RunOutcome::interrupted)
    log::info("{} received: stopped at step {} (t = {:.9g} s), checkpoint {} written; continue "
              "with: sandflow restart {}",
              signal_name(stop_signal), sim_.step_count(), sim_.time(),
              dir_.checkpoint_file(sim_.step_count()).string(), dir_.root().string());
  log::info("run ended: {}", describe(outcome));
  return outcome;
}

}  // namespace sandflow
