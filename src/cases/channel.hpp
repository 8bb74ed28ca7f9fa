#pragma once
// The turbulent channel case as a Simulation: LES (or DNS / laminar) of a channel periodic in
// x and z, no-slip bottom, free-slip or no-slip top (or an all-periodic box), driven at
// constant discharge or by a fixed mean pressure gradient.
#include <memory>
#include <optional>

#include "config/config.hpp"
#include "driver/simulation.hpp"
#include "cases/channel_config.hpp"
#include "fluid/flow_solver.hpp"
#include "cases/statistics.hpp"

namespace sandflow::cases {

class ChannelFlow : public Simulation {
 public:
  /// Reads and checks the config only; fields are allocated by prepare() or load(). The flow
  /// is decomposed over the ranks of `comm` (slabs in z); the root writes the output.
  explicit ChannelFlow(ChannelSpec spec, const Comm& comm = Comm::world());

  void prepare() override;
  std::vector<std::pair<std::string, std::string>> derived() const override;
  std::uint64_t memory_bytes() const override;
  std::vector<std::string> warnings() const override;
  double time() const override { return flow_ ? flow_->time() : 0.0; }
  long step_count() const override { return flow_ ? flow_->steps() : 0; }
  double dt() const override { return flow_ ? flow_->dt() : spec_.flow.dt; }
  void advance() override;
  std::vector<std::pair<std::string, double>> diagnostics() override;
  /// fluid_NNNNNN.h5/.xmf (velocity, pressure [Pa], nu_t, k at cell centres) and, once
  /// statistics have samples, fluid_profiles.csv.
  void write_snapshot(const std::filesystem::path& dir, int index) override;
  void save(ArchiveWriter& w) const override;
  void load(const ArchiveReader& r) override;
  std::string status() override;

  const FlowSolver& flow() const { return *flow_; }
  FlowSolver& flow() { return *flow_; }
  const ChannelStatistics& statistics() const { return *stats_; }
  const ChannelSpec& spec() const { return spec_; }
  /// Half-height of the equivalent closed channel: ly/2 (no-slip top) or ly (free-slip top).
  real half_height() const;
  /// Friction velocities from the instantaneous bottom-wall shear and from the driving force.
  real utau_wall() const;
  real utau_force() const;

 private:
  void build();
  ChannelSpec spec_;
  const Comm& comm_;
  grid::Grid grid_;  // the whole domain
  std::unique_ptr<FlowSolver> flow_;
  std::optional<ChannelStatistics> stats_;
};

/// Reads [grid], [fluid], [initial], [statistics] (the driver reads [case], [run], [output]).
std::unique_ptr<Simulation> make_channel(Config& cfg);

}  // namespace sandflow::cases
