// `sandflow bench fluid`: throughput of the channel LES step (cell-steps per second) on the
// paper's domain and mesh by default (156 x 16.5 x 40 mm, 120 x 140 x 40 cells stretched
// towards the bottom, constant discharge U_b = 0.39 m/s, dt = 5e-4 s); one JSON line per
// subgrid model of --sgs (one-equation model by default), measured in turn in one process.
// Under mpirun on P > 1 ranks the line adds the strong scaling against one rank: the same steps
// are first timed on rank 0 alone (the others wait), then decomposed over the P ranks; the
// efficiency is t_1 / (P t_P), and the communication share the largest fraction of a rank's
// step time spent in Comm (halo exchanges, transposes, reductions).
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "command.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "cases/channel.hpp"

namespace sandflow::app {

namespace {

struct BenchFluidOptions {
  std::string mesh = "120x140x40";
  long steps = 20;
  int threads = 0;  // 0: OpenMP's default
  std::vector<std::string> sgs{"k_equation"};
  int dynamic_interval = fluid::SgsParams{}.dynamic_interval;
};

template <class Timing>
void print_line(const BenchFluidOptions& o, const std::string& sgs, long cells, double work,
                const Timing& t, int ranks, const std::string& scaling) {
  if (!Comm::world().is_root()) return;
  std::printf("{\"bench\":\"fluid\",\"sgs\":\"%s\",\"cells\":%ld,\"ranks\":%d,\"threads\":%d,"
              "\"steps\":%ld,\"cell_steps_per_s\":%.6g,\"cell_steps_per_cpu_s\":%.6g,"
              "\"comm_share\":%.3f%s}\n",
              sgs.c_str(), cells, ranks, omp_get_max_threads(), o.steps, work / t.wall,
              work / t.cpu, t.comm, scaling.c_str());
  std::fflush(stdout);
}

void run_bench_fluid(const BenchFluidOptions& o, const std::string& sgs) {
  std::smatch m;
  static const std::regex re(R"((\d+)x(\d+)x(\d+))");
  if (!std::regex_match(o.mesh, m, re))
    throw InputError("--mesh must look like NXxNYxNZ (e.g. 120x140x40), got '" + o.mesh + "'");
  if (o.steps < 1) throw InputError("--steps must be >= 1");
  if (o.threads < 0) throw InputError("--threads must be >= 1");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  cases::ChannelSpec spec;
  spec.grid.nx = std::stoi(m[1]);
  spec.grid.ny = std::stoi(m[2]);
  spec.grid.nz = std::stoi(m[3]);
  if (spec.grid.nx < 1 || spec.grid.ny < 2 || spec.grid.nz < 1)
    throw InputError("--mesh needs NX >= 1, NY >= 2, NZ >= 1");
  spec.grid.lx = 0.156;
  spec.grid.ly = 0.0165;
  spec.grid.lz = 0.040;
  spec.grid.law = grid::Stretch::tanh_bottom;
  spec.grid.beta = 2.0;
  spec.flow.nu = 1.5e-6;
  spec.flow.walls = {fluid::Wall::no_slip, fluid::Wall::free_slip};
  spec.flow.sgs.model = fluid::sgs_model_from_string(sgs);
  spec.flow.sgs.dynamic_interval = o.dynamic_interval;
  spec.flow.forcing = fluid::Forcing::bulk_velocity;
  spec.flow.u_bulk = 0.39;
  spec.flow.dt = 5e-4;
  spec.flow.cfl_max = 2.0;
  spec.initial.velocity = 0.39;
  spec.initial.amplitude = 0.1;
  const Comm& world = Comm::world();
  const long cells = static_cast<long>(spec.grid.nx) * spec.grid.ny * spec.grid.nz;
  const double work = static_cast<double>(cells) * static_cast<double>(o.steps);
  struct Timing {
    double wall, cpu, comm;
  };
  auto measure = [&](const Comm& comm) {
    cases::ChannelFlow sim(spec, comm);
    sim.prepare();
    for (int n = 0; n < 2; ++n) sim.advance();  // first steps: Euler start, pages touched
    comm.barrier();
    comm.reset_comm_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (long n = 0; n < o.steps; ++n) sim.advance();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Process CPU time (all threads, all ranks): on a shared machine the wall time includes
    // waiting.
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    return Timing{comm.max(secs), comm.sum(cpu), comm.max(comm.comm_seconds() / secs)};
  };
  std::string scaling;
  Timing t{};
  if (world.size() > 1) {
    const double one = time_on_root_alone([&] { return measure(Comm::self()).wall; });
    t = measure(world);
    scaling = fmt::format(",\"one_rank_cell_steps_per_s\":{:.6g},\"strong_scaling_efficiency\":{:.3f}",
                          work / one, one / (world.size() * t.wall));
  } else {
    t = measure(world);
  }
  print_line(o, sgs, cells, work, t, world.size(), scaling);
}

void add(CLI::App& root, int& exit_code) {
  auto opts = std::make_shared<BenchFluidOptions>();
  auto* c = bench_command(root).add_subcommand(
      "fluid", "Channel LES step throughput on the paper's mesh (one JSON line)");
  c->add_option("--mesh", opts->mesh, "cells NXxNYxNZ")->default_val(opts->mesh);
  c->add_option("--steps", opts->steps, "timed steps")->default_val(opts->steps);
  c->add_option("--threads", opts->threads, "OpenMP threads (default: OpenMP's choice)");
  c->add_option("--sgs", opts->sgs,
                "subgrid models, measured in turn (e.g. --sgs k_equation vreman k_equation vreman)")
      ->default_val(opts->sgs)
      ->check(CLI::IsMember(fluid::sgs_model_names()));
  c->add_option("--dynamic-interval", opts->dynamic_interval,
                "dynamic_vreman: steps between updates of its coefficient")
      ->default_val(opts->dynamic_interval)
      ->check(CLI::Range(1, 1000));
  c->callback([opts, &exit_code] {
    for (const std::string& m : opts->sgs) run_bench_fluid(*opts, m);
    exit_code = 0;
  });
}

RegisterCommand reg(add);

}  // namespace

}  // namespace sandflow::app
