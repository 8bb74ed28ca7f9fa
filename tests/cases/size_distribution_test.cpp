// Graded beds: the diameters drawn follow the configured distribution, by number and by mass
// (Kolmogorov-Smirnov bounds), and the config errors name their keys.
#include "cases/size_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace sandflow;
using namespace sandflow::cases;

namespace {

// The Kolmogorov-Smirnov distance of the sample, by number and by mass (each grain weighted by
// d^3), to the distribution's own CDFs; and the effective sample size of the mass weighting,
// (sum w)^2 / sum w^2, which sets the mass bound.
struct Ks {
  real number = 0, mass = 0, n_mass = 0;
};

Ks ks_of(const SizeDistribution& g, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<real> d(n);
  for (real& x : d) x = g.sample(rng);
  std::sort(d.begin(), d.end());
  real total = 0, total2 = 0;
  for (real x : d) total += x * x * x, total2 += std::pow(x, 6);
  Ks k;
  k.n_mass = total * total / total2;
  real mass = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const real F = g.number_finer(d[i]);
    k.number = std::max({k.number, std::abs(F - static_cast<real>(i) / n), std::abs(F - static_cast<real>(i + 1) / n)});
    const real M = g.mass_finer(d[i]);
    const real before = mass / total;
    mass += d[i] * d[i] * d[i];
    k.mass = std::max({k.mass, std::abs(M - before), std::abs(M - mass / total)});
  }
  return k;
}

// 1.95 / sqrt(n): the distance a correct sampler exceeds with probability 0.1 %.
real bound(real n) { return 1.95 / std::sqrt(n); }

SizeDistribution lognormal(real d50, real sigma_g) {
  SizeDistribution g;
  g.kind = SizeDistribution::Kind::lognormal;
  g.d50 = d50;
  g.sigma_g = sigma_g;
  g.d_min = d50 / (sigma_g * sigma_g);
  g.d_max = d50 * sigma_g * sigma_g;
  return g;
}

SizeDistribution sieve() {
  SizeDistribution g;
  g.kind = SizeDistribution::Kind::sieve;
  g.sizes = {0.3e-3, 0.4e-3, 0.5e-3, 0.6e-3, 0.8e-3};
  g.fractions = {0.1, 0.3, 0.4, 0.2};
  g.d_min = g.sizes.front();
  g.d_max = g.sizes.back();
  return g;
}

std::string error_of(const std::string& toml) {
  try {
    Config c = Config::from_string(toml);
    Section s = c.section("bed").sub("mobile");
    read_size_distribution(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SizeDistribution, LognormalMatchesByNumberAndByMass) {
  // sigma_g 1.3 (a well-sorted sand) and 1.6: the number distribution drawn is the mass
  // lognormal shifted by Hatch-Choate; drawing the mass lognormal itself would put the sample's
  // mass median exp(3 ln^2 sigma_g) above d50 (1.23x for sigma_g 1.3), far outside the bound.
  for (real sg : {1.3, 1.6}) {
    const SizeDistribution g = lognormal(0.5e-3, sg);
    const std::size_t n = 20000;
    const Ks k = ks_of(g, n, 7);
    EXPECT_LT(k.number, bound(n)) << "sigma_g " << sg;
    EXPECT_LT(k.mass, bound(k.n_mass)) << "sigma_g " << sg << ", effective n " << k.n_mass;
    EXPECT_NEAR(g.mass_finer(0.5e-3), 0.5, 1e-12);  // d50 is the mass median
  }
}

TEST(SizeDistribution, SieveCurveMatchesByNumberAndByMass) {
  const SizeDistribution g = sieve();
  const std::size_t n = 20000;
  const Ks k = ks_of(g, n, 11);
  EXPECT_LT(k.number, bound(n));
  EXPECT_LT(k.mass, bound(k.n_mass)) << "effective n " << k.n_mass;
  // The mass retained between sieves is the table's.
  real f = 0;
  for (std::size_t c = 0; c < g.fractions.size(); ++c) {
    EXPECT_NEAR(g.mass_finer(g.sizes[c + 1]) - g.mass_finer(g.sizes[c]), g.fractions[c], 1e-12);
    f += g.fractions[c];
  }
  EXPECT_NEAR(f, 1, 1e-12);
}

TEST(SizeDistribution, MeanVolumeIsTheSamplesMean) {
  // mean_cube sets the grain count of a bed given by thickness: the sample mean of d^3 must
  // agree within four standard errors.
  for (const SizeDistribution& g : {lognormal(0.5e-3, 1.3), lognormal(0.5e-3, 1.6), sieve()}) {
    std::mt19937_64 rng(3);
    const std::size_t n = 50000;
    real s = 0, s2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const real d = g.sample(rng), v = d * d * d;
      s += v, s2 += v * v;
      ASSERT_GE(d, g.d_min);
      ASSERT_LE(d, g.d_max);
    }
    const real mean = s / n, se = std::sqrt((s2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, g.mean_cube(), 4 * se);
  }
}

TEST(SizeDistribution, ConfigErrorsNameTheKey) {
  const std::string head = "[bed.mobile]\ndistribution = ";
  const auto has = [](const std::string& e, const std::string& what) {
    return e.find(what) != std::string::npos;
  };
  EXPECT_EQ(error_of(head + "\"lognormal\"\nd50 = 5e-4\nsigma_g = 1.3\n"), "");
  EXPECT_TRUE(has(error_of(head + "\"lognormal\"\nsigma_g = 1.3\n"), "[bed.mobile] d50"));
  EXPECT_TRUE(has(error_of(head + "\"lognormal\"\nd50 = 5e-4\nsigma_g = 1.0\n"), "[bed.mobile] sigma_g"));
  EXPECT_TRUE(has(error_of(head + "\"lognormal\"\nd50 = 5e-4\nsigma_g = 1.3\ndiameter_range = [6e-4, 8e-4]\n"),
                  "must contain d50"));
  const std::string sv = head + "\"sieve\"\nsieve_sizes = [3e-4, 4e-4, 6e-4]\n";
  EXPECT_EQ(error_of(sv + "sieve_fractions = [0.4, 0.6]\n"), "");
  EXPECT_TRUE(has(error_of(sv + "sieve_fractions = [0.4, 0.5]\n"), "sum to 0.9"));
  EXPECT_TRUE(has(error_of(sv + "sieve_fractions = [1.0]\n"), "[bed.mobile] sieve_fractions"));
  EXPECT_TRUE(has(error_of(head + "\"sieve\"\nsieve_sizes = [4e-4, 3e-4]\nsieve_fractions = [1.0]\n"),
                  "must ascend"));
}
