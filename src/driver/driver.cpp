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

Driver::Driver(Simulation& sim, Schedule schedule, io::RunDir& dir, const Comm& comm)
    : sim_(sim), sched_(schedule), comm_(comm), dir_(dir) {}

void Driver::write_checkpoint() {
  if (sim_.step_count() == last_checkpoint_step_) return;
  last_checkpoint_step_ = sim_.step_count();
  io::CheckpointWriter w;
  w.put("driver/snapshot_index", snapshot_index_);
  w.put("driver/step", sim_.step_count());
  w.put("driver/stage", stage_);
  w.put("driver/stage_t0", stage_t0_);
  w.put("driver/stage_started", static_cast<int>(stage_started_));
  sim_.save(w);
  if (!comm_.is_root()) return;
  w.write(dir_.checkpoint_file(sim_.step_count()));
  dir_.prune_checkpoints(static_cast<std::size_t>(sched_.checkpoint_keep));
}

void Driver::load(const ArchiveReader& r) {
  snapshot_index_ = r.get<int>("driver/snapshot_index");
  // Nothing is written again for the checkpoint's own step: its row of diagnostics.csv, its
  // snapshot and the checkpoint itself are there.
  last_snapshot_step_ = last_checkpoint_step_ = last_diagnostics_step_ =
      r.get<long>("driver/step");
  stage_ = r.get<int>("driver/stage");
  stage_t0_ = r.get<double>("driver/stage_t0");
  stage_started_ = r.get<int>("driver/stage_started") != 0;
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
  cols.insert(cols.begin(), {"stage", static_cast<double>(stage_)});
  cols.insert(cols.begin(), {"step", static_cast<double>(sim_.step_count())});
  if (comm_.is_root()) series_.append(sim_.time(), cols);
}

void Driver::record_stage_start() {
  if (!comm_.is_root()) return;
  stages_.append(sim_.time(), {{"stage", static_cast<double>(stage_)},
                               {"step", static_cast<double>(sim_.step_count())}});
}

bool Driver::run_stage(RunOutcome& outcome) {
  const auto specs = sim_.stages();
  const StageSpec& spec = specs[stage_];
  const bool last = stage_ + 1 == static_cast<int>(specs.size());
  if (!stage_started_) {
    sim_.begin_stage(stage_);
    stage_t0_ = sim_.time();
    stage_started_ = true;
    record_stage_start();
    log::info("stage {} of {}: {} (from t = {:.6g} s)", stage_ + 1, specs.size(), spec.name,
              stage_t0_);
    if (stage_ > 0) {  // the state at the boundary (e.g. the settled bed), and a restart point
      write_snapshot();
      write_checkpoint();
    }
  }
  // The last stage runs for t_end, an earlier one until its criterion or its time limit.
  const double limit = last ? sched_.t_end : spec.max_duration;
  const double t0 = stage_t0_;
  const bool timed = last || limit > 0;
  Progress progress(spec.name, sim_.time(), t0 + (timed ? limit : 0), sched_.progress_interval);
  const long step0 = sim_.step_count();
  // Stop at the step closest to the limit: half a step of slack avoids one extra step from
  // rounding.
  while (!timed || sim_.time() - t0 + 0.5 * sim_.dt() < limit) {
    if (!last && sim_.stage_done(stage_)) break;
    const double t_prev = sim_.time();
    sim_.advance();
    const double t = sim_.time();
    if (sim_.step_count() % sched_.diagnostics_every == 0) record_diagnostics();
    if (sched_.snapshot_interval > 0 && crossed(t_prev - t0, t - t0, sched_.snapshot_interval))
      write_snapshot();
    if (sched_.checkpoint_interval > 0 && crossed(t_prev - t0, t - t0, sched_.checkpoint_interval))
      write_checkpoint();
    // What any rank asks this step, in one vote: a checkpoint (SIGUSR1), a progress line (its
    // status costs a pass over the grains and is collective: only when one is due), a stop.
    enum : std::uint32_t { ask_checkpoint = 1, ask_progress = 2, ask_stop = 4 };
    const std::uint32_t asks = comm_.any_bits(
        (checkpoint_requested.exchange(false) ? ask_checkpoint : 0u) |
        (progress.due(sim_.step_count()) ? ask_progress : 0u) | (stop_signal != 0 ? ask_stop : 0u));
    if (asks & ask_checkpoint) {
      write_checkpoint();
      log::info("SIGUSR1: checkpoint at step {} (t = {:.9g} s) in {}; the run goes on",
                sim_.step_count(), t, dir_.checkpoint_dir().string());
    }
    if (asks & ask_progress) progress.update(t, sim_.step_count(), sim_.status());
    bool stop = true;
    if (last && sim_.finished()) outcome = RunOutcome::finished;
    else if (sched_.max_steps > 0 && sim_.step_count() - run_step0_ >= sched_.max_steps)
      outcome = RunOutcome::max_steps;
    else if (asks & ask_stop) outcome = RunOutcome::interrupted;
    else stop = false;
    if (stop) {
      progress.finish(sim_.time(), sim_.step_count());
      return true;
    }
  }
  progress.finish(sim_.time(), sim_.step_count());
  if (!last)
    log::info("stage {} ({}) ended at t = {:.6g} s after {} steps{}", stage_ + 1, spec.name,
              sim_.time(), sim_.step_count() - step0,
              sim_.stage_done(stage_) ? ": its criterion met"
              : spec.has_criterion    ? ": time limit reached before its criterion"
                                      : ": its set duration");
  return last;
}

