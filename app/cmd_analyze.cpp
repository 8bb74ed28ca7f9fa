// `sandflow analyze ...`: analyses of a finished (or running) run directory.
//   analyze repose RUN_DIR     angle of repose of the heap in the last particle snapshot
//   analyze bedforms RUN_DIR   bedforms, grain statistics and transport (docs/analysis.md)
//   analyze modes RUN_DIR      each bed mode's growth rate and celerity (docs/analysis.md)
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "analysis/bedform_analysis.hpp"
#include "analysis/repose.hpp"
#include "analyze.hpp"
#include "command.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/particle_snapshot.hpp"

namespace sandflow::app {

CLI::App& analyze_command(CLI::App& root) {
  for (auto* sub : root.get_subcommands({}))
    if (sub->get_name() == "analyze") return *sub;
  auto* a = root.add_subcommand(
      "analyze", "Analyses of a run directory (docs/avalanche.md, docs/analysis.md)");
  a->require_subcommand(1);
  return *a;
}

namespace {

struct ReposeOptions {
  std::string run_dir, snapshot, json;
  analysis::ReposeParams prm;
  real rest_speed = 1e-3;
  bool defaults = true;  // last snapshot, default fit: the result RUN_DIR/repose.json holds
};

// "12.34 deg at x = 0.0123 m", or "none" for a flank the heap does not have: below 2 deg, the
// fits see the flat bed beside the heap (its grain-scale roughness fits to under a degree over
// the default window), not a slope grains stand at.
std::string flank(real deg, real x) {
  if (deg < 2) return fmt::format("none (at most {:.2f} deg)", deg);
  return fmt::format("{:.2f} deg at x = {:.4g} m", deg, x);
}

void run_repose(const ReposeOptions& o) {
  const std::filesystem::path dir(o.run_dir);
  if (!std::filesystem::is_directory(dir))
    throw InputError(fmt::format("{} is not a run directory", o.run_dir));
  const auto file = o.snapshot.empty() ? io::last_particle_snapshot(dir)
                                       : std::filesystem::path(o.snapshot);
  const auto snap = io::read_particle_snapshot(file);
  const auto r = analysis::repose_angle(snap.particles, o.prm);
  real max_speed = 0;
  const auto& p = snap.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed(i))
      max_speed = std::max(max_speed, std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] +
                                                p.vz[i] * p.vz[i]));
  fmt::print("repose angle {:.2f} deg (steepest; rising flank {}, falling flank {})\n",
             r.steepest_deg, flank(r.rising_deg, r.rising_x), flank(r.falling_deg, r.falling_x));
  fmt::print("snapshot {} at t = {:.4g} s, max |u| of mobile grains {:.3g} m/s\n",
             file.string(), snap.time, max_speed);
  // The angle of repose is that of a heap at rest (the paper's appendix).
  const bool settled = max_speed <= o.rest_speed;
  if (!settled)
    fmt::print(stderr,
               "warning: grains still move (max |u| {:.3g} m/s > --rest-speed {:.3g} m/s): this "
               "is the slope of a moving pile, not an angle of repose; run the case longer\n",
               max_speed, o.rest_speed);
  std::string prof_x, prof_h;
  for (std::size_t k = 0; k < r.profile.x.size(); ++k) {
    prof_x += fmt::format("{}{:.6g}", k ? ", " : "", r.profile.x[k]);
    prof_h += fmt::format("{}{:.6g}", k ? ", " : "", r.profile.h[k]);
  }
  const std::string json = fmt::format(
      "{{\n  \"snapshot\": \"{}\",\n  \"time\": {:.9g},\n  \"max_speed\": {:.6g},\n"
      "  \"settled\": {},\n"
      "  \"repose_angle_deg\": {:.4f},\n  \"rising_deg\": {:.4f},\n  \"falling_deg\": {:.4f},\n"
      "  \"rising_fit\": {{\"x_centre\": {:.6g}, \"slope\": {:.6g}, \"intercept\": {:.6g}}},\n"
      "  \"falling_fit\": {{\"x_centre\": {:.6g}, \"slope\": {:.6g}, \"intercept\": {:.6g}}},\n"
      "  \"diameter\": {:.6g},\n  \"bin_width_d\": {},\n  \"lateral_width_d\": {},\n"
      "  \"window_d\": {},\n  \"profile_x\": [{}],\n  \"profile_h\": [{}]\n}}\n",
      file.filename().string(), snap.time, max_speed, settled, r.steepest_deg, r.rising_deg,
      r.falling_deg, r.rising_x, r.rising_slope, r.rising_intercept, r.falling_x,
      r.falling_slope, r.falling_intercept, r.diameter, o.prm.bin_width, o.prm.lateral_width,
      o.prm.window, prof_x, prof_h);
  // RUN_DIR/repose.json is the run's result (plots read it): other snapshots or fit options
  // write only where --json says.
  if (!o.json.empty() || o.defaults) {
    const std::filesystem::path out =
        o.json.empty() ? dir / "repose.json" : std::filesystem::path(o.json);
    write_file_atomic(out, json);
    fmt::print("wrote {}\n", out.string());
  } else {
    fmt::print("{} left as it was (another snapshot or fit than the default; --json FILE "
               "writes this result)\n",
               (dir / "repose.json").string());
  }
}

