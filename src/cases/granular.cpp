#include "cases/granular.hpp"

#include <fmt/format.h>

#include "cases/bed_preparation.hpp"
#include "core/log.hpp"
#include "io/particle_snapshot.hpp"

namespace sandflow::cases {

GranularSimulation::GranularSimulation(Config& cfg, bool prepare) {
  sys_.set_from_config(cfg);
  Section g = cfg.section("granular");
  rest_.stop_speed = g.real("stop_speed", rest_.stop_speed, positive());
  rest_.min_time = g.real("min_time", rest_.min_time, non_negative());
  rest_.check_every = g.integer("check_every", rest_.check_every, between(1, 1e9));
  const BedReport rep = prepare_bed(sys_, cfg, prepare);
  step0_ = sys_.step_count();
  if (prepare)
    log::info("[granular] {} fixed and {} mobile grains; finished when every mobile grain has "
              "|u| < {:.3g} m/s (checked every {} steps, after t = {:.3g} s)",
              rep.fixed, rep.mobile, rest_.stop_speed, rest_.check_every, rest_.min_time);
}

void GranularSimulation::advance() {
  sys_.step();
  if (step_count() % rest_.check_every == 0) check_rest();
}

void GranularSimulation::check_rest() {
  const auto d = sys_.diagnostics();
  max_speed_ = d.max_speed;
  finished_ = sys_.time() >= rest_.min_time && d.max_speed < rest_.stop_speed;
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
  io::write_particle_snapshot(dir, index, sys_.time(), sys_.particles());
}

void GranularSimulation::save(io::CheckpointWriter& w) const {
  sys_.save(w);
  w.put("granular/step0", step0_);
}

void GranularSimulation::load(const io::CheckpointReader& r) {
  sys_.load(r);
  step0_ = r.get<long>("granular/step0");
  check_rest();
}

std::string GranularSimulation::status() {
  const auto d = sys_.diagnostics();
  return fmt::format("max |u| {:.3g} m/s, KE {:.3g} J, {} contacts", d.max_speed,
                     d.kinetic_translational + d.kinetic_rotational, d.contacts);
}

std::unique_ptr<Simulation> make_granular(Config& cfg, bool prepare) {
  return std::make_unique<GranularSimulation>(cfg, prepare);
}

}  // namespace sandflow::cases
