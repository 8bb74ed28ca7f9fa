#include "cases/coupled.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "cases/fixed_bed.hpp"
#include "cases/fluid_output.hpp"
#include "cases/initial_condition.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "driver/schedule.hpp"
#include "coupling/drag.hpp"
#include "coupling/settling.hpp"
#include "field/decomposition.hpp"
#include "io/field_snapshot.hpp"
#include "io/particle_snapshot.hpp"

namespace sandflow::cases {

CoupledSimulation::CoupledSimulation(Config& cfg, const Comm& comm) : comm_(comm), cfg_(&cfg) {
  const dem::DemSetup dem = dem::read_dem_setup(cfg);
  sys_.configure(dem);
  plan_ = prepare_bed(sys_, cfg, false);
  bed_.settle = read_settle(cfg.section("bed").sub("settle"));
  seed_ = read_bed_seed(cfg.section("bed"));
  spec_ = read_coupled_spec(cfg, dem, plan_.mobile_diameter);
  grid_ = std::make_unique<grid::Grid>(spec_.fluid.grid.make());
  // On several ranks the grains take the fluid's z slabs (the same planes), so that each grain
  // and the cells it exchanges with are on one rank; a split thinner than a plane is refused.
  if (comm_.size() > 1) {
    const field::Decomposition planes(comm_, grid_->nz);
    const dem::Domain& box = sys_.domain();
    if (std::abs(box.lo.z) > 1e-12 * grid_->lz || std::abs(box.hi.z - grid_->lz) > 1e-12 * grid_->lz)
      throw InputError(fmt::format("[domain] z from {:.6g} to {:.6g} m must be the fluid's 0 to "
                                   "{:.6g} m to decompose the grains with the fluid",
                                   box.lo.z, box.hi.z, grid_->lz));
    std::vector<real> cuts(comm_.size() + 1, box.hi.z);
    for (int r = 0; r < comm_.size(); ++r) cuts[r] = box.lo.z + planes.k0_of(r) * grid_->dz;
    sys_.set_decomposition(std::make_shared<dem::Decomposition>(comm_, cuts));
  }
  bed_interval_ = cfg.section("output").real("bed_interval", 20 * spec_.fluid.flow.dt, positive());
  t_end_ = cfg.section("run").require_real("t_end", positive());
  if (plan_.from.empty()) phases_.push_back(Phase::settle);
  if (spec_.coupling.frozen_duration > 0) phases_.push_back(Phase::frozen);
  phases_.push_back(Phase::release);
  check_bed_time_step(sys_, plan_, cfg);
}

void CoupledSimulation::build() {
  if (flow_) return;
  fluid::FlowParams f = spec_.fluid.flow;
  flow_ = std::make_unique<fluid::FlowSolver>(*grid_, f, comm_);
  step_ = std::make_unique<CoupledStep>(flow_->grid(), *flow_, sys_, spec_.coupling, spec_.fluid.rho);
  development_ = DevelopmentMonitor(spec_.coupling.development);
  reference_row_ = reference_row(*grid_, flow_depth());
}

real CoupledSimulation::flow_depth() const {
  return spec_.coupling.flow_depth > 0 ? spec_.coupling.flow_depth : grid_->ly;
}

void CoupledSimulation::check_grains_in_domain() const {
  const dem::Particles& p = sys_.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(p.y[i] >= 0 && p.y[i] <= grid_->ly))
      throw InputError(fmt::format(
          "grain {} at y = {:.6g} m lies outside the fluid domain [0, {:.6g}] m (check [domain] "
          "and the bed{})", p.id[i], p.y[i], grid_->ly,
          plan_.from.empty() ? "" : ": [bed.initial] from " + plan_.from.string()));
}

void CoupledSimulation::prepare() {
  build();
  bed_ = build_bed(sys_, *cfg_);
  check_grains_in_domain();
  time_ = sys_.time();
  log::info("[coupled] {} fixed and {} mobile grains, {} x {} x {} cells, {} DEM steps per "
            "fluid step", bed_.report.fixed, bed_.report.mobile, grid_->nx, grid_->ny, grid_->nz,
            spec_.coupling.substeps);
}

std::vector<StageSpec> CoupledSimulation::stages() const {
  std::vector<StageSpec> s;
  for (Phase p : phases_) {
    if (p == Phase::settle) s.push_back({"settle", bed_.settle.t_max});
    if (p == Phase::frozen)
      s.push_back({"frozen_flow", spec_.coupling.frozen_duration, spec_.coupling.frozen_until_developed});
    if (p == Phase::release) s.push_back({"release", 0});
  }
  return s;
}

