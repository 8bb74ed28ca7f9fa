#pragma once
// The rough bottom: layers of fixed grains, hexagonally close packed in the x-z plane and stacked
// in y (paper section 4: "three layers of fixed particles are arranged hexagonally at the bottom";
// appendix: one layer). The top layer is raised by a seeded random amount so that the mobile
// grains cannot build a perfect lattice on it. A graded fixed bed ([bed.fixed] distribution) is
// no lattice: its grains are poured, settled on the bottom wall and then held (as the fixed
// beds of Kidanemariam & Uhlmann 2014 are the bottom of a settled bed).
#include <cstdint>
#include <optional>

#include "cases/settle.hpp"
#include "cases/size_distribution.hpp"

#include "config/config.hpp"
#include "core/box.hpp"
#include "dem/particles.hpp"

namespace sandflow::cases {

enum class Stacking { fcc, hcp };  // ABCABC... or ABAB...

struct FixedBedParams {
  long layers = 3;
  real diameter = 0.5e-3;        // [m]
  Stacking stacking = Stacking::fcc;
  real perturb = 0.2;            // top layer raised by U(0, perturb) d_p
  std::uint64_t seed = 1;
  std::uint16_t material = 0;
  // A graded bed: its size distribution and settled thickness [m] (then layers, stacking and
  // perturb do not apply).
  std::optional<SizeDistribution> graded;
  real thickness = 0;
  /// The grains of a graded bed of this thickness over `area` [m^2]: thickness x area x
  /// graded_packing / (pi/6 <d^3>).
  long graded_count(real area) const;
};

/// The solid fraction a poured graded bed settles to, which sets its grain count: 0.606 measured
/// for lognormal sigma_g 1.3 (tests/cases/settled_bed_test.cpp; equal grains 0.589).
inline constexpr real graded_packing = 0.6;

/// Reads [bed.fixed].
FixedBedParams read_fixed_bed(Section s);

struct FixedBedInfo {
  long count = 0;
  long per_layer = 0;
  real top = 0;            // highest grain top (centre + radius) [m]
  real row_spacing = 0;    // lattice spacing across rows [m] (sqrt(3)/2 d when it fits)
  real along_spacing = 0;  // spacing along a row [m] (d when it fits)
  int row_axis = 0;        // axis (0 = x, 2 = z) the close-packed rows run along
};

/// Appends the fixed grains on the bottom y = box.lo.y of `box`, ids from `first_id`. The lattice
/// is oriented and stretched (never compressed) to fit the box's x and z lengths exactly, so the
/// periodic seams need no gap; the orientation with the smaller stretch is chosen. On a walled
/// axis, sites closer than one radius to a wall are dropped.
FixedBedInfo build_fixed_bed(dem::Particles& p, const FixedBedParams& prm, const Box& box,
                             real density, std::int64_t first_id);

/// A graded fixed bed: graded_count grains inserted at random over the whole footprint of `sys`'s
/// domain (fixed grains already in `p` are obstacles), settled on the bottom wall with the DEM
/// of `sys` (its materials and step; `settle` ends it) and appended to `p` as fixed grains at
/// rest, ids from `first_id`. `sys`'s grains are replaced. The top is the highest grain top.
FixedBedInfo build_graded_fixed_bed(dem::System& sys, dem::Particles& p, const FixedBedParams& prm,
                                    const SettleParams& settle, real density, std::int64_t first_id);

}  // namespace sandflow::cases
