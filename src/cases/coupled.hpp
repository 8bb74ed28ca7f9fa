#pragma once
// The coupled LES-DEM case for the driver (paper sections 2 and 4): the grains of dem::System
// and the water of fluid::FlowSolver joined by CoupledStep, run as stages
//   settle       the mobile grains fall and settle without fluid (collisions only)
//   frozen_flow  the flow develops over the bed with every grain frozen, until it has developed
//                by the criterion of flow_development.hpp, at most [coupling] frozen_duration
//                (the paper: 20 flow-through times); the skin-friction shear velocity u*' is
//                recorded here
//   release      the grains are free: four-way coupling, for [run] t_end
// (settle is skipped for a bed read from a file, frozen_flow when frozen_duration = 0: the
// avalanche in quiescent water).
#include <memory>

#include "cases/bed_preparation.hpp"
#include "cases/bed_seed.hpp"
#include "cases/coupled_config.hpp"
#include "cases/coupled_step.hpp"
#include "cases/flow_development.hpp"
#include "cases/settle.hpp"
#include "analysis/bed_surface.hpp"
#include "core/comm.hpp"
#include "driver/simulation.hpp"

namespace sandflow::cases {

class CoupledSimulation final : public Simulation {
 public:
  /// Reads and checks every section; `cfg` must outlive the simulation until prepare().
  /// On the ranks of `comm` (the grains and the fluid in the same z slabs when it has several).
  explicit CoupledSimulation(Config& cfg, const Comm& comm = Comm::world());

  void prepare() override;
  std::vector<StageSpec> stages() const override;
  void begin_stage(int k) override;
  bool stage_done(int k) const override;
  std::vector<std::pair<std::string, std::string>> derived() const override;
  std::uint64_t memory_bytes() const override;
  /// A short timing (half a second): the DEM step on a resting block of the case's grains (3
  /// fixed and 5 mobile fcc layers, ~2,000 grains), the fluid step on the case's grid, scaled
  /// to the case's grains and steps.
  std::vector<std::pair<std::string, std::string>> cost_estimate() override;
  std::vector<std::string> warnings() const override;
  double time() const override { return time_; }
  long step_count() const override { return steps_; }
  double dt() const override;
  void advance() override;
  std::vector<std::pair<std::string, double>> diagnostics() override;
  /// particles_NNNNNN and fluid_NNNNNN (velocity, pressure [Pa], eps_s, nu_t, k at cell centres).
  void write_snapshot(const std::filesystem::path& dir, int index) override;
  void save(ArchiveWriter& w) const override;
  void load(const ArchiveReader& r) override;
  std::string status() override;
  /// RUN/bed_surface.csv: eta(x, t) at the eps_s = 0.1 iso-surface every [output] bed_interval
  /// in the wet stages (the space-time diagram of the bed).
  void open_records(const std::filesystem::path& run_dir, bool resumed, double time) override;

  dem::System& system() { return sys_; }
  fluid::FlowSolver& flow() { return *flow_; }
  CoupledStep& coupler() { return *step_; }
  const CoupledSpec& spec() const { return spec_; }
  const grid::Grid& grid() const { return *grid_; }
  /// The bed shear velocity from the driving force, sqrt(|f_drive| H_b): the force on the fluid
  /// column above the bed per unit bed area, as `analyze bedforms` has it [m/s].
  real shear_velocity() const;
  /// Skin-friction shear velocity u*' over the frozen bed: the mean of shear_velocity() over the
  /// last closed window of the development criterion (0 before) [m/s].
  real skin_friction_velocity() const { return development_.u_star(); }

 private:
  enum class Phase { settle, frozen, release };
  Phase phase() const { return phases_[stage_]; }
  void build();
  void check_grains_in_domain() const;
  void check_solid_fraction() const;
  /// H_b ([coupling] flow_depth; ly without one).
  real flow_depth() const;
  const Comm& comm_;
  Config* cfg_;
  dem::System sys_;
  BedReport plan_;
  CoupledSpec spec_;
  std::unique_ptr<grid::Grid> grid_;
  std::unique_ptr<fluid::FlowSolver> flow_;
  std::unique_ptr<CoupledStep> step_;
  BedBuild bed_;
  BedSeed seed_;  // [bed.seed]: carved into the bed as the water starts
  SettleMonitor monitor_;
  std::vector<Phase> phases_;
  int stage_ = 0;
  double time_ = 0, stage_t0_ = 0;
  long steps_ = 0;
  DevelopmentMonitor development_;  // the frozen stage's turbulence criterion
  int reference_row_ = 0;            // its row near the bed
  double bed_interval_ = 0;  // [s]
  double t_end_ = 0;         // [run] t_end: the release stage's length [s]
  std::unique_ptr<analysis::BedSurfaceRecorder> bed_surface_;
};

std::unique_ptr<Simulation> make_coupled(Config& cfg);

}  // namespace sandflow::cases
