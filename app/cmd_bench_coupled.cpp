// `sandflow bench coupled`: the cost of the coupled LES-DEM step on the paper's Case 1, shrunk
// in x and z by --scale (grains and cells both scale with scale^2, so the per-grain and
// per-cell rates carry over to the full case), from a settled bed it caches. Prints one JSON
// line: the step's parts (DEM, fluid, coupling, a snapshot's I/O), the same grains stepped by
// the DEM alone and the same fluid stepped alone in the same run, and the projected wall time of
// Case 1 to t* = 800 on this machine. Under mpirun on P > 1 ranks the steps are first timed on
// rank 0 alone (the others sleep), then decomposed over the P ranks, and the line adds the
// strong-scaling efficiency t_1 / (P t_P) and the communication share.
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

namespace sandflow::app {

namespace {

struct BenchCoupledOptions {
  std::string case_file = "cases/paper/case1.toml";
  double scale = 0.25;
  long steps = 4;
  int threads = 0;
  std::string cache = "runs/bench_coupled_cache";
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

void run_bench_coupled(const BenchCoupledOptions& o) {
  if (!(o.scale > 0 && o.scale <= 1)) throw InputError("--scale must be in (0, 1]");
  if (o.steps < 1) throw InputError("--steps must be >= 1");
  if (o.threads < 0) throw InputError("--threads must be >= 1");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  Config full = Config::from_file(o.case_file);
  std::vector<std::string> sets = scaled(o, full);
  const auto bed = std::filesystem::path(o.cache) /
                   fmt::format("settled_{}_scale{:.4g}.h5",
                               std::filesystem::path(o.case_file).stem().string(), o.scale);
  const Comm& world = Comm::world();
  if (!std::filesystem::exists(bed) && world.is_root()) {
    // Settle once (collisions only, as the case's first stage), then cache the grains.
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
  struct Timing {
    double per_step, dem_s, fluid_s, coupling_s, io_s, dem_alone, fluid_alone, comm_share;
    double grains, cells;
    long substeps;
    double dt_f, u_bulk, lx, lz;
  };
  auto measure = [&](const Comm& comm) {
    Config cfg = Config::from_file(o.case_file, sets);
    cases::CoupledSimulation sim(cfg, comm);
    sim.prepare();
    sim.begin_stage(0);  // the release: flow and grains together
    for (int n = 0; n < 2; ++n) sim.advance();  // the first steps: Euler start, pages touched
    comm.barrier();
    comm.reset_comm_seconds();
    const cases::StepTimes t0 = sim.coupler().times();
    const double w0 = omp_get_wtime();
    for (long n = 0; n < o.steps; ++n) sim.advance();
    const double wall = comm.max(omp_get_wtime() - w0);
    const double share = comm.max(comm.comm_seconds() / wall);
    const cases::StepTimes& t1 = sim.coupler().times();
    const double steps = static_cast<double>(o.steps);
    Timing t{};
    t.per_step = wall / steps;
    t.comm_share = share;
    t.dem_s = comm.max(t1.dem - t0.dem) / steps;
    t.fluid_s = comm.max(t1.fluid - t0.fluid) / steps;
    t.coupling_s = comm.max(t1.coupling - t0.coupling) / steps;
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
  Config c1 = Config::from_file(o.case_file);
  const double t_end = c1.section("run").require_real("t_end");
  const double frozen = 20 * 0.156 / t.u_bulk;
  const double area = (t.lx * t.lz) / (0.156 * 0.040);
  const double hours = ((t_end / t.dt_f) * t.per_step + (frozen / t.dt_f) * (t.fluid_s + t.coupling_s)) /
                       area / 3600;
  if (!world.is_root()) return;
  std::printf("{\"bench\":\"coupled\",\"case\":\"%s\",\"scale\":%.4g,\"grains\":%.0f,\"cells\":%.0f,"
              "\"threads\":%d,\"steps\":%ld,\"substeps\":%ld,\"seconds_per_fluid_step\":%.6g,"
              "\"dem_s\":%.6g,\"fluid_s\":%.6g,\"coupling_s\":%.6g,\"io_s\":%.6g,"
              "\"coupling_share\":%.4g,\"dem_alone_s\":%.6g,\"dem_coupled_vs_alone\":%.4g,"
              "\"fluid_alone_s\":%.6g,\"projected_case1_hours\":%.4g%s}\n",
              o.case_file.c_str(), o.scale, t.grains, t.cells, omp_get_max_threads(), o.steps,
              t.substeps, t.per_step, t.dem_s, t.fluid_s, t.coupling_s, t.io_s,
              t.coupling_s / t.per_step, t.dem_alone, t.dem_s / t.dem_alone, t.fluid_alone, hours,
              scaling.c_str());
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
  c->callback([opts, &exit_code] {
    run_bench_coupled(*opts);
    exit_code = 0;
  });
}

RegisterCommand reg(add);

}  // namespace

}  // namespace sandflow::app