void add(CLI::App& root, int& exit_code) {
  auto& parent = analyze_command(root);
  auto opts = std::make_shared<ReposeOptions>();
  auto* c = parent.add_subcommand(
      "repose", "Angle of repose: steepest slope of the laterally averaged heap profile in the "
                "last particle snapshot; prints it and writes RUN_DIR/repose.json (warns when "
                "grains still move)");
  c->add_option("run_dir", opts->run_dir, "run directory")->required();
  c->add_option("--snapshot", opts->snapshot, "a particle snapshot file instead of the last one");
  c->add_option("--bin", opts->prm.bin_width, "bin width in x, grain diameters")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--strip", opts->prm.lateral_width, "lateral strip width, grain diameters")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--window", opts->prm.window, "line-fit window, grain diameters")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--rest-speed", opts->rest_speed,
                "warn when a mobile grain moves faster than this [m/s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--json", opts->json,
                "write the result here (default: RUN_DIR/repose.json, for the last snapshot and "
                "the default fit only)");
  c->callback([opts, c, &exit_code] {
    require_one_rank("sandflow analyze");
    opts->defaults = c->count("--snapshot") + c->count("--bin") + c->count("--strip") +
                         c->count("--window") == 0;
    run_repose(*opts);
    exit_code = 0;
  });
}

RegisterCommand reg(add);

// --- analyze bedforms ---

struct BedformCli {
  analysis::BedformOptions o;
  std::string window, skin_window, plot_script;
  bool no_plots = false;
};

/// "a:b" -> (a, b) with a < b; InputError naming the option otherwise.
std::pair<real, real> parse_range(const std::string& s, const char* option,
                                  const char* form = "t*_start:t*_end") {
  const auto colon = s.find(':');
  char* end = nullptr;
  const std::string a = s.substr(0, colon);
  const std::string b = colon == std::string::npos ? "" : s.substr(colon + 1);
  const double lo = std::strtod(a.c_str(), &end);
  const bool ok_a = !a.empty() && *end == '\0';
  const double hi = std::strtod(b.c_str(), &end);
  const bool ok_b = !b.empty() && *end == '\0';
  if (!ok_a || !ok_b || !(lo < hi))
    throw InputError(fmt::format("{} {}: expected {} with start < end", option, s, form));
  return {lo, hi};
}

/// The plotting script `name`: --plot-script; else $SANDFLOW_SCRIPTS/name; else
/// share/sandflow/scripts beside the binary's bin/ (an installed sandflow, `cmake --install`);
/// else the scripts/ of the source tree it was built from (a build in place or in a folder of
/// its own). The first that exists; empty when none does.
std::filesystem::path plot_script(const std::string& given, const std::string& name) {
  if (!given.empty()) return given;
  std::vector<std::filesystem::path> where;
  if (const char* env = std::getenv("SANDFLOW_SCRIPTS")) where.push_back(std::filesystem::path(env) / name);
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) where.push_back(exe.parent_path().parent_path() / "share" / "sandflow" / "scripts" / name);
  where.push_back(std::filesystem::path(SANDFLOW_SOURCE_DIR) / "scripts" / name);
  for (const auto& p : where)
    if (std::filesystem::exists(p)) return p;
  return {};
}

/// Runs `script` on the analysis folder `out` (figures next to its tables), or says why not.
void run_plot_script(const std::filesystem::path& script, const std::filesystem::path& out) {
  std::fflush(stdout);  // before the script's own output
  const bool have_mpl =
      std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0;
  if (script.empty() || !std::filesystem::exists(script) || !have_mpl) {
    fmt::print("figures skipped: {}\n",
               !have_mpl ? "/usr/bin/python3 with matplotlib and numpy not found "
                           "(apt-get install python3-matplotlib python3-numpy)"
                         : "the plotting script not found (pass --plot-script, or set "
                           "SANDFLOW_SCRIPTS to the folder that holds it)");
    return;
  }
  fmt::print("figures by {}\n", script.string());
  std::fflush(stdout);
  const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}'", script.string(), out.string());
  if (std::system(cmd.c_str()) != 0)
    throw RunError(fmt::format("the plotting script failed: {}", cmd));
}

