#include "cases/granular.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "cases/bed_preparation.hpp"
#include "core/log.hpp"
#include "io/particle_snapshot.hpp"

namespace sandflow::cases {

GranularSimulation::GranularSimulation(Config& cfg) : cfg_(&cfg) {
  sys_.set_from_config(cfg);
  // On several ranks the grains are split in equal z slabs of the domain (dem/decomposition.hpp).
  const Comm& world = Comm::world();
  if (world.size() > 1)
    sys_.set_decomposition(std::make_shared<dem::Decomposition>(
        world, dem::Decomposition::equal_cuts(sys_.domain().lo.z, sys_.domain().hi.z, world.size())));
  Section g = cfg.section("granular");
  rest_.stop_speed = g.real("stop_speed", rest_.stop_speed, positive());
  rest_.min_time = g.real("min_time", rest_.min_time, non_negative());
  rest_.check_every = g.integer("check_every", rest_.check_every, between(1, 1e9));
  plan_ = prepare_bed(sys_, cfg, false);
  settle_stage_ = plan_.from.empty();
  bed_.settle = read_settle(cfg.section("bed").sub("settle"));
  check_bed_time_step(sys_, plan_, cfg);
}

void GranularSimulation::prepare() {
  bed_ = build_bed(sys_, *cfg_);
  log::info("[granular] {} fixed and {} mobile grains; finished when every mobile grain has "
            "|u| < {:.3g} m/s (checked every {} steps, after {:.3g} s of release)",
            bed_.report.fixed, bed_.report.mobile, rest_.stop_speed, rest_.check_every,
            rest_.min_time);
}

std::vector<StageSpec> GranularSimulation::stages() const {
  if (!settle_stage_) return {{"release", 0}};
  return {{"settle", bed_.settle.t_max}, {"release", 0}};
}

void GranularSimulation::begin_stage(int k) {
  stage_ = k;
  if (settling()) {
    monitor_ = SettleMonitor(sys_, bed_.settle);
    log::info("[bed.settle] settling {} grains until KE per grain < {:.3g} J or {:.3g} s",
              monitor_.mobile(), monitor_.threshold(), bed_.settle.t_max);
    return;
  }
  if (settle_stage_) {
    log::info("[bed.settle] {} at t = {:.4g} s: KE per grain {:.3g} J (target {:.3g} J)",
              monitor_.settled() ? "settled" : "not settled within t_max, going on", sys_.time(),
              monitor_.ke_per_grain(), monitor_.threshold());
    release_bed(sys_, bed_);
  }
  release_time_ = sys_.time();
  release_step_ = sys_.step_count();
}

bool GranularSimulation::stage_done(int k) const { return k == 0 && monitor_.settled(); }

void GranularSimulation::advance() {
  sys_.step();
  if (settling()) {
    monitor_.after_step(sys_, "bed.settle");
    return;
  }
  if ((sys_.step_count() - release_step_) % rest_.check_every == 0) check_rest();
}

void GranularSimulation::check_rest() {
  const auto d = sys_.diagnostics();
  max_speed_ = d.max_speed;
  finished_ = sys_.time() - release_time_ >= rest_.min_time && d.max_speed < rest_.stop_speed;
}

std::vector<std::pair<std::string, double>> GranularSimulation::diagnostics() {
  const auto d = sys_.diagnostics();
  return {{"kinetic_translational", d.kinetic_translational},
          {"kinetic_rotational", d.kinetic_rotational},
          {"potential_gravity", d.potential_gravity},
          {"contacts", static_cast<double>(d.contacts)},
          {"max_overlap", d.max_overlap},
          {"max_speed", d.max_speed},
          {"mobile", static_cast<double>(d.mobile)}};
}

void GranularSimulation::write_snapshot(const std::filesystem::path& dir, int index) {
  const dem::Particles all = sys_.gathered();  // every rank's grains, on the root
  if (sys_.comm().is_root()) io::write_particle_snapshot(dir, index, sys_.time(), all);
}

void GranularSimulation::save(ArchiveWriter& w) const {
  w.put("granular/stage", stage_);
  w.put("granular/release_time", release_time_);
  w.put("granular/release_step", release_step_);
  monitor_.save(w, "granular/settle/");
  bed_.save(w, "granular/bed/");
  sys_.save(w);
}

void GranularSimulation::load(const ArchiveReader& r) {
  stage_ = r.get<int>("granular/stage");
  release_time_ = r.get<real>("granular/release_time");
  release_step_ = r.get<long>("granular/release_step");
  monitor_.load(r, "granular/settle/");
  bed_.load(r, "granular/bed/");
  bed_.full = sys_.domain();
  if (bed_.gated) sys_.set_domain(bed_.settle_domain);  // a checkpoint inside the gate
  sys_.load(r);
  if (!settling()) check_rest();
}

std::string GranularSimulation::status() {
  const auto d = sys_.diagnostics();
  return fmt::format("max |u| {:.3g} m/s, KE {:.3g} J, {} contacts", d.max_speed,
                     d.kinetic_translational + d.kinetic_rotational, d.contacts);
}

std::vector<std::pair<std::string, std::string>> GranularSimulation::derived() const {
  const dem::Material& m = sys_.materials()[0];
  // The smallest grains have the shortest contacts (the time-step check's); equal grains: d.
  const real d = plan_.min_diameter > 0 ? plan_.min_diameter : plan_.mobile_diameter;
  const real mass = m.density * pi / 6 * d * d * d;
  // Grain-grain contacts have m_eff = m/2, contacts with fixed grains and walls m_eff = m.
  const auto& prm = sys_.params();
  const auto time = [&](real m_eff) {
    return dem::model_contact_time(prm.contact_model, sys_.materials().pair(0, 0), m_eff, d / 4,
                                   prm.impact_speed);
  };
  const real tc = time(mass / 2);
  const real tc_fixed = time(mass);
  const long grains = plan_.fixed + plan_.mobile;
  return {{"grains (fixed + mobile)", fmt::format("{} + {} = {}", plan_.fixed, plan_.mobile, grains)},
          {"grain diameter (min; max mobile)",
           fmt::format("{:.4g} m; {:.4g} m", d, plan_.mobile_diameter)},
          {"smallest grain mass", fmt::format("{:.4g} kg", mass)},
          {"contact time t_c (smallest pair)", fmt::format("{:.4g} s", tc)},
          {"contact time (fixed grain, wall)", fmt::format("{:.4g} s", tc_fixed)},
          {"dt_p", fmt::format("{:.4g} s", sys_.dt())},
          {"dt_p / t_c", fmt::format("{:.4g} (limit 1/50 = 0.02)", sys_.dt() / tc)},
          {"steps per contact", fmt::format("{:.1f}", tc / sys_.dt())},
          {"stop criterion", fmt::format("every mobile |u| < {:.3g} m/s after t = {:.3g} s",
                                         rest_.stop_speed, rest_.min_time)}};
}

std::uint64_t GranularSimulation::memory_bytes() const {
  // Per grain: 24 reals and 11 bytes of grain arrays (dem::Particles), 27 reals of the
  // engine's copies (reference positions, inverse masses, packed position, velocity and
  // accumulator), ids and cell indices; ~8 neighbour slots of 90 bytes (index, tangential
  // history, pair force, damping, cross-block index); a checkpoint's state (grains and
  // history) held twice while it is written. One cell index per cell of the grid (cells of one
  // largest diameter). Rolling resistance adds 3 spring components per slot and 3
  // accumulators. A test checks the estimate against a measured peak.
  const double grains = static_cast<double>(plan_.fixed + plan_.mobile);
  const double per_grain = 24 * 8 + 11 + 27 * 8 + 16 + 8 * 90 + 2 * (24 * 8 + 8 * 24) +
                           (sys_.materials_roll() ? dem::System::rolling_bytes_per_grain : 0);
  const Vec3 len = sys_.domain().length();
  const double d = std::max(plan_.mobile_diameter, plan_.min_diameter);
  const double cells = d > 0 ? (len[0] / d + 1) * (len[1] / d + 1) * (len[2] / d + 1) : 0;
  return static_cast<std::uint64_t>(grains * per_grain + 4 * cells);
}

std::vector<std::string> GranularSimulation::warnings() const {
  std::vector<std::string> w;
  const dem::Material& m = sys_.materials()[0];
  const real d = plan_.min_diameter;
  const real tc = dem::model_contact_time(sys_.params().contact_model, sys_.materials().pair(0, 0),
                                          m.density * pi / 12 * d * d * d, d / 4,
                                          sys_.params().impact_speed);
  if (sys_.dt() > tc / 50)
    w.push_back(fmt::format("dt_p = {:.3g} s exceeds t_c / 50 = {:.3g} s ([dem] allow_large_dt "
                            "is set): contacts are under-resolved",
                            sys_.dt(), tc / 50));
  if (plan_.mobile == 0 && plan_.from.empty()) w.push_back("no mobile grains");
  return w;
}

std::unique_ptr<Simulation> make_granular(Config& cfg) {
  return std::make_unique<GranularSimulation>(cfg);
}

}  // namespace sandflow::cases