void CoupledSimulation::begin_stage(int k) {
  stage_ = k;
  stage_t0_ = time_;
  const Phase ph = phase();
  if (ph == Phase::settle) {
    monitor_ = SettleMonitor(sys_, bed_.settle);
    log::info("[bed.settle] settling {} grains without fluid until KE per grain < {:.3g} J or "
              "{:.3g} s", monitor_.mobile(), monitor_.threshold(), bed_.settle.t_max);
    return;
  }
  // The fluid starts once the bed stands: the gate goes, the water flows in.
  const bool first_wet = k == 0 || phases_[k - 1] == Phase::settle;
  if (!first_wet) {
    log::info("[coupled] grains released at t = {:.6g} s; skin-friction u*' = {:.4g} m/s over "
              "the frozen bed", time_, skin_friction_velocity());
    if (phases_[k - 1] == Phase::frozen && !development_.met())
      log::warn("[coupled] the flow over the frozen bed did not meet the development criterion "
                "within frozen_duration = {:.4g} s: it may not be turbulent ({}). Lengthen "
                "[coupling] frozen_duration, or see docs/coupling.md, 'When the flow over the frozen "
                "bed has developed'",
                spec_.coupling.frozen_duration, development_.status());
    return;
  }
  release_bed(sys_, bed_);
  if (!seed_.empty()) seed_bed(sys_, seed_, comm_);
  check_grains_in_domain();
  dem::Particles& p = sys_.particles();
  if (ph == Phase::frozen)  // frozen: the grains rest where they settled
    for (auto* a : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(a->begin(), a->end(), 0.0);
  step_->grains_to_grid();
  check_solid_fraction();
  set_initial_condition(*flow_, spec_.fluid.initial);
}

void CoupledSimulation::check_solid_fraction() const {
  // A bed denser than the cap would be seen by the fluid as a looser one: say so before the
  // flow starts. (A bed settled in this run is kept only by the settling stage's last periodic
  // checkpoint: `restart --set coupling.eps_s_max=...` goes on from there.)
  const auto& e = step_->eps_s();
  const grid::Grid& g = flow_->grid();  // this rank's slab
  real worst = 0;
  Vec3 at{};
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (e(i, j, k) > worst) {
          worst = e(i, j, k);
          at = {g.xc(i), g.yc(j), g.zc(k)};
        }
  // The rank holding the densest cell reports it (and stops the others).
  const bool mine = worst == flow_->comm().max(worst);
  if (worst > spec_.coupling.eps_s_max && mine)
    throw InputError(fmt::format(
        "[coupling] eps_s_max = {:.3g}: the averaged solid fraction of the initial bed reaches "
        "{:.3g} (at x, y, z = {:.4g}, {:.4g}, {:.4g} m); raise eps_s_max or widen the kernel "
        "(bandwidth, bandwidth_vertical)", spec_.coupling.eps_s_max, worst, at.x, at.y, at.z));
}

bool CoupledSimulation::stage_done(int k) const {
  if (phases_[k] == Phase::frozen)
    return spec_.coupling.frozen_until_developed && development_.developed();
  return phases_[k] == Phase::settle && monitor_.settled();
}

double CoupledSimulation::dt() const {
  return phase() == Phase::settle ? sys_.dt() : spec_.fluid.flow.dt;
}

void CoupledSimulation::advance() {
  const Phase ph = phase();
  if (ph == Phase::settle) {
    sys_.step();
    time_ = sys_.time();
    monitor_.after_step(sys_, "bed.settle");
  } else {
    step_->step(ph == Phase::release);
    const double t_prev = time_;
    time_ += spec_.fluid.flow.dt;
    if (bed_surface_ && crossed(t_prev - stage_t0_, time_ - stage_t0_, bed_interval_))
      bed_surface_->record(time_, step_->eps_s());
    sys_.set_time(time_);
    if (ph == Phase::frozen) {
      const int before = development_.windows();
      development_.add(spec_.fluid.flow.dt, flow_indicators(*flow_, flow_depth(), reference_row_));
      if (development_.windows() > before)
        log::info("[coupled] frozen bed at t = {:.6g} s: {}{}", time_, development_.status(),
                  development_.developed() ? ": developed" : "");
    }
  }
  ++steps_;
}

real CoupledSimulation::shear_velocity() const {
  return bed_shear_velocity(*flow_, flow_depth());
}

std::vector<std::pair<std::string, double>> CoupledSimulation::diagnostics() {
  const auto d = sys_.diagnostics();
  const dem::Particles& p = sys_.particles();
  // Total particle flux per unit width, q = sum V_p u_p / (lx lz) [m^2/s] (mobile grains).
  real q = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed(i)) q += coupling::sphere_volume(2 * p.radius[i]) * p.vx[i];
  q = sys_.comm().sum(q) / (grid_->lx * grid_->lz);
  const bool wet = phase() != Phase::settle && steps_ > 0;
  real eps_max = 0;
  if (wet) {
    const auto& e = step_->eps_s();
    const grid::Grid& g = flow_->grid();
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) eps_max = std::max(eps_max, e(i, j, k));
    eps_max = flow_->comm().max(eps_max);
  }
  const Vec3 fg = step_->force_on_grains(), ff = step_->force_on_fluid();
  const real scale = std::max({std::abs(fg.x), std::abs(fg.y), std::abs(ff.x), std::abs(ff.y), 1e-300});
  const real h_b = flow_depth();
  const FlowIndicators fi = flow_indicators(*flow_, h_b, reference_row_);
  return {{"dt", dt()},
          {"u_bulk", flow_->bulk_velocity() * grid_->ly / h_b},
          {"dpdx", -spec_.fluid.rho * flow_->driving()},
          {"u_star", fi.u_star},
          {"u_rms_bed", fi.u_rms},
          {"v_rms_bed", fi.v_rms},
          {"w_rms_bed", fi.w_rms},
          {"max_div", wet ? flow_->max_divergence() : 0.0},
          {"pcg_iterations", static_cast<double>(flow_->last_pcg().iterations)},
          {"eps_s_max", eps_max},
          {"particle_flux", q},
          {"kinetic_energy", d.kinetic_translational + d.kinetic_rotational},
          {"max_speed", d.max_speed},
          {"contacts", static_cast<double>(d.contacts)},
          {"fluid_force_x", fg.x},
          {"fluid_force_y", fg.y},
          {"newton_residual", std::max(std::abs(fg.x + ff.x), std::abs(fg.y + ff.y)) / scale}};
}

