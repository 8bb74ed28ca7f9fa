#pragma once
// Bed preparation: the set-up stages of a granular or coupled case, each driven by its own
// config section (docs/bed_preparation.md), run in this order:
//   [bed.fixed]   fixed grains, hexagonally packed on the bottom (fixed_bed.hpp)
//   [bed.mobile]  mobile grains at random non-overlapping positions (insertion.hpp)
//   [bed.gate]    optional temporary walls in x that hold the grains while they settle
//   [bed.settle]  settling under gravity, collisions only (settle.hpp)
//   gate removal  the walls go, the grains are released into the whole domain at t = 0
// or, instead of all of them, [bed.initial] from = "particles_NNNNNN.h5": the grains of a particle
// snapshot (e.g. a settled bed written by an earlier run).
#include <filesystem>
#include <optional>

#include "core/box.hpp"
#include "cases/settle.hpp"
#include "config/config.hpp"
#include "dem/system.hpp"

namespace sandflow::cases {

struct BedReport {
  long fixed = 0, mobile = 0;  // with run = false: the counts the stages will build
  real mobile_diameter = 0;    // largest mobile grain diameter [m]
  real min_diameter = 0;       // smallest grain diameter, fixed or mobile (shortest t_c) [m]
  real bed_top = 0;                     // top of the fixed grains [m]
  std::optional<SettleResult> settled;  // when the settling stage ran
  std::filesystem::path from;           // the initial-condition file, when one was read
};

/// What the stages before settling leave for the settling stage and the release after it.
struct BedBuild {
  BedReport report;
  SettleParams settle;
  bool needs_settling = false;  // false: the grains came from [bed.initial] from
  bool gated = false;
  dem::Domain full;             // the whole domain (restored at the release)
  dem::Domain settle_domain;    // the gated box while settling
  dem::Particles outside;       // grains outside the gate, held out while the others settle
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);
};

/// The stages up to settling: fixed grains, insertion, the gate (or the initial-condition
/// file). Leaves `sys` init()ed with the grains to settle, in the gated box if there is one.
BedBuild build_bed(dem::System& sys, Config& cfg);

/// After settling: removes the gate (the held grains join, the whole domain returns) and
/// re-initialises `sys`, keeping its time.
void release_bed(dem::System& sys, BedBuild& b);

/// Runs the stages above on `sys`, whose [dem], [material] and [domain] are already set
/// (dem::System::set_from_config). Leaves `sys` init()ed, at time 0, ready to step. With
/// `run = false` only the keys are read and checked and the counts planned (for `check`, and a
/// restart, whose grains come from the checkpoint).
BedReport prepare_bed(dem::System& sys, Config& cfg, bool run = true);

/// The paper's criterion dt_p <= t_c / 50 for the lightest grain-grain pair of the planned bed,
/// before anything is built ([dem] dt named; dem::System::init() applies it again to the grains
/// it gets). Skipped with [dem] allow_large_dt.
void check_bed_time_step(const dem::System& sys, const BedReport& plan, Config& cfg);

/// Appends the grains of a particle snapshot to `p`, with mass and inertia from `density`.
void load_initial_state(dem::Particles& p, const std::filesystem::path& file, real density);

}  // namespace sandflow::cases
