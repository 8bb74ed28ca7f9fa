#pragma once
// What the driver needs of a simulation (granular, fluid, coupled): advance one step, report
// diagnostics, write snapshots, save and load its complete state. Virtual at this level only:
// one call per time step, never inside a per-grain or per-cell loop.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/checkpoint.hpp"

namespace sandflow {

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
  /// Warnings about the set-up (printed by `check` and logged by `run`).
  virtual std::vector<std::string> warnings() const { return {}; }
  virtual double time() const = 0;
  virtual long step_count() const = 0;
  /// The step the driver advances by (the outer step: fluid step in coupled runs).
  virtual double dt() const = 0;
  virtual void advance() = 0;
  /// A case's own stop criterion (e.g. every grain at rest); the driver also stops at t_end.
  virtual bool finished() const { return false; }
  /// Global diagnostics for the CSV time series: (column, value), same columns every call.
  virtual std::vector<std::pair<std::string, double>> diagnostics() = 0;
  /// Writes snapshot number `index` into `dir` (HDF5 + XDMF).
  virtual void write_snapshot(const std::filesystem::path& dir, int index) = 0;
  virtual void save(io::CheckpointWriter& w) const = 0;
  virtual void load(const io::CheckpointReader& r) = 0;
  /// A short status for progress lines ("KE 1.2e-7 J, 3400 contacts").
  virtual std::string status() { return ""; }
};

}  // namespace sandflow
