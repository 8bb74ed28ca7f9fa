#pragma once
// Seeded beds: the settled mobile bed's surface shaped as a sum of sinusoids in x,
//   eta(x) = y_0 + sum_k a_k cos(2 pi m_k (x - lo_x) / L_x + phi_k),
// to measure the bed's linear response (growth rate and celerity of each mode; docs/ripples.md,
// "Which beds grow"). The mobile grains whose centre lies above eta(x) are removed: the grains
// below keep the packing and the contacts they settled into (no second settling, no shaped
// floor), the shape is exact in x at any wavelength the box holds, and it applies as well to a
// bed read from [bed.initial] from. The level y_0 puts the highest crest one grain diameter
// (or crest_depth) below the settled bed's top (the mean over cells of 2 x 2 grain diameters of
// the highest mobile grain centre), where the settled packing is whole.
#include <vector>

#include "config/config.hpp"
#include "core/comm.hpp"
#include "core/types.hpp"
#include "dem/system.hpp"

namespace sandflow::cases {

struct BedSeed {
  std::vector<long> modes;      // m_k: the wavelength is L_x / m_k
  std::vector<real> amplitude;  // a_k, half the crest-to-trough height [m]
  std::vector<real> phase;      // phi_k [rad] (the key is in degrees)
  real crest_depth = -1;        // the highest crest below the settled top [m]; < 0: one diameter
  bool empty() const { return modes.empty(); }
  /// sum_k a_k cos(2 pi m_k s / length + phi_k) at s = x - lo_x.
  real relief(real s, real length) const;
};

/// [bed.seed] modes, amplitudes [m], phases [deg] (default 0): lists of one length, modes >= 1
/// and distinct, amplitudes > 0; crest_depth [m] (default one mobile diameter). Empty when the
/// section is absent.
BedSeed read_bed_seed(Section bed);

struct SeedReport {
  long removed = 0;    // mobile grains removed, all ranks
  real settled_top = 0;  // the settled bed's top (mean of the cells' highest centres) [m]
  real level = 0;      // y_0 [m]
  real crest = 0, trough = 0;  // y_0 + max and min of the relief [m]
};

/// Carves the bed of `sys` (init()ed; collective over `comm`, which holds its grains) and
/// init()s it again. InputError naming [bed.seed] amplitudes when the deepest trough would lie
/// below the top of the fixed grains plus half a mobile diameter (the mobile layer's depth).
SeedReport seed_bed(dem::System& sys, const BedSeed& seed, const Comm& comm);

}  // namespace sandflow::cases
