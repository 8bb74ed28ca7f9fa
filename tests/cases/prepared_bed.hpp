#pragma once
// The bed of a case config prepared as `sandflow run` prepares it (cases::prepare_bed), with the
// log quiet, and every key of the config read.
#include "cases/bed_preparation.hpp"
#include "core/log.hpp"

namespace sandflow::test {

inline cases::BedReport prepare_quietly(dem::System& sys, Config& cfg) {
  log::set_quiet(true);
  sys.set_from_config(cfg);
  const auto rep = cases::prepare_bed(sys, cfg);
  cfg.finish();
  log::set_quiet(false);
  return rep;
}

}  // namespace sandflow::test