/// The options of an analysis with figures (--plot-script, --no-plots) and its callback: `run`
/// on one rank, then exit code 0.
template <class Cli>
void plots_and_callback(CLI::App* c, const std::shared_ptr<Cli>& cli, const char* script,
                        void (*run)(Cli&), int& exit_code) {
  c->add_option("--plot-script", cli->plot_script,
                fmt::format("the plotting script (default: $SANDFLOW_SCRIPTS/{}, else "
                            "share/sandflow/scripts of an installed sandflow, else scripts/ of "
                            "the source tree it was built from)", script));
  c->add_flag("--no-plots", cli->no_plots, "write the tables only");
  c->callback([cli, run, &exit_code] {
    require_one_rank("sandflow analyze");
    run(*cli);
    exit_code = 0;
  });
}

/// An optional positive number that overrides what the run's config gives.
void positive_option(CLI::App* c, const char* name, std::optional<real>& v, const char* what) {
  c->add_option_function<double>(name, [&v](const double& x) { v = x; }, what)
      ->check(CLI::PositiveNumber);
}

void run_bedforms(BedformCli& cli) {
  if (!cli.window.empty()) cli.o.window = parse_range(cli.window, "--window");
  if (!cli.skin_window.empty()) cli.o.skin_window = parse_range(cli.skin_window, "--skin-window");
  const auto s = analysis::analyze_bedforms(cli.o);
  const auto out = cli.o.run_dir / "analysis";
  const real d = s.sediment.d;
  fmt::print("bedforms for t* in [{:.4g}, {:.4g}]: L_d = {:.4g} d_p ({} waves), H_d = {:.3g} d_p, "
             "U_d = {:.3g} U_b\n",
             s.t_star_lo, s.t_star_hi, s.wavelength / d, s.waves, s.height / d,
             s.migration / s.u_bulk);
  fmt::print("u* = {:.3g}, u*' = {:.3g}, u*'' = {:.3g} m/s; theta = {:.3g}, theta/theta_cr = "
             "{:.3g}, w_s/u*' = {:.3g}, Re_p = {:.3g}\n",
             s.shear.total, s.shear.skin, s.shear.form, s.theta, s.theta / s.theta_cr,
             s.ws_over_u, s.re_p);
  const real qs = d * s.sediment.sqrt_gRd();
  fmt::print("q_t* = {:.3g}, q_b* = {:.3g}, q_s* = {:.3g}, alpha_s = {:.3g}, q_bf* = {:.3g}; "
             "grain statistics from {} ({} times, {} jumps)\n",
             s.q_t / qs, s.q_b / qs, s.q_s / qs, s.alpha_s, s.q_bf / qs, s.grain_source,
             s.grain_samples, s.jumps);
  fmt::print("wrote {}/summary.{{csv,json,md}} and the figure data\n", out.string());
  if (!cli.no_plots) run_plot_script(plot_script(cli.plot_script, "plot_bedforms.py"), out);
}

void add_bedforms(CLI::App& root, int& exit_code) {
  auto& parent = analyze_command(root);
  auto cli = std::make_shared<BedformCli>();
  auto& o = cli->o;
  auto* c = parent.add_subcommand(
      "bedforms", "Bedform geometry and migration, moving-frame averages, jumps, entrainment, "
                  "loads and transport conditions; writes RUN_DIR/analysis/ (docs/analysis.md)");
  c->add_option("run_dir", o.run_dir, "run directory")->required();
  c->add_option("--window", cli->window, "t*_start:t*_end of the analysis (default: all)");
  c->add_option("--skin-window", cli->skin_window,
                "t*_start:t*_end of the frozen-bed stage for u*' (default: the first 10 % of "
                "diagnostics.csv)");
  positive_option(c, "--dp", o.d_p, "grain diameter [m] (default: [bed.mobile] diameter)");
  positive_option(c, "--rho-s", o.rho_s, "grain density [kg/m^3] (default: [material] density)");
  positive_option(c, "--rho-f", o.rho_f, "fluid density [kg/m^3] (default: [fluid] rho)");
  positive_option(c, "--nu", o.nu, "kinematic viscosity [m^2/s] (default: [fluid] nu)");
  positive_option(c, "--u-bulk", o.u_bulk, "bulk velocity U_b [m/s] (default: [fluid] u_bulk)");
  positive_option(c, "--hb", o.h_b, "flow depth H_b [m] (default: domain top - initial bed surface)");
  positive_option(c, "--top", o.top, "top of the domain [m] (default: [domain] hi[1])");
  positive_option(c, "--width", o.width, "lateral extent L_z [m] (default: [domain] hi[2] - lo[2])");
  positive_option(c, "--ws", o.w_s, "settling velocity [m/s] (default: Dallavalle drag balance)");
  positive_option(c, "--u-star-skin", o.u_star_skin, "skin-friction shear velocity u*' [m/s]");
  c->add_option("--ks", o.roughness,
                "bed roughness k_s [d_p], the floor of van Rijn's reference level of eps_s,cr "
                "(0: eq. 11 as printed, a = H_d / 2)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--dy", o.dy_bin, "y bin of the moving-frame averages [d_p]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--jump-bin", o.jump_bin, "jump-length histogram bin [d_p]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--jump-bins", o.jump_bins, "jump-length histogram bins")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--levels", o.levels, "eps_s iso-surfaces of the entrainment and deposition rates")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  c->add_option("--track-speed", o.trajectories.speed,
                "streamwise speed of the tracked stoss-side grains [m/s]")
      ->capture_default_str();
  c->add_option("--track-fast", o.trajectories.fast_count, "stoss-side grains tracked")
      ->capture_default_str();
  c->add_option("--track-surface", o.trajectories.surface_count, "surface grains tracked")
      ->capture_default_str();
  plots_and_callback(c, cli, "plot_bedforms.py", run_bedforms, exit_code);
}

