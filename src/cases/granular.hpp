#pragma once
// A granular (dry DEM) case for the driver: the grains of dem::System after the bed
// preparation stages, stepped until every mobile grain is at rest. The avalanching test of the
// paper's appendix (cases/avalanche.toml) is one; the quiescent water of the paper is added by
// the coupled case.
#include <memory>

#include "cases/bed_preparation.hpp"
#include "config/config.hpp"
#include "dem/system.hpp"
#include "driver/simulation.hpp"

namespace sandflow::cases {

struct RestCriterion {
  real stop_speed = 1e-6;  // finished when every mobile grain has |u| below this [m/s]
  real min_time = 0.01;    // ... and at least this much time has passed since release [s]
  long check_every = 100;  // steps between checks
};

class GranularSimulation final : public Simulation {
 public:
  /// Reads and checks [dem], [material], [domain] (the DEM engine), [granular] and the bed
  /// preparation sections; `cfg` must outlive the simulation until prepare().
  explicit GranularSimulation(Config& cfg);

  /// Builds the bed up to settling (build_bed): fresh runs only; a restart calls load().
  void prepare() override;
  /// "settle" (collisions only, until the settling criterion or [bed.settle] t_max; the gate,
  /// if any, is removed at its end), then "release"; only "release" for a bed read from a file.
  std::vector<StageSpec> stages() const override;
  void begin_stage(int k) override;
  bool stage_done(int k) const override;
  std::vector<std::pair<std::string, std::string>> derived() const override;
  std::uint64_t memory_bytes() const override;
  std::vector<std::string> warnings() const override;
  double time() const override { return sys_.time(); }
  long step_count() const override { return sys_.step_count(); }
  double dt() const override { return sys_.dt(); }
  void advance() override;
  bool finished() const override { return finished_; }
  std::vector<std::pair<std::string, double>> diagnostics() override;
  void write_snapshot(const std::filesystem::path& dir, int index) override;
  void save(ArchiveWriter& w) const override;
  void load(const ArchiveReader& r) override;
  std::string status() override;

  dem::System& system() { return sys_; }
  const dem::System& system() const { return sys_; }

 private:
  void check_rest();
  Config* cfg_;
  dem::System sys_;
  bool settling() const { return settle_stage_ && stage_ == 0; }
  BedReport plan_;  // what the preparation stages will build (counts), from the config
  BedBuild bed_;    // the grains held out of the gate, the settling parameters
  SettleMonitor monitor_;
  RestCriterion rest_;
  bool settle_stage_ = true;  // false: the bed comes from [bed.initial] from
  int stage_ = 0;
  real release_time_ = 0;  // start of the release stage [s]
  long release_step_ = 0;
  bool finished_ = false;
  real max_speed_ = 0;
};

/// The factory the driver calls for `case.type = "granular"` configs.
std::unique_ptr<Simulation> make_granular(Config& cfg);

}  // namespace sandflow::cases
