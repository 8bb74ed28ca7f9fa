// Closed turbulent channels against the DNS of Moser, Kim & Mansour (1999): the whole
// profiles of validation/data (copied from the authors' files, see validation/data/README.md),
// not a few transcribed points. The targets (docs/fluid.md, Validation):
//   - C_f within 3 % of MKM (C_f from the mean driving force, u_tau^2 = f h),
//   - U+ within 3 % of MKM for y+ >= 5 (the lower half, DNS interpolated linearly in y+),
//   - the peaks of the resolved u'rms+, v'rms+, w'rms+ within 10 %,
//   - the momentum balance: u_tau from the wall shear and from the driving force within 5 %.
// ReTau180 runs cases/channel180.toml (32 x 48 x 32, 30 s of flow, ~20,000 steps: 5-10 min on
// one core); ReTau392 the same box scaled to 4h x 2h x 2h at Re_b 13,760 on a grid of the
// paper's wall units (dx+ 28, dz+ 22; ~1 h on one core). CHANNEL180_OVERRIDES /
// CHANNEL392_OVERRIDES change case keys for sweeps (docs/validation.md). Each writes its
// profiles to channelNNN_profiles.csv in the working directory (validation/plot_channel.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "cases/channel.hpp"

using namespace sandflow;

namespace {

// A DNS profile table: columns by name, rows from the wall to the centre line.
struct DnsTable {
  std::map<std::string, std::vector<double>> col;
  // Linear interpolation of column c at y+ (NaN outside the table).
  double at(const std::string& c, double yp) const {
    const auto& y = col.at("y_plus");
    const auto& v = col.at(c);
    for (std::size_t n = 0; n + 1 < y.size(); ++n)
      if (y[n] <= yp && yp <= y[n + 1])
        return v[n] + (v[n + 1] - v[n]) * (yp - y[n]) / (y[n + 1] - y[n]);
    return NAN;
  }
  double max(const std::string& c) const {
    const auto& v = col.at(c);
    return *std::max_element(v.begin(), v.end());
  }
};

DnsTable read_dns(const std::string& name) {
  const std::string path = std::string(SANDFLOW_SOURCE_DIR) + "/validation/data/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  DnsTable t;
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (names.empty()) {
      names = cells;
      continue;
    }
    for (std::size_t n = 0; n < cells.size() && n < names.size(); ++n)
      t.col[names[n]].push_back(std::stod(cells[n]));
  }
  return t;
}

std::vector<std::string> overrides_from(const char* env_name, std::vector<std::string> base) {
  if (const char* env = std::getenv(env_name)) {
    std::istringstream in(env);
    for (std::string o; in >> o;) base.push_back(o);
  }
  return base;
}

