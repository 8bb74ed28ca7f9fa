#include "analysis/bed_modes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/csv_table.hpp"
#include "config/config.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

namespace fs = std::filesystem;

std::vector<cplx> bed_modes(const std::vector<real>& x, const std::vector<real>& eta, real length) {
  auto h = fourier_modes(eta);
  // fourier_modes counts x from the first centre: shift the phase to x = 0, and double the
  // coefficient so that |h_k| is the amplitude of the real wave (its conjugate holds the rest).
  for (std::size_t k = 0; k < h.size(); ++k)
    h[k] *= std::polar(real{2}, -2 * pi * static_cast<real>(k) * x.front() / length);
  return h;
}

LineFit fit_line(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  if (n < 3 || y.size() != n) throw InputError("a line fit needs three samples or more");
  double tm = 0, ym = 0;
  for (std::size_t i = 0; i < n; ++i) tm += t[i], ym += y[i];
  tm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (t[i] - tm) * (t[i] - tm);
    sty += (t[i] - tm) * (y[i] - ym);
  }
  if (!(stt > 0)) throw InputError("a line fit needs samples at two times or more");
  LineFit f;
  f.slope = sty / stt;
  f.intercept = ym - f.slope * tm;
  std::vector<double> r(n);
  double ssr = 0;
  for (std::size_t i = 0; i < n; ++i) r[i] = y[i] - f.at(t[i]), ssr += r[i] * r[i];
  double c1 = 0;
  for (std::size_t i = 1; i < n; ++i) c1 += r[i] * r[i - 1];
  const double rho = ssr > 0 ? std::clamp(c1 / ssr, 0.0, 0.99) : 0.0;
  f.slope_se = std::sqrt(ssr / static_cast<double>(n - 2) / stt) * std::sqrt((1 + rho) / (1 - rho));
  return f;
}

ModeFit fit_mode(int k, real length, std::vector<double> t, std::vector<cplx> h, real floor) {
  if (floor > 0 && !h.empty() && std::abs(h[0]) >= floor) {
    std::size_t n = 0;
    while (n < h.size() && std::abs(h[n]) >= floor) ++n;
    n = std::max<std::size_t>(n, 3);  // a fit needs three samples
    t.resize(std::min(n, t.size()));
    h.resize(t.size());
  }
  std::vector<double> ln(h.size()), phase(h.size());
  double turn = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    ln[i] = std::log(std::max(std::abs(h[i]), real{1e-300}));
    const double p = std::arg(h[i]);
    if (i > 0) {  // unwrap: the step from the previous sample within (-pi, pi]
      const double prev = phase[i - 1] - turn;
      turn += 2 * pi * std::round((prev - p) / (2 * pi));
    }
    phase[i] = p + turn;
  }
  const LineFit g = fit_line(t, ln), c = fit_line(t, phase);
  const real kappa = 2 * pi * static_cast<real>(k) / length;
  ModeFit m;
  m.mode = k;
  m.wavelength = length / static_cast<real>(k);
  m.fit_end = t.back();
  m.amplitude_start = std::exp(g.at(t.front()));
  m.amplitude_end = std::exp(g.at(t.back()));
  m.growth_rate = g.slope;
  m.growth_rate_se = g.slope_se;
  m.celerity = -c.slope / kappa;
  m.celerity_se = c.slope_se / kappa;
  return m;
}

namespace {

/// A given value, else [section] key of the run's config (read once, when a value is missing).
real from_config(const std::optional<real>& given, std::optional<Config>& cfg, const fs::path& file,
                 const char* section, const char* key, const char* flag) {
  if (given) return *given;
  if (!fs::exists(file))
    throw InputError(fmt::format("{} does not exist: pass {} (or provide the run's config)",
                                 file.string(), flag));
  if (!cfg) cfg.emplace(Config::from_file(file));
  Section s = cfg->section(section);
  if (!s.has(key))
    throw InputError(fmt::format("{}: no [{}] {}; pass {}", file.string(), section, key, flag));
  return s.require_real(key, positive());
}

}  // namespace