RegisterCommand reg_bedforms(add_bedforms);

// --- analyze modes ---

struct ModesCli {
  analysis::ModeOptions o;
  std::string window, plot_script;
  bool no_plots = false;
};

void run_modes(ModesCli& cli) {
  if (!cli.window.empty())
    cli.o.window = parse_range(cli.window, "--window", "T0:T1 [s after the release]");
  const auto a = analysis::analyze_modes(cli.o);
  fmt::print("modes of {} over t = {:.4g} to {:.4g} s after the release at {:.6g} s ({} bed rows); "
             "L_x = {:.4g} d_p, U_b/H_b = {:.4g} 1/s\n",
             (cli.o.run_dir / "bed_surface.csv").string(), a.t0, a.t1, a.t_release, a.rows,
             a.length / a.d_p, a.u_bulk / a.h_b);
  fmt::print("{:>5} {:>9} {:>9} {:>9} {:>8} {:>18} {:>18}\n", "k", "lambda/dp", "a0/dp", "a1/dp",
             "to [s]", "sigma [1/s]", "c [m/s]");
  for (const auto& m : a.modes) {
    if (m.mode > 12) break;  // the table on the console: the longest waves (all in modes.csv)
    fmt::print("{:>5} {:>9.4g} {:>9.3g} {:>9.3g} {:>8.3g} {:>9.3g} +- {:<6.2g} {:>9.3g} +- {:<6.2g}\n",
               m.mode, m.wavelength / a.d_p, m.amplitude_start / a.d_p, m.amplitude_end / a.d_p,
               m.fit_end, m.growth_rate, m.growth_rate_se, m.celerity, m.celerity_se);
  }
  const auto out = cli.o.run_dir / "analysis";
  fmt::print("wrote {}/modes.csv and {}/mode_amplitudes.csv\n", out.string(), out.string());
  if (!cli.no_plots) run_plot_script(plot_script(cli.plot_script, "plot_modes.py"), out);
}

void add_modes(CLI::App& root, int& exit_code) {
  auto& parent = analyze_command(root);
  auto cli = std::make_shared<ModesCli>();
  auto& o = cli->o;
  auto* c = parent.add_subcommand(
      "modes", "The bed's Fourier modes from RUN_DIR/bed_surface.csv: each mode's growth rate "
               "(a fit of ln|h_k|) and celerity (its phase's drift); writes "
               "RUN_DIR/analysis/modes.csv and a figure (docs/analysis.md)");
  c->add_option("run_dir", o.run_dir, "run directory")->required();
  c->add_option("--window", cli->window,
                "T0:T1, seconds after the release, of the fit (default: the whole release)");
  positive_option(c, "--dp", o.d_p, "grain diameter [m] (default: [bed.mobile] diameter)");
  positive_option(c, "--u-bulk", o.u_bulk, "bulk velocity U_b [m/s] (default: [fluid] u_bulk)");
  positive_option(c, "--hb", o.h_b, "flow depth H_b [m] (default: [coupling] flow_depth)");
  positive_option(c, "--floor", o.floor,
                  "noise floor [d_p]: a mode seeded above it is fitted until it first falls below");
  plots_and_callback(c, cli, "plot_modes.py", run_modes, exit_code);
}

RegisterCommand reg_modes(add_modes);

}  // namespace
}  // namespace sandflow::app
