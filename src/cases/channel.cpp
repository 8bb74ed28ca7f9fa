#include "cases/channel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "cases/fluid_output.hpp"
#include "cases/initial_condition.hpp"
#include "io/field_snapshot.hpp"

namespace sandflow::cases {

ChannelFlow::ChannelFlow(ChannelSpec spec, const Comm& comm)
    : spec_(std::move(spec)), comm_(comm), grid_(spec_.grid.make()) {
  field::Decomposition(comm_, grid_.nz);  // refuses a split thinner than the halo, before a run
}

void ChannelFlow::build() {
  if (flow_) return;
  flow_ = std::make_unique<FlowSolver>(grid_, spec_.flow, comm_);
  stats_.emplace(grid_.ny);
}

void ChannelFlow::prepare() {
  build();
  set_initial_condition(*flow_, spec_.initial);
}

real ChannelFlow::half_height() const {
  return spec_.flow.walls.top == Wall::no_slip ? 0.5 * grid_.ly : grid_.ly;
}

real ChannelFlow::utau_wall() const { return std::sqrt(std::abs(flow_->wall_shear_bottom())); }

real ChannelFlow::utau_force() const {
  return std::sqrt(std::abs(flow_->driving() * half_height()));
}

std::vector<std::pair<std::string, std::string>> ChannelFlow::derived() const {
  const auto& f = spec_.flow;
  const real h = half_height(), U = spec_.initial.velocity;
  std::vector<std::pair<std::string, std::string>> d;
  d.emplace_back("cells", fmt::format("{} x {} x {} = {}", grid_.nx, grid_.ny, grid_.nz, grid_.cells()));
  real dy_max = 0;
  for (int j = 0; j < grid_.ny; ++j) dy_max = std::max(dy_max, grid_.dyf(j));
  d.emplace_back("dy_min, dy_max", fmt::format("{:.4g} m, {:.4g} m", grid_.dy_min(), dy_max));
  if (!f.walls.periodic() && U > 0) {
    const real re_b = 2 * U * h / f.nu;  // on the height of the equivalent closed channel
    // Dean's correlation C_f = 0.073 Re_b^-0.25 estimates the friction velocity.
    const real utau = U * std::sqrt(0.5 * 0.073 * std::pow(re_b, -0.25));
    d.emplace_back("Re_b = 2 U_b h / nu", fmt::format("{:.0f}", re_b));
    d.emplace_back("Re_tau (Dean estimate)", fmt::format("{:.0f}", utau * h / f.nu));
    d.emplace_back("first cell centre y+ (Dean estimate)",
                   fmt::format("{:.2f}", 0.5 * grid_.dyf(0) * utau / f.nu));
    d.emplace_back("dx+, dz+ (Dean estimate)",
                   fmt::format("{:.1f}, {:.1f}", grid_.dx * utau / f.nu, grid_.dz * utau / f.nu));
    d.emplace_back("flow-through time lx / U_b", fmt::format("{:.4g} s", grid_.lx / U));
    d.emplace_back("CFL of dt at U_b (x only)", fmt::format("{:.3g}", f.dt * U / grid_.dx));
  }
  return d;
}

std::uint64_t ChannelFlow::memory_bytes() const {
  // Copies of a field of (nx + 2)(ny + 2)(nz + 2) reals: 24 in FlowSolver (velocity, pressure,
  // k, nu_t, forcing, porosity, drag coefficients, predictors, explicit terms, work arrays), the
  // checkpoint's 17 held twice while it is written (archive, file image), and 24 for the
  // snapshots' cell-centre arrays, the initial condition's work arrays and the checkpoint's
  // checksum pass (a 48^3 run peaks at 77.5 MiB above the bare process, 81 copies; 82 are
  // counted); plus the spectral Poisson
  // solver's real and half-complex buffers and per-mode tridiagonal factors (~3.5 reals per
  // cell). A test checks it against a measured peak. The dynamic subgrid model adds its inputs.
  const double n = static_cast<double>(grid_.cells());
  const double with_ghosts = static_cast<double>(grid_.nx + 2) * (grid_.ny + 2) * (grid_.nz + 2);
  const int model = fluid::sgs_model_fields(spec_.flow.sgs.model);
  return static_cast<std::uint64_t>(8 * ((24 + 2 * 17 + 24 + model) * with_ghosts + 3.5 * n));
}

std::vector<std::string> ChannelFlow::warnings() const {
  std::vector<std::string> w;
  const auto& f = spec_.flow;
  const real U = spec_.initial.velocity;
  if (!f.adapt_dt && U > 0 && 1.5 * f.dt * U / grid_.dx > f.cfl_max)
    w.push_back(fmt::format("[fluid] dt = {:.3g} s gives a CFL number near {:.2f} at 1.5 U_b, "
                            "above cfl_max = {:.2f}: the run will stop",
                            f.dt, 1.5 * f.dt * U / grid_.dx, f.cfl_max));
  if (f.sgs.model == SgsModel::none && !f.walls.periodic() && U * half_height() / f.nu > 3000)
    w.push_back("[fluid] sgs = \"none\" at a turbulent Reynolds number: this is a DNS and the grid "
                "must resolve the Kolmogorov scale");
  return w;
}

void ChannelFlow::advance() {
  flow_->step();
  if (flow_->time() >= spec_.statistics.start && flow_->steps() % spec_.statistics.interval == 0)
    stats_->sample(*flow_);
}

std::vector<std::pair<std::string, double>> ChannelFlow::diagnostics() {
  return {{"dt", flow_->dt()},
          {"u_bulk", flow_->bulk_velocity()},
          {"dpdx", -spec_.rho * flow_->driving()},
          {"u_tau_wall", utau_wall()},
          {"u_tau_force", utau_force()},
          {"cfl", flow_->cfl_number(flow_->dt())},
          {"max_div", flow_->max_divergence()},
          {"stat_samples", static_cast<double>(stats_->samples())}};
}

std::string ChannelFlow::status() {
  return fmt::format("U_b {:.4g} m/s, u_tau {:.3g} m/s, CFL {:.2f}", flow_->bulk_velocity(),
                     utau_wall(), flow_->cfl_number(flow_->dt()));
}

void ChannelFlow::write_snapshot(const std::filesystem::path& dir, int index) {
  // The slabs gathered to the root (z slowest: their concatenation is the domain), which writes
  // the files of a one-rank run. Parallel HDF5 is still to come (docs/cluster.md).
  const FlowSolver& s = *flow_;
  CellCentredFluid c = cell_centred(s, spec_.rho);
  for (auto* a : {&c.velocity, &c.pressure, &c.nu_t, &c.k}) *a = comm_.gather(*a);
  if (!comm_.is_root()) return;
  io::write_field_snapshot(dir, "fluid", index, s.time(), grid_.x_faces(), grid_.y_faces(),
                           grid_.z_faces(), grid_.nx, grid_.ny, grid_.nz,
                           {{"velocity", 3, c.velocity.data(), "m/s"},
                            {"pressure", 1, c.pressure.data(), "Pa"},
                            {"nu_t", 1, c.nu_t.data(), "m^2/s"},
                            {"k_sgs", 1, c.k.data(), "m^2/s^2"}});
  if (stats_->samples() > 0) stats_->write_csv(dir / "fluid_profiles.csv", grid_, spec_.flow.nu);
}

void ChannelFlow::save(ArchiveWriter& w) const {
  flow_->save(w, "fluid.");
  if (comm_.is_root()) stats_->save(w, "fluid.stats.");  // the same sums on every rank
}

void ChannelFlow::load(const ArchiveReader& r) {
  build();
  flow_->load(r, "fluid.");
  stats_->load(r, "fluid.stats.");
}

std::unique_ptr<Simulation> make_channel(Config& cfg) {
  return std::make_unique<ChannelFlow>(read_channel_spec(cfg));
}

}  // namespace sandflow::cases
