#pragma once
// Grain-size distributions of a bed ([bed.mobile] distribution): one size, a uniform range, a
// lognormal by its mass median d50 and geometric standard deviation sigma_g, or a sieve curve
// (mass fractions between sieve sizes). Sieve curves and d50 are by mass, as a sample is
// weighed; grains are drawn one by one, so each is drawn from the number distribution that
// has that mass distribution: a grain of diameter d weighs d^3, so the number density is the
// mass density over d^3 (for a lognormal, the Hatch-Choate relation: the number median is
// d50 exp(-3 ln^2 sigma_g), sigma_g unchanged).
#include <random>
#include <vector>

#include "config/config.hpp"
#include "core/types.hpp"

namespace sandflow::cases {

struct SizeDistribution {
  enum class Kind { monodisperse, uniform, lognormal, sieve };
  Kind kind = Kind::monodisperse;
  real d_min = 0.5e-3, d_max = 0.5e-3;  // the range of diameters drawn [m]
  real d50 = 0, sigma_g = 1;            // lognormal: mass median [m], geometric std (> 1)
  std::vector<real> sizes;              // sieve: ascending sieve sizes [m], d_min .. d_max
  std::vector<real> fractions;          // sieve: mass fraction between sizes[k] and sizes[k+1]

  /// One diameter, from the number distribution (std::mt19937_64 draws via unit in [0, 1)).
  real sample(std::mt19937_64& rng) const;
  /// <d^3> over the number distribution (the mean grain volume is pi/6 of it).
  real mean_cube() const;
  /// Fraction of the grains (by number) and of the mass finer than d.
  real number_finer(real d) const;
  real mass_finer(real d) const;
};

/// Reads distribution, diameter / diameter_range / d50, sigma_g / sieve_sizes,
/// sieve_fractions of a section ([bed.mobile]); every error names its key.
SizeDistribution read_size_distribution(Section& s);

}  // namespace sandflow::cases
