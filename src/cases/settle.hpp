#pragma once
// Settling stage: the grains fall under gravity with collisions only (no fluid), until their
// kinetic energy per grain drops below a threshold or a time limit is reached (paper section 4:
// "particles fall from random positions under gravity with inter-particle collisions").
#include <limits>
#include <string>

#include "config/config.hpp"
#include "dem/system.hpp"
#include "core/archive.hpp"

namespace sandflow::cases {

struct SettleParams {
  /// Threshold on (translational + rotational) kinetic energy per mobile grain [J]; NaN: use
  /// ke_relative.
  real ke_per_grain = std::numeric_limits<real>::quiet_NaN();
  /// The same threshold relative to m g d of the mean grain.
  real ke_relative = 1e-6;
  real t_max = 1.0;         // time limit [s]
  long check_every = 1000;  // steps between energy checks
  real progress_s = 10.0;   // wall seconds between progress lines
};

SettleParams read_settle(Section s);

struct SettleResult {
  real time = 0;           // simulated time spent settling [s]
  long steps = 0;
  real ke_per_grain = 0;   // at the end [J]
  real threshold = 0;      // [J]
  bool converged = false;  // false: stopped by t_max
};

/// The settling criterion, checked every check_every steps: kinetic energy per mobile grain
/// below the threshold, counted only once the energy has risen above it (the grains usually
/// start at rest, so the fall must have begun). Its state is saved with the checkpoint, so a
/// settling stage run by the driver resumes exactly.
class SettleMonitor {
 public:
  SettleMonitor() = default;
  SettleMonitor(const dem::System& sys, const SettleParams& prm);
  /// Call after every step; true once settled.
  bool after_step(const dem::System& sys, const std::string& label);
  bool settled() const { return settled_; }
  real ke_per_grain() const { return ke_; }
  real threshold() const { return threshold_; }
  long mobile() const { return mobile_; }
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  long check_every_ = 1000, mobile_ = 0, steps_ = 0;
  real threshold_ = 0, ke_ = 0;
  bool fallen_ = false, settled_ = false;
};

/// Steps `sys` (already init()ed) until settled. The grains usually start at rest, so the test
/// only counts once the energy has risen above the threshold (the fall has begun).
SettleResult settle(dem::System& sys, const SettleParams& prm, const std::string& label);

}  // namespace sandflow::cases