void CoupledSimulation::write_snapshot(const std::filesystem::path& dir, int index) {
  // Grains and slabs gathered to the root (z slowest: the slabs' concatenation is the domain),
  // which writes the files of a one-rank run.
  const Comm& comm = flow_->comm();
  const dem::Particles all = sys_.gathered();
  CellCentredFluid c = cell_centred(*flow_, spec_.fluid.rho);
  for (auto* a : {&c.velocity, &c.pressure, &c.nu_t, &c.k}) *a = comm.gather(*a);
  const std::vector<real> eps = comm.gather(flat(step_->eps_s()));
  if (!comm.is_root()) return;
  io::write_particle_snapshot(dir, index, time_, all);
  const grid::Grid& g = *grid_;
  io::write_field_snapshot(dir, "fluid", index, time_, g.x_faces(), g.y_faces(), g.z_faces(), g.nx,
                           g.ny, g.nz,
                           {{"velocity", 3, c.velocity.data(), "m/s"},
                            {"pressure", 1, c.pressure.data(), "Pa"},
                            {"eps_s", 1, eps.data(), ""},
                            {"nu_t", 1, c.nu_t.data(), "m^2/s"},
                            {"k_sgs", 1, c.k.data(), "m^2/s^2"}});
}

void CoupledSimulation::save(ArchiveWriter& w) const {
  w.put("coupled/stage", stage_);
  w.put("coupled/time", time_);
  w.put("coupled/stage_t0", stage_t0_);
  w.put("coupled/steps", steps_);
  development_.save(w, "coupled/development/");
  monitor_.save(w, "coupled/settle/");
  bed_.save(w, "coupled/bed/");
  sys_.save(w);
  flow_->save(w, "fluid.");
}

void CoupledSimulation::load(const ArchiveReader& r) {
  build();
  stage_ = r.get<int>("coupled/stage");
  time_ = r.get<double>("coupled/time");
  stage_t0_ = r.get<double>("coupled/stage_t0");
  steps_ = r.get<long>("coupled/steps");
  development_.load(r, "coupled/development/");
  monitor_.load(r, "coupled/settle/");
  bed_.load(r, "coupled/bed/");
  bed_.full = sys_.domain();
  if (bed_.gated) sys_.set_domain(bed_.settle_domain);
  sys_.load(r);
  flow_->load(r, "fluid.");
  if (phase() != Phase::settle) step_->grains_to_grid();
}