bool Driver::ended() const {
  // In the last stage: its step closest to t_end (half a step of slack: no extra step from
  // rounding).
  return sim_.time() - stage_t0_ + 0.5 * sim_.dt() >= sched_.t_end;
}

RunOutcome Driver::run(bool resumed) {
  const int n = static_cast<int>(sim_.stages().size());
  const bool in_last_stage = stage_started_ && stage_ + 1 == n;
  if (resumed && in_last_stage && (ended() || sim_.finished())) {
    // A finished run restarted unchanged: nothing is stepped or written.
    const RunOutcome o = ended() ? RunOutcome::reached_end : RunOutcome::finished;
    log::info("the run has already ended ({}) at t = {:.9g} s, step {}: nothing to do (extend "
              "it with --set run.t_end=...)",
              describe(o), sim_.time(), sim_.step_count());
    return o;
  }
  if (comm_.is_root()) {
    if (resumed) {
      series_.open(dir_.diagnostics_file(), sim_.time());
      stages_.open(dir_.stages_file(), sim_.time());
    } else {
      series_.create(dir_.diagnostics_file());
      stages_.create(dir_.stages_file());
    }
  }
  sim_.open_records(dir_.root(), resumed, sim_.time());
  if (resumed) {
    log::info("resuming at t = {:.9g} s, step {}, stage {}", sim_.time(), sim_.step_count(),
              stage_ + 1);
  } else {
    record_diagnostics();
    write_snapshot();
  }
  run_step0_ = sim_.step_count();
  RunOutcome outcome = RunOutcome::reached_end;
  while (!run_stage(outcome)) {
    // Stage done: the next one starts, and a checkpoint marks the boundary.
    if (stage_ + 1 >= n) break;
    ++stage_;
    stage_started_ = false;
    if (sched_.max_steps > 0 && sim_.step_count() - run_step0_ >= sched_.max_steps) {
      outcome = RunOutcome::max_steps;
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
  if (outcome == RunOutcome::interrupted)
    log::info("{} received: stopped at step {} (t = {:.9g} s), checkpoint {} written; continue "
              "with: sandflow restart {}",
              signal_name(stop_signal), sim_.step_count(), sim_.time(),
              dir_.checkpoint_file(sim_.step_count()).string(), dir_.root().string());
  log::info("run ended: {}", describe(outcome));
  return outcome;
}

}  // namespace sandflow
