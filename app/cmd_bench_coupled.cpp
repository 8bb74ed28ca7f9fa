// `sandflow bench coupled`: the cost of the coupled LES-DEM step on the paper's Case 1, shrunk
// in x and z by --scale (grains and cells both scale with scale^2, so the per-grain and
// per-cell rates carry over to the full case), from a settled bed it caches. Prints one JSON
// line: the step's parts (DEM, fluid, coupling, a snapshot's I/O), the same grains stepped by
// the DEM alone and the same fluid stepped alone in the same run, and the projected wall time of
// Case 1 to t* = 800 on this machine. Under mpirun on P > 1 ranks the steps are first timed on
// rank 0 alone (the others sleep), then decomposed over the P ranks, and the line adds the
// strong-scaling efficiency t_1 / (P t_P) and the communication share. With --from RUN the
// steps are those of a real run from its newest checkpoint (its config.toml, its bed in motion)
// instead of a bed just released at rest, and the Case 1 projection is left out.
#include <fmt/format.h>
#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cases/coupled.hpp"
#include "command.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "io/particle_snapshot.hpp"
#include "io/run_dir.hpp"

namespace sandflow::app {

namespace {

struct BenchCoupledOptions {
  std::string case_file = "cases/paper/case1.toml";
  double scale = 0.25;
  long steps = 4;
  int threads = 0;
  std::string cache = "runs/bench_coupled_cache";
  std::string from;  // a run directory: time its steps from its newest checkpoint
  double skin = 0;   // with --from: the DEM's list skin relative to d_max (0: the run's)
  std::vector<std::string> sets;  // KEY=VALUE over the case's (or the run's) config
  int warmup = 2;                 // untimed fluid steps first
};

std::vector<std::string> scaled(const BenchCoupledOptions& o, Config& full) {
  Section d = full.section("domain");
  const auto hi = d.require_vec3("hi");
  Section g = full.section("grid");
  const long nx = g.require_integer("nx"), nz = g.require_integer("nz");
  const long sx = std::max(1L, std::lround(static_cast<double>(nx) * o.scale));
  const long sz = std::max(1L, std::lround(static_cast<double>(nz) * o.scale));
  // The box follows the rounded cell counts, so the cells keep the case's size.
  return {fmt::format("domain.hi=[{},{},{}]", hi[0] * static_cast<double>(sx) / static_cast<double>(nx), hi[1],
                      hi[2] * static_cast<double>(sz) / static_cast<double>(nz)),
          fmt::format("grid.nx={}", sx), fmt::format("grid.nz={}", sz)};
}

// The --set values of the scaled case on its settled bed: settled once by the root (collisions
// only, as the case's first stage) and cached.
std::vector<std::string> settled_bed(const BenchCoupledOptions& o, const Comm& world) {
  Config full = Config::from_file(o.case_file);
  std::vector<std::string> sets = scaled(o, full);
  const auto bed = std::filesystem::path(o.cache) /
                   fmt::format("settled_{}_scale{:.4g}.h5",
                               std::filesystem::path(o.case_file).stem().string(), o.scale);
  if (!std::filesystem::exists(bed) && world.is_root()) {
    log::info("bench coupled: settling the bed once into {} (cached for later runs)", bed.string());
    Config cfg = Config::from_file(o.case_file, sets);
    cases::CoupledSimulation sim(cfg, Comm::self());
    sim.prepare();
    sim.begin_stage(0);
    const double t_max = sim.stages()[0].max_duration;
    long n = 0;
    while (!sim.stage_done(0) && sim.time() < t_max) {
      sim.advance();
      if (++n % 20000 == 0) log::info("  settling: t = {:.4g} s", sim.time());
    }
    std::filesystem::create_directories(bed.parent_path());
    io::write_particle_snapshot(bed.parent_path(), 0, sim.time(), sim.system().particles());
    std::filesystem::rename(bed.parent_path() / "particles_000000.h5", bed);
    for (const char* f : {"particles_000000.xmf", "particles.xmf"})
      std::filesystem::remove(bed.parent_path() / f);
  }
  world.sleeping_barrier();
  sets.push_back(fmt::format("bed.initial.from=\"{}\"", bed.string()));
  sets.push_back("coupling.frozen_duration=0");
  return sets;
}

// The simulation to time: the scaled case just released on its settled bed, or a run's state
// from its newest checkpoint (in whatever stage the run had reached).
std::unique_ptr<cases::CoupledSimulation> simulation(const BenchCoupledOptions& o,
                                                     const std::vector<std::string>& sets,
                                                     const Comm& comm) {
  if (o.from.empty()) {
    std::vector<std::string> all = sets;
    all.insert(all.end(), o.sets.begin(), o.sets.end());
    Config cfg = Config::from_file(o.case_file, all);
    auto sim = std::make_unique<cases::CoupledSimulation>(cfg, comm);
    sim->prepare();
    sim->begin_stage(0);  // the release: flow and grains together
    return sim;
  }
  const io::RunDir dir = io::RunDir::follow(o.from);
  if (!std::filesystem::exists(dir.config_file()))
    throw InputError(fmt::format("--from {}: no config.toml there (not a run directory)", o.from));
  Config cfg = Config::from_file(dir.config_file(), o.sets);
  if (cfg.section("case").string("type", "granular") != "coupled")
    throw InputError(fmt::format("--from {}: [case] type is not 'coupled'", o.from));
  const auto reader = dir.newest_checkpoint();
  if (!reader) throw InputError(fmt::format("--from {}: no complete checkpoint", o.from));
  auto sim = std::make_unique<cases::CoupledSimulation>(cfg, comm);
  sim->load(*reader);
  if (o.skin > 0) {  // the list of another skin, the springs carried over
    sim->system().set_skin(o.skin);
    sim->system().init();
  }
  log::info("bench coupled: {} from {} at t = {:.6g} s", o.from, reader->path().string(),
            sim->time());
  return sim;
}

void run_bench_coupled(const BenchCoupledOptions& o) {
  if (!(o.scale > 0 && o.scale <= 1)) throw InputError("--scale must be in (0, 1]");
  if (o.steps < 1) throw InputError("--steps must be >= 1");
  if (o.warmup < 0) throw InputError("--warmup must be >= 0");
  if (o.threads < 0) throw InputError("--threads must be >= 1");
  if (o.skin < 0 || (o.skin > 0 && o.from.empty()))
    throw InputError("--skin must be > 0 and goes with --from (got " + std::to_string(o.skin) + ")");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const Comm& world = Comm::world();
  const std::vector<std::string> sets = o.from.empty() ? settled_bed(o, world) : std::vector<std::string>{};
  struct Timing {
    double per_step, dem_s, fluid_s, coupling_s, averaging_s, smoothing_s, io_s, dem_alone, fluid_alone, comm_share;
    double grains, cells, rebuilds, sleeping, skipped;
    long substeps;
    double dt_f, u_bulk, lx, lz;
  };
  auto measure = [&](const Comm& comm) {
    const auto owned = simulation(o, sets, comm);
    cases::CoupledSimulation& sim = *owned;
    for (int n = 0; n < o.warmup; ++n) sim.advance();  // Euler start, pages touched (sleepers)
    comm.barrier();
    comm.reset_comm_seconds();
    const cases::StepTimes t0 = sim.coupler().times();
    const long r0 = sim.system().rebuilds();
    const double w0 = omp_get_wtime();
    for (long n = 0; n < o.steps; ++n) sim.advance();
    const double wall = comm.max(omp_get_wtime() - w0);
    const double share = comm.max(comm.comm_seconds() / wall);
    const cases::StepTimes t1 = sim.coupler().times();
    const double steps = static_cast<double>(o.steps);
    Timing t{};
    t.per_step = wall / steps;
    t.comm_share = share;
    t.dem_s = comm.max(t1.dem - t0.dem) / steps;
    t.fluid_s = comm.max(t1.fluid - t0.fluid) / steps;
    t.coupling_s = comm.max(t1.coupling - t0.coupling) / steps;
    t.averaging_s = comm.max(t1.averaging - t0.averaging) / steps;
    t.rebuilds = static_cast<double>(sim.system().rebuilds() - r0) / steps;
    t.smoothing_s = comm.max(t1.smoothing - t0.smoothing) / steps;
    {  // what sleeping ([dem] sleep) spared at the end of the timed steps
      const dem::Diagnostics d = sim.system().diagnostics();
      t.sleeping = d.mobile ? static_cast<double>(d.sleeping) / static_cast<double>(d.mobile) : 0;
      const double groups = comm.sum(static_cast<double>(sim.system().neighbours().groups()));
      t.skipped = groups > 0 ? comm.sum(static_cast<double>(sim.system().skipped_groups())) / groups : 0;
    }
    const double io0 = omp_get_wtime();
    sim.write_snapshot(std::filesystem::path(o.cache) / "snapshot", 0);
    t.io_s = comm.max(omp_get_wtime() - io0);
    comm.barrier();
    if (comm.is_root()) std::filesystem::remove_all(std::filesystem::path(o.cache) / "snapshot");
    // The same grains alone (fluid forces held), and the same fluid alone.
    dem::System& dem = sim.system();
    t.substeps = sim.spec().coupling.substeps;
    const double d0 = omp_get_wtime();
    dem.run(t.substeps * o.steps);
    t.dem_alone = comm.max(omp_get_wtime() - d0) / steps;
    const double f0 = omp_get_wtime();
    for (long n = 0; n < o.steps; ++n) sim.flow().step();
    t.fluid_alone = comm.max(omp_get_wtime() - f0) / steps;
    t.grains = static_cast<double>(dem.global_count());
    t.cells = static_cast<double>(sim.grid().global_cells());
    t.dt_f = sim.spec().fluid.flow.dt;
    t.u_bulk = sim.spec().coupling.u_bulk;
    t.lx = sim.grid().lx;
    t.lz = sim.grid().lz;
    return t;
  };
  std::string scaling;
  Timing t{};
  if (world.size() > 1) {
    const double one = time_on_root_alone([&] { return measure(Comm::self()).per_step; });
    t = measure(world);
    scaling = fmt::format(",\"ranks\":{},\"one_rank_seconds_per_fluid_step\":{:.6g},"
                          "\"strong_scaling_efficiency\":{:.3f},\"comm_share\":{:.3f}",
                          world.size(), one, one / (world.size() * t.per_step), t.comm_share);
  } else {
    t = measure(world);
  }
  // Case 1 in full: the frozen-bed stage (fluid and coupling, no DEM) and the release to
  // t* = 800, per fluid step, scaled by 1 / scale^2 (the settling stage is not counted).
  std::string projected = "null";
  if (o.from.empty()) {
    Config c1 = Config::from_file(o.case_file);
    const double t_end = c1.section("run").require_real("t_end");
    const double frozen = 20 * 0.156 / t.u_bulk;
    const double area = (t.lx * t.lz) / (0.156 * 0.040);
    projected = fmt::format(
        "{:.4g}", ((t_end / t.dt_f) * t.per_step + (frozen / t.dt_f) * (t.fluid_s + t.coupling_s)) /
                      area / 3600);
  }
  if (!world.is_root()) return;
  std::printf("{\"bench\":\"coupled\",\"case\":\"%s\",\"scale\":%.4g,\"grains\":%.0f,\"cells\":%.0f,"
              "\"threads\":%d,\"steps\":%ld,\"substeps\":%ld,\"seconds_per_fluid_step\":%.6g,"
              "\"dem_s\":%.6g,\"fluid_s\":%.6g,\"coupling_s\":%.6g,\"averaging_s\":%.6g,"
              "\"smoothing_s\":%.6g,\"io_s\":%.6g,"
              "\"coupling_share\":%.4g,\"list_builds_per_fluid_step\":%.4g,\"dem_alone_s\":%.6g,\"dem_coupled_vs_alone\":%.4g,"
              "\"fluid_alone_s\":%.6g,\"sleeping_share\":%.4g,\"skipped_groups_share\":%.4g,"
              "\"projected_case1_hours\":%s%s}\n",
              (o.from.empty() ? o.case_file : o.from).c_str(), o.from.empty() ? o.scale : 1.0, t.grains, t.cells, omp_get_max_threads(), o.steps,
              t.substeps, t.per_step, t.dem_s, t.fluid_s, t.coupling_s, t.averaging_s, t.smoothing_s, t.io_s,
              t.coupling_s / t.per_step, t.rebuilds, t.dem_alone, t.dem_s / t.dem_alone, t.fluid_alone,
              t.sleeping, t.skipped, projected.c_str(), scaling.c_str());
}

void add(CLI::App& root, int& exit_code) {
  auto opts = std::make_shared<BenchCoupledOptions>();
  auto* c = bench_command(root).add_subcommand(
      "coupled", "Coupled LES-DEM step on the paper's Case 1, shrunk by --scale (one JSON line)");
  c->add_option("--case", opts->case_file, "case file")->default_val(opts->case_file);
  c->add_option("--scale", opts->scale, "x and z lengths relative to the case")->default_val(opts->scale);
  c->add_option("--steps", opts->steps, "timed fluid steps")->default_val(opts->steps);
  c->add_option("--threads", opts->threads, "OpenMP threads (default: OpenMP's choice)");
  c->add_option("--cache", opts->cache, "folder of the cached settled bed")->default_val(opts->cache);
  c->add_option("--from", opts->from,
                "run directory: time its steps from its newest checkpoint (a bed in motion); "
                "--case and --scale are then not used");
  c->add_option("--skin", opts->skin,
                "with --from: the DEM list's skin relative to the largest diameter instead of the run's");
  c->add_option("--set", opts->sets,
                "KEY=VALUE over the config (repeatable), e.g. dem.sleep=true");
  c->add_option("--warmup", opts->warmup, "untimed fluid steps before the timed ones")
      ->default_val(opts->warmup);
  c->callback([opts, &exit_code] {
    run_bench_coupled(*opts);
    exit_code = 0;
  });
}

RegisterCommand reg(add);

}  // namespace

}  // namespace sandflow::app