void CoupledSimulation::open_records(const std::filesystem::path& run_dir, bool resumed,
                                     double time) {
  bed_surface_ = std::make_unique<analysis::BedSurfaceRecorder>(flow_->grid(), flow_->comm());
  if (!flow_->comm().is_root()) return;  // the root writes the rows
  if (resumed) bed_surface_->open(run_dir, time);
  else bed_surface_->create(run_dir);
}

std::string CoupledSimulation::status() {
  const auto d = sys_.diagnostics();
  if (phase() == Phase::settle)
    return fmt::format("KE/grain {:.3g} J (target {:.3g}), {} contacts", monitor_.ke_per_grain(),
                       monitor_.threshold(), d.contacts);
  return fmt::format("U_b {:.4g} m/s, u* {:.3g} m/s, max |u_p| {:.3g} m/s",
                     flow_->bulk_velocity() * grid_->ly / flow_depth(), shear_velocity(),
                     d.max_speed);
}

std::vector<std::pair<std::string, std::string>> CoupledSimulation::derived() const {
  const dem::Material& m = spec_.dem.material;
  const real dp = plan_.mobile_diameter, rho_f = spec_.fluid.rho, nu = spec_.fluid.flow.nu;
  const real g = norm(spec_.dem.params.gravity);
  const real rs = (m.density - rho_f) / rho_f;
  const CouplingParams& c = spec_.coupling;
  std::vector<std::pair<std::string, std::string>> d;
  const long grains = plan_.fixed + plan_.mobile;
  d.emplace_back("grains (fixed + mobile)", fmt::format("{} + {} = {}", plan_.fixed, plan_.mobile, grains));
  d.emplace_back("cells", fmt::format("{} x {} x {} = {}", grid_->nx, grid_->ny, grid_->nz, grid_->cells()));
  d.emplace_back("d_p", fmt::format("{:.4g} m", dp));
  if (c.u_bulk > 0) {
    d.emplace_back("U_b, H_b", fmt::format("{:.4g} m/s, {:.4g} m", c.u_bulk, c.flow_depth));
    d.emplace_back("Re_b = 2 U_b H_b / nu", fmt::format("{:.0f}", 2 * c.u_bulk * c.flow_depth / nu));
    d.emplace_back("flow-through time lx / U_b", fmt::format("{:.4g} s", grid_->lx / c.u_bulk));
    d.emplace_back("t* = t U_b / H_b per second", fmt::format("{:.4g}", c.u_bulk / c.flow_depth));
  }
  d.emplace_back("Re_p = d sqrt(g R_s d) / nu", fmt::format("{:.3g}", dp * std::sqrt(g * rs * dp) / nu));
  if (rs > 0)
    d.emplace_back("w_s (lone grain, drag law)",
                   fmt::format("{:.4g} m/s", coupling::settling_velocity(c.forces.law, 1.0,
                                                                         {dp, m.density}, {rho_f, nu}, g)));
  d.emplace_back("dt_f, dt_p, sub-steps", fmt::format("{:.3g} s, {:.3g} s, {}", spec_.fluid.flow.dt,
                                                       spec_.dem.params.dt, c.substeps));
  d.emplace_back("bandwidth b (horizontal, vertical)",
                 fmt::format("{:.3g} m, {:.3g} m ({:.3g}, {:.3g} d_p)", c.bandwidth_h, c.bandwidth_v,
                             c.bandwidth_h / dp, c.bandwidth_v / dp));
  d.emplace_back("frozen-bed stage",
                 c.frozen_until_developed
                     ? fmt::format("until developed (windows of {:.4g} s: u*' within {:.3g} %, "
                                   "v'/u*' >= {:.3g}), at most {:.4g} s",
                                   c.development.window, 100 * c.development.tolerance,
                                   c.development.v_floor, c.frozen_duration)
                     : fmt::format("{:.4g} s", c.frozen_duration));
  return d;
}

