// `sandflow analyze ...`: analyses of a finished (or running) run directory.
//   analyze repose RUN_DIR   angle of repose of the heap in the last particle snapshot
#include <fmt/format.h>

#include <cmath>

#include "analysis/repose.hpp"
#include "analysis/snapshot_reader.hpp"
#include "analyze.hpp"
#include "command.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace sandflow::app {

CLI::App& analyze_command(CLI::App& root) {
  for (auto* sub : root.get_subcommands({}))
    if (sub->get_name() == "analyze") return *sub;
  auto* a = root.add_subcommand("analyze", "Analyses of a run directory (docs/avalanche.md)");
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
  const auto file = o.snapshot.empty() ? analysis::last_particle_snapshot(dir)
                                       : std::filesystem::path(o.snapshot);
  const auto snap = analysis::read_particle_snapshot(file);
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
    opts->defaults = c->count("--snapshot") + c->count("--bin") + c->count("--strip") +
                         c->count("--window") == 0;
    run_repose(*opts);
    exit_code = 0;
  });
}

RegisterCommand reg(add);

}  // namespace
}  // namespace sandflow::app
