// `analyze modes` (analysis/bed_modes.hpp) on a synthetic run whose bed holds a growing and a
// decaying mode of known rates and celerities, plus noise: the fits must return them.
#include "analysis/bed_modes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "../input_error.hpp"
#include "../io/io_test_support.hpp"
#include "analysis/csv_table.hpp"

using namespace sandflow;
using namespace sandflow::analysis;

namespace {

constexpr real d = 0.5e-3, L = 128 * d, U_b = 0.5, H_b = 0.0115;
constexpr int n = 64;
constexpr double t_release = 0.5, dt = 0.01;
// Mode 2 (64 d_p) grows at 1.5 / s moving at 0.02 m/s; mode 5 (25.6 d_p) decays at 3 / s
// moving at 0.05 m/s.
struct Wave {
  int k;
  real a0, sigma, c, phi;
};
constexpr Wave growing{2, 1.0 * d, 1.5, 0.02, 0.7}, decaying{5, 2.0 * d, -3.0, 0.05, -2.0};

real eta(real x, double ts) {
  real e = 4e-3;
  for (const Wave& w : {growing, decaying}) {
    const real kappa = 2 * pi * w.k / L;
    e += w.a0 * std::exp(w.sigma * ts) * std::cos(kappa * (x - w.c * ts) + w.phi);
  }
  return e;
}

// config.toml, stages.csv (settle at 0, frozen at 0.1 s, release at 0.5 s) and bed_surface.csv
// with rows from the frozen stage on (a flat bed before the release, which the fit must skip),
// every 0.01 s to 3.15 s after the release; white noise of 0.05 d_p on each column.
void write_run(const std::filesystem::path& dir) {
  std::ofstream(dir / "config.toml") << "[bed.mobile]\ndiameter = 0.5e-3\n[fluid]\nu_bulk = 0.5\n"
                                        "[coupling]\nflow_depth = 0.0115\n";
  std::ofstream(dir / "stages.csv") << "time,stage,step\n0,0,0\n0.1,1,100\n0.5,2,2100\n";
  std::ofstream f(dir / "bed_surface.csv");
  f << "time";
  for (int i = 0; i < n; ++i) f << "," << bed_column_name((i + 0.5) * L / n);
  f << "\n";
  std::mt19937_64 rng(7);
  std::normal_distribution<real> noise(0, 0.05 * d);
  f.precision(17);
  for (int r = 0; r <= 350; ++r) {
    const double t = 0.15 + r * dt, ts = t - t_release;
    f << t;
    for (int i = 0; i < n; ++i) f << "," << (ts < 0 ? 4e-3 : eta((i + 0.5) * L / n, ts)) + noise(rng);
    f << "\n";
  }
}

}  // namespace

TEST(BedModes, GrowingAndDecayingModesGiveTheirRatesAndCelerities) {
  io::test::ScratchDir dir;
  write_run(dir.path());
  ModeOptions o;
  o.run_dir = dir.path();
  o.window = std::pair<real, real>{0.0, 1.0};
  const auto a = analyze_modes(o);
  EXPECT_NEAR(a.t_release, t_release, 1e-12);
  EXPECT_EQ(a.rows, 101u);  // 0, 0.01, ..., 1.0 s after the release
  ASSERT_EQ(a.modes.size(), static_cast<std::size_t>(n / 2 - 1));
  for (const Wave& w : {growing, decaying}) {
    const ModeFit& m = a.modes[static_cast<std::size_t>(w.k - 1)];
    EXPECT_EQ(m.mode, w.k);
    EXPECT_NEAR(m.wavelength, L / w.k, 1e-12 * L);
    // 5 %: the tolerance; the noise (0.05 d_p per column, 0.009 d_p per mode) moves
    // each rate by well under 1 %.
    EXPECT_NEAR(m.growth_rate, w.sigma, 0.05 * std::abs(w.sigma)) << "mode " << w.k;
    EXPECT_NEAR(m.celerity, w.c, 0.05 * w.c) << "mode " << w.k;
    EXPECT_NEAR(m.amplitude_start, w.a0, 0.05 * w.a0) << "mode " << w.k;
    EXPECT_NEAR(m.amplitude_end, w.a0 * std::exp(w.sigma), 0.05 * w.a0 * std::exp(w.sigma));
    // The standard errors cover the truth, and are small against the rates.
    EXPECT_LT(std::abs(m.growth_rate - w.sigma), 4 * m.growth_rate_se + 1e-9) << "mode " << w.k;
    EXPECT_LT(m.growth_rate_se, 0.05 * std::abs(w.sigma));
  }
  // A mode that holds only noise has no rate to speak of against the seeded ones.
  EXPECT_LT(a.modes[0].amplitude_start, 0.05 * d);
  // The table: one row per mode, rates also in units of U_b / H_b.
  const auto t = read_csv(dir.path() / "analysis" / "modes.csv");
  ASSERT_EQ(t.rows.size(), a.modes.size());
  const auto& row = t.rows[static_cast<std::size_t>(growing.k - 1)];
  EXPECT_DOUBLE_EQ(row[t.column("wavelength_dp")], 64.0);
  EXPECT_DOUBLE_EQ(row[t.column("growth_rate_hb_ub")], row[t.column("growth_rate_per_s")] * H_b / U_b);
  EXPECT_DOUBLE_EQ(row[t.column("celerity_ub")], row[t.column("celerity_m_s")] / U_b);
  const auto amp = read_csv(dir.path() / "analysis" / "mode_amplitudes.csv");
  EXPECT_EQ(amp.rows.size(), 316u);  // every row from the release on, 0 to 3.15 s
}

TEST(BedModes, ANoiseFloorEndsTheFitOfADecayedMode) {
  io::test::ScratchDir dir;
  write_run(dir.path());
  ModeOptions o;
  o.run_dir = dir.path();
  // Over 3.15 s mode 5 decays from 2 d_p to 1.6e-4 d_p, far below the noise of 0.009 d_p per
  // mode: fitted over all of it, its rate is the noise's. With a floor of 0.1 d_p the fit ends
  // where 2 e^(-3 t) = 0.1, t = 1.0 s, and the rate is the mode's again.
  const auto all = analyze_modes(o);
  const real sigma = decaying.sigma;
  EXPECT_GT(std::abs(all.modes[4].growth_rate - sigma), 0.2 * std::abs(sigma));
  o.floor = 0.1;
  const auto cut = analyze_modes(o);
  const ModeFit& m = cut.modes[4];
  EXPECT_NEAR(m.growth_rate, sigma, 0.05 * std::abs(sigma));
  EXPECT_NEAR(m.fit_end, std::log(20.0) / 3.0, 0.03);
  // The growing mode never falls below it: its fit covers the whole table.
  EXPECT_NEAR(cut.modes[1].fit_end, 3.15, 1e-9);
  EXPECT_NEAR(cut.modes[1].growth_rate, growing.sigma, 0.05 * growing.sigma);
}

TEST(BedModes, AWindowOutsideTheReleaseNamesTheOption) {
  io::test::ScratchDir dir;
  write_run(dir.path());
  ModeOptions o;
  o.run_dir = dir.path();
  o.window = std::pair<real, real>{5.0, 6.0};  // the table ends 3.15 s after the release
  const auto msg = test::input_error_of([&] { analyze_modes(o); });
  EXPECT_NE(msg.find("--window"), std::string::npos) << msg;
}
