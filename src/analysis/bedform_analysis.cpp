#include "analysis/bedform_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <regex>

#include "analysis/bed_surface.hpp"
#include "analysis/bedforms.hpp"
#include "analysis/csv_table.hpp"
#include "analysis/figure_tables.hpp"
#include "analysis/jumps.hpp"
#include "analysis/size_classes.hpp"
#include "analysis/loads.hpp"
#include "analysis/moving_frame.hpp"
#include "analysis/summary_table.hpp"
#include "config/config.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/field_snapshot.hpp"
#include "io/particle_snapshot.hpp"

namespace sandflow::analysis {

namespace fs = std::filesystem;

real bedform_transport(real migration, real height, real porosity) {
  return (1 - porosity) * migration * height / 2;
}

namespace {

struct RunParams {
  Sediment sed;
  real u_bulk = 0, top = 0, width = 0;
};

/// The physical inputs: each from the command line when given, else from RUN/config.toml.
RunParams read_params(const BedformOptions& o) {
  const fs::path file = o.run_dir / "config.toml";
  std::optional<Config> cfg;
  if (fs::exists(file)) cfg.emplace(Config::from_file(file));
  auto from_config = [&](const char* section, const char* key, const char* flag) -> Section {
    if (!cfg)
      throw InputError(fmt::format("{} does not exist: pass {} (or provide the run's config)",
                                   file.string(), flag));
    Section s = cfg->section(section);
    if (!s.has(key))
      throw InputError(fmt::format("{}: no [{}] {}; pass {}", file.string(), section, key, flag));
    return s;
  };
  auto scalar = [&](const std::optional<real>& over, const char* section, const char* key,
                    const char* flag) -> real {
    if (over) return *over;
    return from_config(section, key, flag).require_real(key, positive());
  };
  RunParams p;
  p.sed.d = scalar(o.d_p, "bed.mobile", "diameter", "--dp");
  p.sed.rho_s = scalar(o.rho_s, "material", "density", "--rho-s");
  p.sed.rho_f = scalar(o.rho_f, "fluid", "rho", "--rho-f");
  p.sed.nu = scalar(o.nu, "fluid", "nu", "--nu");
  p.u_bulk = scalar(o.u_bulk, "fluid", "u_bulk", "--u-bulk");
  if (!(p.sed.rho_s > p.sed.rho_f))
    throw InputError(fmt::format("grain density {} kg/m^3 must exceed the fluid's {} kg/m^3",
                                 p.sed.rho_s, p.sed.rho_f));
  if (o.top && o.width) {
    p.top = *o.top;
    p.width = *o.width;
  } else {
    auto s = from_config("domain", "hi", "--top and --width");
    const auto hi = s.require_vec3("hi");
    const auto lo = s.has("lo") ? s.require_vec3("lo") : std::array<double, 3>{0, 0, 0};
    p.top = o.top ? *o.top : hi[1];
    p.width = o.width ? *o.width : hi[2] - lo[2];
  }
  return p;
}

struct RowRange {
  std::size_t first = 0, last = 0;
};

/// Rows of `t` [s] with t* = t U_b / H_b inside [lo, hi].
RowRange rows_in(const std::vector<double>& t, real scale, real lo, real hi) {
  RowRange r{t.size(), 0};
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] * scale >= lo && t[i] * scale <= hi) {
      r.first = std::min(r.first, i);
      r.last = i + 1;
    }
  if (r.last == 0) r.first = 0;
  return r;
}

/// Mean of -dp/dx [Pa/m] over the rows of diagnostics.csv with t* in [lo, hi].
real mean_drive(const CsvTable& d, real scale, real lo, real hi) {
  const auto t = d.values("time"), g = d.values("dpdx");
  real sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] * scale >= lo && t[i] * scale <= hi) {
      sum -= g[i];
      ++n;
    }
  if (n == 0)
    throw InputError(fmt::format("{}: no rows with t* in [{}, {}]", d.file.string(), lo, hi));
  return sum / static_cast<real>(n);
}

/// snapshots/NAME_NNNNNN.h5 (NAME: particles or fluid), in index order.
std::vector<fs::path> snapshot_files(const fs::path& run, const std::string& name) {
  std::vector<std::pair<long, fs::path>> found;
  const std::regex pattern(name + R"(_(\d+)\.h5)");
  const fs::path dir = run / "snapshots";
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      std::smatch m;
      const std::string file = e.path().filename().string();
      if (std::regex_match(file, m, pattern)) found.emplace_back(std::stol(m[1].str()), e.path());
    }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

}  // namespace

