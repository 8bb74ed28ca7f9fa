// Bedform height, wavelength and migration velocity recovered from migrating synthetic beds
// with noise: a sinusoid and a ripple-shaped (asymmetric triangular) bed.
#include "analysis/bedforms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace sandflow;
using namespace sandflow::analysis;

namespace {
constexpr real d = 0.5e-3;
constexpr real Lx = 312 * d;  // the paper's domain length
constexpr int nx = 120;       // and its streamwise mesh

/// eta(x, t) = base + shape(x - U t) + Gaussian noise of `sigma`, at the cell centres.
BedSurfaceSeries migrating(const std::function<real(real)>& shape, real U, real sigma, int rows,
                           real dt, std::uint64_t seed) {
  BedSurfaceSeries s;
  for (int i = 0; i < nx; ++i) s.x.push_back((i + 0.5) * Lx / nx);
  std::mt19937_64 rng(seed);
  std::normal_distribution<real> noise(0, sigma);
  for (int r = 0; r < rows; ++r) {
    const real t = 10 + r * dt;
    s.time.push_back(t);
    std::vector<real> eta;
    for (real x : s.x) eta.push_back(0.005 + shape(x - U * t) + noise(rng));
    s.eta.push_back(std::move(eta));
  }
  return s;
}

/// An asymmetric triangle of height h and wavelength l: a stoss rising over 80 % of the
/// wavelength, a lee falling over the other 20 % (ripple-like), periodic.
real ripple(real x, real h, real l) {
  real xi = std::fmod(x, l) / l;
  if (xi < 0) xi += 1;
  return xi < 0.8 ? h * xi / 0.8 : h * (1 - xi) / 0.2;
}
}  // namespace

TEST(Bedforms, LagOfAShiftedProfileIsExactBetweenSamples) {
  // A band-limited profile shifted by a fraction of a cell: the Fourier-series
  // cross-correlation recovers the lag to round-off (1e-12 of the length), both signs.
  std::vector<real> a, b, c;
  const real s = 0.37 * Lx / nx;
  for (int i = 0; i < nx; ++i) {
    const real x = (i + 0.5) * Lx / nx;
    auto f = [](real y) {
      return std::sin(2 * pi * 2 * y / Lx) + 0.3 * std::cos(2 * pi * 5 * y / Lx);
    };
    a.push_back(f(x));
    b.push_back(f(x - s));
    c.push_back(f(x + 3.2 * s));
  }
  EXPECT_NEAR(periodic_lag(a, b, Lx, 0, 0.5 * Lx), s, 1e-12 * Lx);
  EXPECT_NEAR(periodic_lag(a, c, Lx, 0, 0.5 * Lx), -3.2 * s, 1e-12 * Lx);
  const auto back = periodic_shift(b, s, Lx);  // b(x + s) = a(x)
  for (int i = 0; i < nx; ++i)
    EXPECT_NEAR(back[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(i)], 1e-12);
}

TEST(Bedforms, MigratingSinusoidWithNoise) {
  // The paper's case 1: L_d = 156 d_p (two waves in 312 d_p), H_d = 3.1 d_p, U_d = 0.017 U_b
  // with U_b = 0.39 m/s, profiles every 0.05 s over 2.5 s (a third of a wavelength), noise of
  // 5 % of H_d. Tolerance 2 % (the requirement): the noise moves each lag by ~sigma / slope /
  // sqrt(n) ~ 0.01 cell and the fitted slope averages 50 of them; the moving-frame average of
  // 50 rows leaves ~0.7 % of H_d of noise on its extremes.
  const real H = 3.1 * d, L = 156 * d, U = 0.017 * 0.39;
  auto shape = [&](real x) { return 0.5 * H * std::sin(2 * pi * x / L); };
  const auto s = migrating(shape, U, 0.05 * H, 51, 0.05, 7);
  const auto g = bedform_geometry(s, 0, s.time.size());
  EXPECT_NEAR(g.migration_velocity / U, 1.0, 0.02);
  EXPECT_NEAR(g.wavelength / L, 1.0, 0.02);
  EXPECT_EQ(g.waves, 2);
  EXPECT_NEAR(g.height / H, 1.0, 0.02);
  EXPECT_NEAR(g.displacement.back(), U * 2.5, 0.02 * U * 2.5);
}

TEST(Bedforms, MigratingRippleWithNoise) {
  // The paper's case 2 scale: one ripple of 312 d_p, H_d = 11.6 d_p, U_d = 0.053 U_b with
  // U_b = 0.52 m/s; noise 3 % of H_d. Same 2 % tolerance: the crest and trough are corners,
  // which the Fourier shift into the moving frame rounds by a fraction of a cell times the
  // lee slope (H / (0.2 L) x 0.5 dx ~ 1 % of H).
  const real H = 11.6 * d, L = Lx, U = 0.053 * 0.52;
  const auto s = migrating([&](real x) { return ripple(x, H, L); }, U, 0.03 * H, 81, 0.05, 11);
  const auto g = bedform_geometry(s, 0, s.time.size());
  EXPECT_NEAR(g.migration_velocity / U, 1.0, 0.02);
  EXPECT_EQ(g.waves, 1);
  EXPECT_NEAR(g.wavelength / L, 1.0, 1e-12);
  EXPECT_NEAR(g.height / H, 1.0, 0.02);
}

TEST(Bedforms, StationaryBedHasNoMigration) {
  // The same ripple at rest, noise-free: the lag of identical profiles is zero to round-off.
  const auto s = migrating([&](real x) { return ripple(x, 3 * d, Lx / 3); }, 0, 0, 10, 0.1, 1);
  const auto g = bedform_geometry(s, 0, s.time.size());
  EXPECT_NEAR(g.migration_velocity, 0, 1e-12);
  EXPECT_EQ(g.waves, 3);
}
