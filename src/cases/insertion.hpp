#pragma once
// Mobile grains at random, non-overlapping positions in a region (random sequential addition):
// largest grain first, each candidate position is drawn uniformly and kept when it clears every
// grain already there, fixed ones included, by the minimum gap. A cell grid makes each check
// O(1), so hundreds of thousands of grains insert in seconds.
#include <cstdint>

#include "cases/size_distribution.hpp"
#include "config/config.hpp"
#include "core/box.hpp"
#include "dem/particles.hpp"

namespace sandflow::cases {

struct InsertParams {
  long count = 0;
  Vec3 lo, hi;                 // region the grains lie in (whole grains, not only centres) [m]
  SizeDistribution size;       // the diameters drawn, between size.d_min and size.d_max
  std::uint64_t seed = 2;
  real min_gap = 0.05;         // clearance between grain surfaces, in units of d_max
  long max_attempts = 2000;    // consecutive failed draws before giving up on a grain
  std::uint16_t material = 0;
};

/// Reads [bed.mobile] (or whichever section is passed); the region defaults to
/// `default_region`, and must lie inside `domain`.
InsertParams read_insert(Section s, const Box& domain, const Box& default_region);

/// Random sequential addition jams near this solid fraction (Widom; Torquato, Uche &
/// Stillinger 2006: 0.38 for equal spheres); asking for more is refused outright.
inline constexpr real rsa_jamming_fraction = 0.38;

/// Appends `prm.count` mobile grains at rest, ids from `first_id`. Existing grains of `p` are
/// obstacles; distances honour the periodic axes of `domain`. Throws InputError naming `section`
/// when the region cannot hold them, with the solid fraction asked for and the one reached.
void insert_random(dem::Particles& p, const InsertParams& prm, const Box& domain, real density,
                   std::int64_t first_id, const std::string& section = "bed.mobile");

}  // namespace sandflow::cases
