#pragma once
// Solid fraction of a packing inside a box: the share of a regular grid of sample points that
// lies inside some grain (fixed grains count). The sampling error of an n^3 grid is of order
// d_p / (n spacing) per face, a few 1e-3 for the defaults.
#include "core/box.hpp"
#include "dem/particles.hpp"

namespace sandflow::analysis {

/// `probe` holds the box to measure; `domain` gives the periodic axes for grains near a seam.
real solid_fraction(const dem::Particles& p, const Box& probe, const Box& domain,
                    long samples_per_axis = 48);

}  // namespace sandflow::analysis
