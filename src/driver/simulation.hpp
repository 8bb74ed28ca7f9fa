#pragma once
// What the driver needs of a simulation (granular, fluid, coupled): advance one step, report
// diagnostics, write snapshots, save and load its complete state. Virtual at this level only:
// one call per time step, never inside a per-grain or per-cell loop.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/archive.hpp"

namespace sandflow {

/// One stage of a case (fixed layers, settling, frozen-bed flow, release ...): the driver runs
/// the stages in order, each with its own checkpoints, snapshots and progress line, until the
/// case says it is done or its time limit is reached. The last stage runs for [run] t_end.
struct StageSpec {
  std::string name;
  double max_duration = 0;  // simulated time limit of a stage before the last [s]; 0: none
  bool has_criterion = true;  // it may end before max_duration on a criterion (stage_done)
};

class Simulation {
 public:
  virtual ~Simulation() = default;
  /// Builds the initial state (bed preparation, settling, initial flow). Called for fresh runs
  /// only, after the whole config was validated; a restart loads the state instead. Constructing
  /// a Simulation must only read and check the config, so that `check` and errors are instant.
  virtual void prepare() {}
  /// Derived quantities for `sandflow check` and the run log: (name, value with unit).
  virtual std::vector<std::pair<std::string, std::string>> derived() const { return {}; }
  /// Estimated peak memory of the run [bytes] (state, solver work arrays, the transient copies
  /// of checkpoint and snapshot writing), from the config alone: `check`, `run` and `restart`
  /// refuse a case that cannot fit before anything is allocated (driver/memory_budget.hpp).
  virtual std::uint64_t memory_bytes() const = 0;
  /// `sandflow check` only: the cost of the run from a short timing on this machine, as
  /// (name, value) lines (none by default).
  virtual std::vector<std::pair<std::string, std::string>> cost_estimate() { return {}; }
  /// Warnings about the set-up (printed by `check` and logged by `run`).
  virtual std::vector<std::string> warnings() const { return {}; }
  /// The stages, in order (the default: a single stage, "run").
  virtual std::vector<StageSpec> stages() const { return {{"run", 0}}; }
  /// Starts stage k (not called again when a run resumes inside it).
  virtual void begin_stage(int /*k*/) {}
  /// True when stage k has met its own end criterion (stages before the last).
  virtual bool stage_done(int /*k*/) const { return false; }
  virtual double time() const = 0;
  virtual long step_count() const = 0;
  /// The step the driver advances by (the outer step: fluid step in coupled runs).
  virtual double dt() const = 0;
  virtual void advance() = 0;
  /// A case's own stop criterion in the last stage (e.g. every grain at rest); the driver also
  /// stops at t_end.
  virtual bool finished() const { return false; }
  /// Global diagnostics for the CSV time series: (column, value), same columns every call.
  virtual std::vector<std::pair<std::string, double>> diagnostics() = 0;
  /// Writes snapshot number `index` into `dir` (HDF5 + XDMF).
  virtual void write_snapshot(const std::filesystem::path& dir, int index) = 0;
  virtual void save(ArchiveWriter& w) const = 0;
  virtual void load(const ArchiveReader& r) = 0;
  /// Opens the case's own records in the run directory (e.g. the bed surface eta(x, t)) before
  /// the run; `resumed`: a restart from a checkpoint at `time`, whose later rows are dropped.
  virtual void open_records(const std::filesystem::path& /*run_dir*/, bool /*resumed*/,
                            double /*time*/) {}
  /// A short status for progress lines ("KE 1.2e-7 J, 3400 contacts").
  virtual std::string status() { return ""; }
};

}  // namespace sandflow