std::vector<std::pair<std::string, std::string>> CoupledSimulation::cost_estimate() {
  // DEM: 8 fcc layers of the case's grains over a 15 x 15 d_p patch, the lower 3 fixed, all in
  // contact. A resting bed: its rate matches `bench coupled`'s settled bed (1.8e7 grain-steps/s
  // on both), but grains in motion rebuild their lists more often, so the cost below is a lower
  // bound (the demo's release took 71 s against its 44 s).
  const real d = plan_.mobile_diameter;
  dem::System block;
  dem::DemSetup setup = spec_.dem;
  setup.domain.lo = {0, 0, 0};
  setup.domain.hi = {15 * d, 20 * d, 15 * d};
  setup.domain.periodic_x = setup.domain.periodic_z = true;
  block.configure(setup);
  FixedBedParams layers;
  layers.layers = 8;
  layers.diameter = d;
  build_fixed_bed(block.particles(), layers, setup.domain.box(), setup.material.density, 0);
  dem::Particles& p = block.particles();
  const real fixed_top = 0.5 * d + 2.5 * std::sqrt(2.0 / 3.0) * d;  // above the third layer
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] > fixed_top) p.kind[i] = static_cast<std::uint8_t>(dem::Kind::mobile);
  block.init();
  block.run(50);  // pages touched, first list
  const long steps = 500;
  double t0 = omp_get_wtime();
  block.run(steps);
  const double dem_rate = static_cast<double>(p.size() * steps) / (omp_get_wtime() - t0);
  // Fluid: three steps of the case's solver on its grid (explicit drag path: the implicit
  // drag's projection costs 2-4 times more, bench/README.md).
  fluid::FlowSolver flow(*grid_, spec_.fluid.flow);
  set_initial_condition(flow, spec_.fluid.initial);
  flow.step();
  t0 = omp_get_wtime();
  for (int n = 0; n < 3; ++n) flow.step();
  const double fluid_step = (omp_get_wtime() - t0) / 3;
  const double grains = static_cast<double>(plan_.fixed + plan_.mobile);
  const double per_fluid_step =
      grains * static_cast<double>(spec_.coupling.substeps) / dem_rate + fluid_step;
  const double per_second = per_fluid_step / spec_.fluid.flow.dt;
  return {{"timing: DEM (a resting fcc block)",
           fmt::format("{:.3g} grain-steps/s on {} thread(s)", dem_rate, omp_get_max_threads())},
          {"timing: fluid step", fmt::format("{:.3g} s", fluid_step)},
          {"cost per simulated second",
           fmt::format("{:.3g} h (release stage; a lower bound)", per_second / 3600)},
          {"cost of the release to t_end", fmt::format("{:.3g} h", per_second * t_end_ / 3600)}};
}

std::uint64_t CoupledSimulation::memory_bytes() const {
  // Measured, not counted: the peaks above the bare process of the demo (2,616 grains, 5,400
  // cells with ghosts: 13.3 MiB) and the wet avalanche (7,472 grains, 7,872 cells: 27.8 MiB)
  // give 2,400 bytes per grain (the granular case's arrays and neighbour slots, the coupling's
  // per-grain arrays and sort, snapshot and checkpoint copies) and 178 reals per cell (the
  // fluid's fields and checkpoint, the coupling's 16 fields, the PCG's, three spectral solvers'
  // factors and FFT buffers). Counted with 10 % to spare; the dynamic subgrid model adds its
  // inputs, rolling resistance its springs.
  const double grains = static_cast<double>(plan_.fixed + plan_.mobile);
  const double with_ghosts =
      static_cast<double>(grid_->nx + 2) * (grid_->ny + 2) * (grid_->nz + 2);
  const int model = fluid::sgs_model_fields(spec_.fluid.flow.sgs.model);
  const double rolling = sys_.materials_roll() ? dem::System::rolling_bytes_per_grain : 0;
  return static_cast<std::uint64_t>(1.1 * ((2400 + rolling) * grains + 8 * (178 + model) * with_ghosts));
}

std::vector<std::string> CoupledSimulation::warnings() const {
  std::vector<std::string> w;
  const CouplingParams& c = spec_.coupling;
  if (c.bandwidth_h < grid_->dx || c.bandwidth_h < grid_->dz)
    w.push_back(fmt::format("[coupling] bandwidth {:.3g} m is below the cell size ({:.3g} x {:.3g} m): "
                            "the averaged fields keep the cells' noise", c.bandwidth_h, grid_->dx, grid_->dz));
  if (!c.implicit_drag)
    w.push_back("[coupling] implicit_drag = false: explicit drag is unstable in a dense bed unless dt_f "
                "is well below eps_f / (B dt)");
  return w;
}

std::unique_ptr<Simulation> make_coupled(Config& cfg) {
  return std::make_unique<CoupledSimulation>(cfg);
}

}  // namespace sandflow::cases