// Runs the closed channel, then checks it against the DNS table with MKM's C_f.
void run_and_compare(const std::vector<std::string>& overrides, const std::string& dns_file,
                     double cf_dns, const std::string& csv_out) {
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
  st.write_csv(csv_out, sim.flow().grid(), sim.spec().flow.nu);

  const double nu = sim.spec().flow.nu, ub = sim.spec().flow.u_bulk, h = sim.half_height();
  // Two walls: u_tau from the mean driving force f h (momentum balance) and from the walls'
  // mean shear; in a statistically steady state they agree.
  const double utau = std::sqrt(st.mean_driving() * h);
  const double utau_wall = std::sqrt(st.mean_wall_shear());
  const double cf = 2 * utau * utau / (ub * ub);
  double cf_sum = 0, cf_sq = 0;
  for (int b = 0; b < kBatches; ++b) {
    const double cfb = 2 * batch_f[b] / batch_t[b] * h / (ub * ub);
    cf_sum += cfb;
    cf_sq += cfb * cfb;
  }
  const double cf_mean = cf_sum / kBatches;
  const double cf_err =
      std::sqrt(std::max(0.0, cf_sq / kBatches - cf_mean * cf_mean) / (kBatches - 1));
  std::printf("Re_b %.0f  Re_tau %.1f (force), %.1f (wall)  averaging %.1f h/u_tau  C_f %.5f +- "
              "%.5f (standard error, %d batch means)  DNS %.5f (%+.1f %% +- %.1f %%)\n",
              2 * h * ub / nu, utau * h / nu, utau_wall * h / nu, (t_end - t_stat) * utau / h, cf,
              cf_err, kBatches, cf_dns, 100 * (cf / cf_dns - 1), 100 * cf_err / cf_dns);

  // Profiles of the lower half in wall units of the driving force's u_tau.
  const DnsTable dns = read_dns(dns_file);
  const auto& g = sim.flow().grid();
  using S = cases::ChannelStatistics;
  double worst_u = 0, worst_yp = 0;
  double peak[3] = {0, 0, 0};
  for (int j = 0; j < g.ny / 2; ++j) {
    const double yp = g.yc(j) * utau / nu;
    const double up = st.mean(S::U, j) / utau;
    const double ref = dns.at("U_plus", yp);
    if (yp >= 5 && std::isfinite(ref) && std::abs(up / ref - 1) > worst_u) {
      worst_u = std::abs(up / ref - 1);
      worst_yp = yp;
    }
    const int sq[3] = {S::UU, S::VV, S::WW}, m[3] = {S::U, S::V, S::W};
    for (int c = 0; c < 3; ++c) {
      const double var = st.mean(sq[c], j) - st.mean(m[c], j) * st.mean(m[c], j);
      peak[c] = std::max(peak[c], std::sqrt(std::max(0.0, var)) / utau);
    }
    std::printf("y+ %7.2f  U+ %6.2f  DNS %6.2f\n", yp, up, ref);
  }
  std::printf("U+ largest deviation for y+ >= 5: %.1f %% at y+ %.1f\n", 100 * worst_u, worst_yp);
  const char* names[3] = {"urms_plus", "vrms_plus", "wrms_plus"};
  for (int c = 0; c < 3; ++c)
    std::printf("%s peak %.3f  DNS %.3f (%+.1f %%)\n", names[c], peak[c], dns.max(names[c]),
                100 * (peak[c] / dns.max(names[c]) - 1));

  EXPECT_NEAR(cf, cf_dns, 0.03 * cf_dns) << "C_f vs the DNS (target 3 %)";
  EXPECT_LT(worst_u, 0.03) << "U+ vs the DNS for y+ >= 5 (target 3 %), worst at y+ " << worst_yp;
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(peak[c], dns.max(names[c]), 0.10 * dns.max(names[c]))
        << names[c] << " peak vs the DNS (target 10 %)";
  EXPECT_NEAR(utau_wall, utau, 0.05 * utau) << "momentum balance";
}

}  // namespace

// Re_tau 178 (Re_b 5,600): MKM C_f = 0.0081359 (validation/data/channel_dns_scalars.csv).
TEST(ChannelValidation, ReTau180) {
  run_and_compare(overrides_from("CHANNEL180_OVERRIDES", {}), "mkm1999_retau180_profiles.csv",
                  0.0081359, "channel180_profiles.csv");
}

// Re_tau 392 (Re_b 13,760: U_b = 0.688 m/s with h = 10 mm, nu = 1e-6): MKM C_f = 0.0064973. Box
// 4h x 2h x 2h (1570 x 785 wall units, twice the minimal channel), 56 x 80 x 36 cells: dx+ 28,
// dz+ 22 as on the paper's mesh, first cell 0.56 wall units high; 5 s (20 h/u_tau) of spin-up,
// then 7 s (27 h/u_tau) of averaging.
TEST(ChannelValidation, ReTau392) {
  run_and_compare(overrides_from("CHANNEL392_OVERRIDES",
                                 {"grid.nx=56", "grid.ny=80", "grid.nz=36", "grid.lx=0.04",
                                  "grid.lz=0.02", "fluid.u_bulk=0.688", "run.t_end=12",
                                  "statistics.start=5"}),
                  "mkm1999_retau395_profiles.csv", 0.0064973, "channel392_profiles.csv");
}
