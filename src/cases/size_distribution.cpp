#include "cases/size_distribution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace sandflow::cases {

namespace {

real phi(real x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// The lognormal's number distribution in u = ln d: normal, mean ln d50 - 3 s^2, std s = ln
// sigma_g (Hatch-Choate), truncated to [ln d_min, ln d_max].
struct LogNormal {
  real mu, s, a, b;  // a, b: the truncation in standard units
  explicit LogNormal(const SizeDistribution& g)
      : mu(std::log(g.d50) - 3 * std::log(g.sigma_g) * std::log(g.sigma_g)),
        s(std::log(g.sigma_g)),
        a((std::log(g.d_min) - mu) / s),
        b((std::log(g.d_max) - mu) / s) {}
};

// Within a sieve class [u0, u1] of u = ln d the mass is uniform in u, so the number density is
// proportional to exp(-3u): F(u) = (e^{-3 u0} - e^{-3u}) / (e^{-3 u0} - e^{-3 u1}).
real class_number_finer(real u0, real u1, real u) {
  return (std::exp(-3 * u0) - std::exp(-3 * u)) / (std::exp(-3 * u0) - std::exp(-3 * u1));
}
// <d^3> by number within the class: (u1 - u0) / int e^{-3u} du.
real class_mean_cube(real u0, real u1) {
  return (u1 - u0) / ((std::exp(-3 * u0) - std::exp(-3 * u1)) / 3);
}
// The number fraction of each sieve class: mass fraction / <d^3>, normalised.
std::vector<real> class_numbers(const SizeDistribution& g) {
  std::vector<real> w(g.fractions.size());
  real sum = 0;
  for (std::size_t k = 0; k < w.size(); ++k)
    sum += w[k] = g.fractions[k] / class_mean_cube(std::log(g.sizes[k]), std::log(g.sizes[k + 1]));
  for (real& x : w) x /= sum;
  return w;
}

}  // namespace

real SizeDistribution::sample(std::mt19937_64& rng) const {
  std::uniform_real_distribution<real> unit(0.0, 1.0);
  switch (kind) {
    case Kind::monodisperse: return d_max;
    case Kind::uniform: return d_min + (d_max - d_min) * unit(rng);
    case Kind::lognormal: {
      // Box-Muller, rejected outside the truncation (at most ~30 % for sigma_g up to 2).
      const LogNormal n(*this);
      for (;;) {
        const real r = std::sqrt(-2 * std::log(1 - unit(rng))), t = 2 * pi * unit(rng);
        const real z = r * std::cos(t);
        if (z >= n.a && z <= n.b) return std::clamp(std::exp(n.mu + n.s * z), d_min, d_max);
      }
    }
    case Kind::sieve: break;
  }
  const std::vector<real> w = class_numbers(*this);
  real x = unit(rng);
  std::size_t k = 0;
  while (k + 1 < w.size() && x >= w[k]) x -= w[k++];
  const real u0 = std::log(sizes[k]), u1 = std::log(sizes[k + 1]);
  const real F = unit(rng);
  const real u = -std::log(std::exp(-3 * u0) - F * (std::exp(-3 * u0) - std::exp(-3 * u1))) / 3;
  return std::clamp(std::exp(u), sizes[k], sizes[k + 1]);
}

real SizeDistribution::mean_cube() const {
  switch (kind) {
    case Kind::monodisperse: return d_max * d_max * d_max;
    case Kind::uniform:  // (d1^4 - d0^4) / (4 (d1 - d0))
      return (std::pow(d_max, 4) - std::pow(d_min, 4)) / (4 * (d_max - d_min));
    case Kind::lognormal: {
      // E[e^{3u}] of the truncated normal: e^{3 mu + 9 s^2 / 2} (Phi(b - 3s) - Phi(a - 3s)) /
      // (Phi(b) - Phi(a)).
      const LogNormal n(*this);
      return std::exp(3 * n.mu + 4.5 * n.s * n.s) * (phi(n.b - 3 * n.s) - phi(n.a - 3 * n.s)) /
             (phi(n.b) - phi(n.a));
    }
    case Kind::sieve: break;
  }
  const std::vector<real> w = class_numbers(*this);
  real m = 0;
  for (std::size_t k = 0; k < w.size(); ++k)
    m += w[k] * class_mean_cube(std::log(sizes[k]), std::log(sizes[k + 1]));
  return m;
}

real SizeDistribution::number_finer(real d) const {
  if (kind == Kind::monodisperse) return d < d_max ? 0 : 1;
  if (d <= d_min) return 0;
  if (d >= d_max) return 1;
  switch (kind) {
    case Kind::monodisperse: break;
    case Kind::uniform: return (d - d_min) / (d_max - d_min);
    case Kind::lognormal: {
      const LogNormal n(*this);
      return (phi((std::log(d) - n.mu) / n.s) - phi(n.a)) / (phi(n.b) - phi(n.a));
    }
    case Kind::sieve: break;
  }
  const std::vector<real> w = class_numbers(*this);
  real f = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (d >= sizes[k + 1]) { f += w[k]; continue; }
    return f + w[k] * class_number_finer(std::log(sizes[k]), std::log(sizes[k + 1]), std::log(d));
  }
  return 1;
}