ModeAnalysis analyze_modes(const ModeOptions& o) {
  const fs::path& run = o.run_dir;
  if (!fs::is_directory(run))
    throw InputError(fmt::format("{} is not a run directory", run.string()));
  const fs::path file = run / "config.toml";
  std::optional<Config> cfg;
  ModeAnalysis a;
  a.d_p = from_config(o.d_p, cfg, file, "bed.mobile", "diameter", "--dp");
  a.u_bulk = from_config(o.u_bulk, cfg, file, "fluid", "u_bulk", "--u-bulk");
  a.h_b = from_config(o.h_b, cfg, file, "coupling", "flow_depth", "--hb");
  const BedSurfaceSeries bed = read_bed_surface(run / "bed_surface.csv");
  a.length = bed.length();
  // The release: the last stage's start (RUN/stages.csv), or the first row without stages.
  a.t_release = bed.time.front();
  if (fs::exists(run / "stages.csv")) {
    const auto st = read_csv(run / "stages.csv").values("time");
    if (!st.empty()) a.t_release = std::max(a.t_release, st.back());
  }
  const double t_last = bed.time.back() - a.t_release;
  a.t0 = o.window ? o.window->first : 0.0;
  a.t1 = o.window ? o.window->second : t_last;
  if (a.t0 < 0 || a.t0 >= t_last)
    throw InputError(fmt::format("--window {:.4g}:{:.4g}: the start must lie in [0, {:.4g}) s "
                                 "after the release (at t = {:.6g} s; the bed table ends at "
                                 "t = {:.6g} s)", a.t0, a.t1, t_last, a.t_release, bed.time.back()));
  std::vector<double> t;
  std::vector<std::vector<cplx>> h;  // h[row][k]
  std::vector<std::vector<double>> amp_rows;
  for (std::size_t r = 0; r < bed.time.size(); ++r) {
    const double ts = bed.time[r] - a.t_release;
    if (ts < -1e-9) continue;
    auto hk = bed_modes(bed.x, bed.eta[r], a.length);
    std::vector<double> row{ts};
    for (std::size_t k = 1; k + 1 < hk.size(); ++k) row.push_back(std::abs(hk[k]) / a.d_p);
    amp_rows.push_back(std::move(row));
    if (ts >= a.t0 - 1e-9 && ts <= a.t1 + 1e-9) {
      t.push_back(ts);
      h.push_back(std::move(hk));
    }
  }
  a.rows = t.size();
  if (a.rows < 3)
    throw InputError(fmt::format("{}: {} bed rows in the window {:.4g}:{:.4g} s after the "
                                 "release; a fit needs three or more",
                                 (run / "bed_surface.csv").string(), a.rows, a.t0, a.t1));
  const std::size_t n = bed.x.size();
  std::vector<std::string> names{"t_s"};
  const real floor = o.floor ? *o.floor * a.d_p : 0;
  for (std::size_t k = 1; k + 1 < n / 2 + 1; ++k) {
    std::vector<cplx> series(t.size());
    for (std::size_t r = 0; r < t.size(); ++r) series[r] = h[r][k];
    a.modes.push_back(fit_mode(static_cast<int>(k), a.length, t, series, floor));
    names.push_back(fmt::format("k{}", k));
  }
  const fs::path out = run / "analysis";
  fs::create_directories(out);
  const real dp = a.d_p, rate = a.h_b / a.u_bulk;
  std::vector<std::vector<double>> rows;
  for (const auto& m : a.modes)
    rows.push_back({static_cast<double>(m.mode), m.wavelength / dp, m.amplitude_start / dp,
                    m.amplitude_end / dp, m.growth_rate, m.growth_rate_se, m.celerity,
                    m.celerity_se, m.growth_rate * rate, m.growth_rate_se * rate,
                    m.celerity / a.u_bulk, m.celerity_se / a.u_bulk, a.t0, a.t1, m.fit_end});
  write_csv(out / "modes.csv",
            {"mode", "wavelength_dp", "amplitude_start_dp", "amplitude_end_dp", "growth_rate_per_s",
             "growth_rate_se_per_s", "celerity_m_s", "celerity_se_m_s", "growth_rate_hb_ub",
             "growth_rate_se_hb_ub", "celerity_ub", "celerity_se_ub", "window_start_s",
             "window_end_s", "fit_end_s"},
            rows);
  write_csv(out / "mode_amplitudes.csv", names, amp_rows);
  return a;
}

}  // namespace sandflow::analysis
