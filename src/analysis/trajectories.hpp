#pragma once
// The grains whose trajectories are drawn (paper section 5.3, its selection rule): at the start
// of the window, a random set of mobile grains on the stoss side (where the bed rises
// downstream) with streamwise velocity above a threshold (the paper: 20 grains, 0.1 m/s), and a
// random set of grains lying on the bed surface (within one diameter of eta), followed as the
// bedform buries them (the paper: 100 grains).
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "dem/particles.hpp"

namespace sandflow::analysis {

struct TrajectoryRule {
  real speed = 0.1;  // [m/s]
  int fast_count = 20;
  int surface_count = 100;
  std::uint64_t seed = 1;  // the random choice is reproducible
};

struct TrackedGrains {
  std::vector<std::int64_t> fast, surface;
};

/// `eta` sampled at the centres of n equal cells of the periodic length `length`; `d` the
/// grain diameter.
TrackedGrains select_tracked(const dem::Particles& p, const std::vector<real>& eta, real length,
                             real d, const TrajectoryRule& rule);

}  // namespace sandflow::analysis
