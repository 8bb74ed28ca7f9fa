#pragma once
// The driver: runs a Simulation's stages in order to the end of the last one on the Schedule,
// writing diagnostics, snapshots and checkpoints, printing progress, and leaving a checkpoint
// behind whatever way the run ends (its end, a stop criterion, a signal, or an error: then the
// last good checkpoint stays). Simulated time runs on across the stages; the snapshot and
// checkpoint intervals and t_end count from the start of the stage in progress, and
// RUN/stages.csv records when each stage started (diagnostics.csv has a `stage` column).
// On several ranks every rank runs the driver (the simulation's steps, diagnostics, snapshots
// and checkpoints are collective) and the root alone writes files; a signal to any rank stops
// or checkpoints all of them at the same step.
#include "core/comm.hpp"
#include "driver/schedule.hpp"
#include "driver/simulation.hpp"
#include "io/run_dir.hpp"
#include "io/time_series.hpp"

namespace sandflow {

enum class RunOutcome { reached_end, finished, max_steps, interrupted };

class Driver {
 public:
  /// `comm`: the ranks the simulation is decomposed over (it must be the simulation's).
  Driver(Simulation& sim, Schedule schedule, io::RunDir& dir, const Comm& comm = Comm::self());
  /// Runs from the simulation's current state. A resumed run appends to the existing output.
  RunOutcome run(bool resumed);
  /// The driver's own state from a checkpoint (snapshot numbering).
  void load(const ArchiveReader& r);

 private:
  void write_checkpoint();
  /// A provisional snapshot (at a stop) is written under the next number without taking it.
  void write_snapshot(bool provisional = false);
  void record_diagnostics();
  /// Runs stage stage_ from the simulation's current state; true when the run must stop
  /// (its outcome in `outcome`).
  bool run_stage(RunOutcome& outcome);
  void record_stage_start();
  /// In the last stage: it has reached the step closest to t_end.
  bool ended() const;
  Simulation& sim_;
  Schedule sched_;
  const Comm& comm_;
  io::RunDir& dir_;
  io::TimeSeries series_, stages_;
  int snapshot_index_ = 0;
  int stage_ = 0;                  // the stage in progress
  long run_step0_ = 0;             // step count when this process started running
  double stage_t0_ = 0;            // its start time [s]
  bool stage_started_ = false;     // begin_stage() done for stage_ (false: not yet)
  // No duplicates at the end, nor of the checkpoint's step after a restart.
  long last_snapshot_step_ = -1, last_checkpoint_step_ = -1, last_diagnostics_step_ = -1;
};

/// Installs the handlers the driver answers after each step: SIGINT and SIGTERM make it write a
/// checkpoint and a snapshot and stop (RunOutcome::interrupted); a second one stops at once.
/// SIGUSR1 makes it write a checkpoint and go on.
void install_stop_handlers();

const char* describe(RunOutcome o);

}  // namespace sandflow