real SizeDistribution::mass_finer(real d) const {
  if (kind == Kind::monodisperse) return d < d_max ? 0 : 1;
  if (d <= d_min) return 0;
  if (d >= d_max) return 1;
  switch (kind) {
    case Kind::monodisperse: break;
    case Kind::uniform:  // mass density d^3 on [d_min, d_max]
      return (std::pow(d, 4) - std::pow(d_min, 4)) / (std::pow(d_max, 4) - std::pow(d_min, 4));
    case Kind::lognormal: {
      const real s = std::log(sigma_g), m = std::log(d50);
      const real a = (std::log(d_min) - m) / s, b = (std::log(d_max) - m) / s;
      return (phi((std::log(d) - m) / s) - phi(a)) / (phi(b) - phi(a));
    }
    case Kind::sieve: break;
  }
  real f = 0;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    if (d >= sizes[k + 1]) { f += fractions[k]; continue; }
    return f + fractions[k] * std::log(d / sizes[k]) / std::log(sizes[k + 1] / sizes[k]);
  }
  return 1;
}

SizeDistribution read_size_distribution(Section& s) {
  SizeDistribution g;
  const std::string kind =
      s.choice("distribution", "monodisperse", {"monodisperse", "uniform", "lognormal", "sieve"});
  using K = SizeDistribution::Kind;
  g.kind = kind == "monodisperse" ? K::monodisperse
           : kind == "uniform"    ? K::uniform
           : kind == "lognormal"  ? K::lognormal
                                  : K::sieve;
  const auto range = [&](std::vector<real> def) {
    const auto r = s.reals("diameter_range", def, positive());
    if (r.size() != 2 || !(r[1] > r[0]))
      s.fail("diameter_range", "must be [d_min, d_max] with d_max > d_min > 0 (metres)");
    g.d_min = r[0];
    g.d_max = r[1];
  };
  switch (g.kind) {
    case K::monodisperse: g.d_min = g.d_max = s.require_real("diameter", positive()); break;
    case K::uniform: range({}); break;
    case K::lognormal:
      g.d50 = s.require_real("d50", positive());
      g.sigma_g = s.require_real("sigma_g", Range{1.0, 3.0, true, false});
      // Default truncation: two geometric standard deviations of the mass distribution.
      range({g.d50 / (g.sigma_g * g.sigma_g), g.d50 * g.sigma_g * g.sigma_g});
      if (!(g.d_min < g.d50 && g.d50 < g.d_max))
        s.fail("diameter_range", fmt::format("[{:g}, {:g}] must contain d50 = {:g}", g.d_min, g.d_max, g.d50));
      break;
    case K::sieve: {
      g.sizes = s.reals("sieve_sizes", {}, positive());
      g.fractions = s.reals("sieve_fractions", {}, non_negative());
      if (g.sizes.size() < 2)
        s.fail("sieve_sizes", "needs at least two sieve sizes [m], ascending");
      for (std::size_t k = 0; k + 1 < g.sizes.size(); ++k)
        if (!(g.sizes[k + 1] > g.sizes[k]))
          s.fail("sieve_sizes", fmt::format("must ascend: {:g} follows {:g}", g.sizes[k + 1], g.sizes[k]));
      if (g.fractions.size() + 1 != g.sizes.size())
        s.fail("sieve_fractions", fmt::format("has {} mass fractions; {} sieve sizes bound {} classes",
                                              g.fractions.size(), g.sizes.size(), g.sizes.size() - 1));
      real sum = 0;
      for (real f : g.fractions) sum += f;
      if (std::abs(sum - 1) > 1e-6)
        s.fail("sieve_fractions", fmt::format("sum to {:.8g}; the mass fractions must sum to 1", sum));
      g.d_min = g.sizes.front();
      g.d_max = g.sizes.back();
      break;
    }
  }
  return g;
}

}  // namespace sandflow::cases