BedformSummary analyze_bedforms(const BedformOptions& o) {
  const fs::path& run = o.run_dir;
  if (!fs::is_directory(run))
    throw InputError(fmt::format("{} is not a run directory", run.string()));
  const RunParams prm = read_params(o);
  const real d = prm.sed.d;
  const auto bed = read_bed_surface(run / "bed_surface.csv");
  const real L = bed.length();

  BedformSummary s;
  s.sediment = prm.sed;
  s.u_bulk = prm.u_bulk;
  // H_b: from the initial bed surface (the first row's mean) to the top of the domain.
  real eta0 = 0;
  for (real e : bed.eta.front()) eta0 += e / static_cast<real>(bed.x.size());
  s.initial_bed = eta0;
  s.h_b = o.h_b ? *o.h_b : prm.top - eta0;
  if (!(s.h_b > 0))
    throw InputError(
        fmt::format("H_b = {} m: the domain top {} m is below the initial bed "
                    "surface {} m; pass --hb",
                    s.h_b, prm.top, eta0));
  const real tscale = prm.u_bulk / s.h_b;  // t* = t U_b / H_b

  // A coupled run's stages (RUN/stages.csv: time, stage, step): by default the bedforms are
  // measured after the release (the last stage) and u*' over the second half of the stage
  // before it (the frozen bed). Without the file: the whole record, u*' over its first tenth.
  std::optional<std::pair<real, real>> frozen;  // [t_lo, t_release] of the frozen-bed stage [s]
  real t_release = bed.time.front();
  if (fs::exists(run / "stages.csv")) {
    const auto st = read_csv(run / "stages.csv").values("time");
    if (!st.empty()) t_release = std::max(t_release, st.back());
    if (st.size() >= 2) frozen = {0.5 * (st[st.size() - 2] + st.back()), st.back()};
  }
  const real t_end = bed.time.back() * tscale;
  s.t_star_lo = o.window ? o.window->first : t_release * tscale;
  s.t_star_hi = o.window ? o.window->second : t_end;
  const RowRange rows = rows_in(bed.time, tscale, s.t_star_lo, s.t_star_hi);
  if (rows.last < rows.first + 2)
    throw InputError(
        fmt::format("{}: fewer than two rows with t* in [{}, {}] (the file spans "
                    "t* = {:.4g} to {:.4g})",
                    (run / "bed_surface.csv").string(), s.t_star_lo, s.t_star_hi,
                    bed.time.front() * tscale, t_end));
  const auto geo = bedform_geometry(bed, rows.first, rows.last);
  s.wavelength = geo.wavelength;
  s.height = geo.height;
  s.migration = geo.migration_velocity;
  s.waves = geo.waves;
  s.q_bf = bedform_transport(s.migration, s.height);

  // Shear velocities from the driving gradient: tau = -dp/dx H_b (the force on the fluid
  // column above the bed per unit bed area); u*' from the skin window unless given.
  {
    const auto diag = read_csv(run / "diagnostics.csv");
    const auto t = diag.values("time");
    (void)diag.column("dpdx");  // fail here, naming the file, when the column is missing
    if (t.empty()) throw InputError(fmt::format("{}: no rows", diag.file.string()));
    const real t0 = t.front() * tscale, t1 = t.back() * tscale;
    s.skin_t_star_lo = o.skin_window ? o.skin_window->first
                                     : (frozen ? frozen->first * tscale : t0);
    s.skin_t_star_hi = o.skin_window ? o.skin_window->second
                                     : (frozen ? frozen->second * tscale : t0 + 0.1 * (t1 - t0));
    const real skin =
        o.u_star_skin
            ? *o.u_star_skin
            : shear_velocity(mean_drive(diag, tscale, s.skin_t_star_lo, s.skin_t_star_hi) * s.h_b,
                             prm.sed.rho_f);
    const real total =
        shear_velocity(mean_drive(diag, tscale, s.t_star_lo, s.t_star_hi) * s.h_b, prm.sed.rho_f);
    s.shear = decompose_shear(total, skin);
  }
  s.re_p = prm.sed.Re_p();
  s.d_star = prm.sed.D_star();
  s.theta_cr = shields_critical(s.re_p);
  s.theta = shields(prm.sed, s.shear.skin);
  s.w_s = o.w_s ? *o.w_s : settling_velocity(prm.sed);
  s.ws_over_u = s.w_s / s.shear.skin;
  s.stage = transport_stage(prm.sed, s.shear.skin);
  s.reference_level = reference_level(s.height, o.roughness * prm.sed.d, s.h_b);
  s.eps_cr = critical_concentration(prm.sed, s.shear.skin, s.reference_level);
  s.e_van_rijn = entrainment_van_rijn(prm.sed, s.shear.skin);
  s.e_smith_mclean = entrainment_smith_mclean(prm.sed, s.shear.skin, s.w_s);
  s.e_garcia_parker = entrainment_garcia_parker(prm.sed, s.shear.skin, s.w_s);

  const fs::path out = run / "analysis";
  fs::create_directories(out);

  // Grain statistics: from the snapshots in the window, else from the run's accumulators.
  FrameBins bins;
  bins.length = L;
  bins.width = prm.width;
  bins.nx = static_cast<int>(bed.x.size());
  for (real y = 0; y < prm.top + 1e-9 * d; y += o.dy_bin * d) bins.y_edges.push_back(y);
  if (bins.y_edges.back() < prm.top) bins.y_edges.push_back(prm.top);
  bins.velocity = s.migration;
  bins.t0 = geo.t0;
  MovingFrameAverage frame(bins);
  JumpStatistics jumps({s.migration, L, o.jump_bin * d, o.jump_bins});
  std::vector<std::vector<double>> traj_rows;
  struct Tracked {
    int set;
    real x, u;  // at the previous sample
  };
  std::map<std::int64_t, Tracked> tracked;
  std::map<std::int64_t, real> unwrapped;
  SizeClassTransport sizes(L, prm.width);
  double last_time = 0;
  long used = 0;
  for (const auto& file : snapshot_files(run, "particles")) {
    const auto snap = io::read_particle_snapshot(file);
    const real ts = static_cast<real>(snap.time) * tscale;
    if (ts < s.t_star_lo || ts > s.t_star_hi) continue;
    const auto& p = snap.particles;
    if (used == 0) {
      std::size_t near = rows.first;
      for (std::size_t r = rows.first; r < rows.last; ++r)
        if (std::abs(bed.time[r] - snap.time) < std::abs(bed.time[near] - snap.time)) near = r;
      const auto sel = select_tracked(p, bed.eta[near], L, d, o.trajectories);
      for (auto id : sel.fast) tracked[id] = {0, 0, 0};
      for (auto id : sel.surface) tracked[id] = {1, 0, 0};
    }
    frame.add(snap.time, p);
    jumps.add(snap.time, p);
    sizes.add(p);
    const real dt = used > 0 ? static_cast<real>(snap.time - last_time) : 0;
    for (std::size_t g = 0; g < p.size(); ++g) {
      const auto it = tracked.find(p.id[g]);
      if (it == tracked.end()) continue;
      auto [u, fresh] = unwrapped.try_emplace(p.id[g], p.x[g]);
      Tracked& tr = it->second;
      if (!fresh) u->second += periodic_step(p.x[g] - tr.x, 0.5 * (tr.u + p.vx[g]) * dt, L);
      tr.x = p.x[g];
      tr.u = p.vx[g];
      traj_rows.push_back({static_cast<double>(tr.set), static_cast<double>(p.id[g]), ts,
                           u->second / d, p.y[g] / d, p.vx[g]});
    }
    last_time = snap.time;
    ++used;
  }
  for (const auto& file : snapshot_files(run, "fluid")) {
    const auto snap = io::read_fluid_snapshot(file);
    const real ts = static_cast<real>(snap.time) * tscale;
    if (ts >= s.t_star_lo && ts <= s.t_star_hi)
      frame.add_fluid_centres(snap.time, snap.xc, snap.yc, snap.nz, snap.velocity);
  }
  FrameFields fields;
  if (used > 0) {
    fields = frame.fields();
    s.grain_source = "snapshots";
    jumps.write(out);
    s.jumps = jumps.jumps();
    s.mean_jump = jumps.mean_length();
    if (sizes.graded()) sizes.write(out, prm.sed.d * prm.sed.sqrt_gRd());
  } else {
    const fs::path acc = out / accumulated_folder;
    if (!fs::exists(acc / "moving_frame.csv"))
      throw InputError(fmt::format(
          "no particle snapshot with t* in [{}, {}] in {} and no accumulated averages {}",
          s.t_star_lo, s.t_star_hi, (run / "snapshots").string(),
          (acc / "moving_frame.csv").string()));
    fields = read_frame_fields(acc);
    s.grain_source = "accumulated";
    const auto h = read_jump_histogram(acc);
    write_jump_histogram(out, h);
    s.jumps = h.jumps;
    s.mean_jump = h.mean;
  }
  s.grain_samples = fields.samples;

  const auto lp = load_profiles(fields, s.eps_cr, o.levels);
  const auto ls = summarise(lp);
  s.q_t = ls.q_t;
  s.q_b = ls.q_b;
  s.q_s = ls.q_s;
  s.alpha_s = ls.alpha_s;
  s.delta_b = ls.delta_b;
  s.delta_s = ls.delta_s;
  s.levels = o.levels;
  s.q_e = ls.q_e;
  s.q_d = ls.q_d;

  write_figure_tables(out, s, bed, geo, fields, lp, traj_rows);
  write_summary_tables(out, s);
  return s;
}

}  // namespace sandflow::analysis
