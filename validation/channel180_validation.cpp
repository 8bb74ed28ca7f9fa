// Closed turbulent channel at Re_tau ~ 180 (cases/channel180.toml): one-equation LES on a
// 32 x 48 x 32 grid, compared with Dean's correlation, the log law and a few values of the
// DNS of Moser, Kim & Mansour (1999, Re_tau = 178) transcribed here. Runs the case's t_end
// (30 s of flow, ~16,000 steps; 5-10 minutes on one core). Results of grid and model sweeps:
// docs/fluid.md, Validation. Writes the profiles to
// channel180_profiles.csv in the working directory (validation/plot_channel.py plots them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "cases/channel.hpp"

using namespace sandflow;

TEST(ChannelValidation, ReTau180OneEquationLes) {
  // Overrides for sweeps, e.g. CHANNEL180_OVERRIDES="grid.nx=48 grid.nz=48 run.t_end=20".
  std::vector<std::string> overrides;
  if (const char* env = std::getenv("CHANNEL180_OVERRIDES")) {
    std::istringstream in(env);
    for (std::string o; in >> o;) overrides.push_back(o);
  }
  Config cfg = Config::from_file(std::string(SANDFLOW_SOURCE_DIR) + "/cases/channel180.toml",
                                 overrides);
  const double t_end = cfg.section("run").require_real("t_end", positive());
  cases::ChannelFlow sim(cases::read_channel_spec(cfg));
  const double t_stat = sim.spec().statistics.start;
  sim.prepare();
  // The driving force of every step after t_stat, dt-weighted, in kBatches equal time windows:
  // the scatter of the windows' C_f gives the standard error of the mean (batch means; the
  // windows are several correlation times of the box-averaged wall shear long).
  constexpr int kBatches = 8;
  std::vector<double> batch_f(kBatches, 0.0), batch_t(kBatches, 0.0);
  double next_report = 0;
  while (sim.time() < t_end) {
    const double t0 = sim.time();
    sim.advance();
    const double dt = sim.time() - t0;
    if (sim.time() > t_stat) {
      const auto b = std::min<int>(kBatches - 1, static_cast<int>(kBatches * (sim.time() - t_stat) /
                                                                   (t_end - t_stat)));
      batch_f[b] += sim.flow().driving() * dt;
      batch_t[b] += dt;
    }
    if (sim.time() >= next_report) {
      std::printf("t = %6.3f s  step %6ld  dt %.3g  U_b %.5f  u_tau(wall) %.5f  u_tau(force) %.5f\n",
                  sim.time(), sim.step_count(), sim.dt(), sim.flow().bulk_velocity(),
                  sim.utau_wall(), sim.utau_force());
      std::fflush(stdout);
      next_report += 0.5;
    }
  }
  const auto& st = sim.statistics();
  ASSERT_GT(st.samples(), 100);
  st.write_csv("channel180_profiles.csv", sim.flow().grid(), sim.spec().flow.nu);

  const double nu = sim.spec().flow.nu, ub = sim.spec().flow.u_bulk, h = sim.half_height();
  // The closed channel has two walls: u_tau from the mean driving force f h (momentum balance),
  // and from the bottom wall's mean shear; in a statistically steady state they agree.
  const double utau_force = std::sqrt(st.mean_driving() * h);
  const double utau_wall = std::sqrt(st.mean_wall_shear());
  const double re_b = 2 * h * ub / nu, re_tau = utau_force * h / nu;
  const double cf = 2 * utau_force * utau_force / (ub * ub);
  const double cf_dean = 0.073 * std::pow(re_b, -0.25);
  double cf_sum = 0, cf_sq = 0;
  for (int b = 0; b < kBatches; ++b) {
    const double cfb = 2 * batch_f[b] / batch_t[b] * h / (ub * ub);
    cf_sum += cfb;
    cf_sq += cfb * cfb;
  }
  const double cf_mean = cf_sum / kBatches;
  const double cf_err =
      std::sqrt(std::max(0.0, cf_sq / kBatches - cf_mean * cf_mean) / (kBatches - 1));
  std::printf("Re_b %.0f  Re_tau %.1f (force), %.1f (wall)  C_f %.5f +- %.5f (standard error, "
              "%d batch means)  Dean %.5f (%+.1f %% +- %.1f %%)  MKM 0.00814\n",
              re_b, re_tau, utau_wall * h / nu, cf, cf_err, kBatches, cf_dean,
              100 * (cf / cf_dean - 1), 100 * cf_err / cf_dean);
  // Mean profile in wall units against MKM (U+ at y+ ~ 10, 30, 100, 178) and the log law.
  const auto& g = sim.flow().grid();
  const double mkm_yp[] = {10.41, 30.02, 98.04, 178.1}, mkm_up[] = {8.774, 13.87, 17.09, 18.30};
  for (int m = 0; m < 4; ++m) {
    // Linear interpolation of the LES profile (bottom half) at y+.
    const double y = mkm_yp[m] * nu / utau_force;
    int j = 0;
    while (j + 1 < g.ny / 2 && g.yc(j + 1) < y) ++j;
    const double a = (y - g.yc(j)) / (g.yc(j + 1) - g.yc(j));
    const double up = ((1 - a) * st.mean(cases::ChannelStatistics::U, j) +
                       a * st.mean(cases::ChannelStatistics::U, j + 1)) / utau_force;
    const double loglaw = std::log(mkm_yp[m]) / 0.41 + 5.2;
    std::printf("y+ %6.1f  U+ LES %.2f  MKM %.2f  log law %.2f\n", mkm_yp[m], up, mkm_up[m],
                mkm_yp[m] > 30 ? loglaw : NAN);
  }
  EXPECT_NEAR(cf, cf_dean, 0.05 * cf_dean) << "C_f vs Dean's correlation (target 5 %)";
  EXPECT_NEAR(utau_wall, utau_force, 0.05 * utau_force) << "momentum balance";
}
