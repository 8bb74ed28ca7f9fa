// `sandflow bench dem`: DEM throughput on a settled bed of the paper's grains (the peer
// benchmark's geometry and contact parameters), one JSON line per run.
//
// Under mpirun on P > 1 ranks each run is first timed on rank 0 alone (the others sleep), then
// decomposed in z slabs over the P ranks (dem/decomposition.hpp); the line adds the strong
// scaling efficiency t_1 / (P t_P) and the communication share (the largest fraction of a
// rank's time spent in Comm: ghost refresh, migration, the rebuild vote).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <random>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "command.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/system.hpp"
#include "io/checkpoint.hpp"
#include "io/lammps_data.hpp"

namespace sandflow::app {

namespace {

// Progress goes to stderr: stdout carries only the JSON lines.
template <class... Args>
void progress(fmt::format_string<Args...> f, Args&&... args) {
  fmt::print(stderr, "{}\n", fmt::format(f, std::forward<Args>(args)...));
}

// CPU time of the whole process (all threads): on a shared machine the wall clock also counts
// the time other work held the cores, CPU seconds do not (particle_steps_per_cpu_s is the rate
// per core-second, threads waiting at barriers included).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr real d_p = 0.5e-3;  // paper grains
constexpr real rho_p = 2500;
constexpr int layers = 20;
constexpr real spacing = 1.25 * d_p;

dem::Material paper_material() {
  dem::Material m;
  m.density = rho_p;
  m.k_n = 200;
  m.k_t = 2.0 / 7.0 * m.k_n;
  m.restitution = 0.3;
  m.friction = 0.4;
  m.tangential_damping = 0.5;
  return m;
}

// The contact model of the timed runs: Hertz-Mindlin with softened sand (Y 5 MPa, nu 0.3,
// whose contact time at 0.1 m/s, 1.07e-4 s, is near the linear springs' 6.9e-5 s), on the bed
// the linear springs settled; mu_r > 0 adds rolling resistance.
void configure(dem::System& s, Vec3 lo, Vec3 hi,
               dem::ContactModel model = dem::ContactModel::clamped, real mu_r = 0) {
  dem::Material m = paper_material();
  if (model == dem::ContactModel::hertz_mindlin) m.youngs_modulus = 5e6, m.poisson_ratio = 0.3;
  m.rolling_friction = mu_r;
  dem::DemParams prm = s.params();
  prm.contact_model = model;
  s.set_params(prm);
  s.materials().clear();
  s.materials().add(m);
  dem::Domain d;
  d.lo = lo;
  d.hi = hi;
  d.periodic_x = d.periodic_z = true;
  d.wall_bottom = true;
  d.wall_top = false;
  s.set_domain(d);
  s.set_gravity({0, -9.81, 0});
  s.set_dt(1e-6);
}

// The peer's loose simple-cubic lattice (spacing 1.25 d, NX x 20 x NZ sites, 0.1 d uniform
// jitter), settled under gravity at 5e-6 s (~14 steps per contact, preparation only), then
// relaxed at the benchmark's 1e-6 s.
void settle_lattice(dem::System& s, int nx, int nz, long settle, long relax) {
  configure(s, {0, 0, 0}, {nx * spacing, (layers + 4) * spacing, nz * spacing});
  std::mt19937_64 rng(4711);
  std::uniform_real_distribution<real> jit(-0.1 * d_p, 0.1 * d_p);
  long id = 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < layers; ++j)
      for (int k = 0; k < nz; ++k)
        s.particles().add(id++, dem::Kind::mobile, 0, 0.5 * d_p, rho_p,
                          {(i + 0.5) * spacing + jit(rng), (j + 0.5) * spacing + jit(rng),
                           (k + 0.5) * spacing + jit(rng)});
  s.set_dt(5e-6);
  s.set_allow_large_dt(true);
  s.init();
  progress("bench dem: settling {} grains, {} steps of 5e-6 s + {} of 1e-6 s", s.particles().size(),
            settle, relax);
  s.run(settle);
  s.set_dt(1e-6);
  s.set_allow_large_dt(false);
  s.init();
  s.run(relax);
  const dem::Diagnostics d = s.diagnostics();
  progress("bench dem: settled, kinetic energy {:.3e} J, max speed {:.3e} m/s, {} contacts",
            d.kinetic_translational, d.max_speed, d.contacts);
}

// The position of instruction set `name` among those compiled in and supported here.
int target_index(const std::string& name) {
  const auto all = dem::pair_pass_targets();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k] == name) return static_cast<int>(k);
  throw InputError(fmt::format("bench dem: --isa {} is not available here (available: {})", name,
                               fmt::join(all, ", ")));
}

const std::vector<std::string> model_names{"clamped", "lammps_hooke_history", "hertz_mindlin"};

dem::ContactModel model_of(const std::string& name) {
  for (std::size_t k = 0; k < model_names.size(); ++k)
    if (model_names[k] == name) return static_cast<dem::ContactModel>(k);
  throw InputError(fmt::format("bench dem: --model {} is not a contact model (allowed: {})", name,
                               fmt::join(model_names, ", ")));
}

void run_bench(long grains, long steps, const std::vector<int>& threads,
               std::vector<std::string> isas, const std::vector<std::string>& models,
               const std::vector<real>& rolling, real skin,
               const std::string& bed, std::string cache, long settle, long relax, int repeat) {
  for (const auto& name : models) model_of(name);
  if (isas.empty()) isas.push_back(dem::pair_pass_targets().front());
  for (const auto& name : isas) target_index(name);  // unknown names stop before any work
  dem::System base;
  std::string source;
  if (!bed.empty()) {
    Vec3 lo, hi;
    base.particles() = io::read_lammps_data(bed, lo, hi);
    configure(base, lo, hi);
    base.init();
    // A data file carries no contact history: relax so that the springs are rebuilt.
    base.run(relax);
    source = bed;
  } else {
    if (grains < 5 * 16) throw InputError("bench dem: --grains must be at least 80");
    // NX x 20 x NX/4 sites, as the peer's 64x20x16 and 128x20x32.
    const int nz = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(grains) / (4.0 * layers)))));
    const int nx = 4 * nz;
    if (cache.empty()) cache = fmt::format("sandflow-bench-dem-{}x{}x{}.chk", nx, layers, nz);
    configure(base, {0, 0, 0}, {nx * spacing, (layers + 4) * spacing, nz * spacing});
    const Comm& world = Comm::world();
    if (!std::filesystem::exists(cache) && world.is_root()) {  // the root settles, once
      settle_lattice(base, nx, nz, settle, relax);
      io::CheckpointWriter w;
      base.save(w);
      w.write(cache);
      progress("bench dem: settled bed cached in {}", cache);
    }
    world.sleeping_barrier();
    base.particles().clear();
    base.load(io::CheckpointReader(cache));
    if (world.is_root()) progress("bench dem: settled bed from {}", cache);
    source = fmt::format("lattice {}x{}x{}", nx, layers, nz);
  }
  io::CheckpointWriter snapshot;
  base.save(snapshot);
  const auto tmp = std::filesystem::temp_directory_path() /
                   fmt::format("sandflow-bench-dem-{}.chk", static_cast<long>(::getpid()));
  snapshot.write(tmp);
  const io::CheckpointReader start(tmp);
  std::filesystem::remove(tmp);
  const Comm& world = Comm::world();
  struct Timing {
    double seconds = 0, cpu = 0, comm = 0;
    long rebuilds = 0;
  };
  for (int rep = 0; rep < repeat; ++rep)
    for (const std::string& model : models)
    for (const real mu_r : rolling)
    for (const std::string& isa : isas)
    for (int t : threads) {
      dem::use_pair_pass_target(target_index(isa));
      auto measure = [&](const Comm& comm, dem::System& s) {
        configure(s, base.domain().lo, base.domain().hi, model_of(model));
        s.set_threads(t);
        if (comm.size() > 1)
          s.set_decomposition(std::make_shared<dem::Decomposition>(
              comm, dem::Decomposition::equal_cuts(base.domain().lo.z, base.domain().hi.z, comm.size())));
        s.load(start);  // the same state for every run
        if (mu_r > 0) {  // the settled bed's tangential springs kept, rolling springs from zero
          configure(s, base.domain().lo, base.domain().hi, model_of(model), mu_r);
          s.init();
        }
        if (skin != s.params().skin) {  // the list of another skin, the springs carried over
          s.set_skin(skin);
          s.init();
        }
        comm.barrier();
        comm.reset_comm_seconds();
        const long r0 = s.rebuilds();
        const auto t0 = std::chrono::steady_clock::now();
        const double cpu0 = cpu_seconds();
        s.run(steps);
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return Timing{comm.max(sec), comm.sum(cpu_seconds() - cpu0),
                      comm.max(comm.comm_seconds() / sec), s.rebuilds() - r0};
      };
      const double work = static_cast<double>(base.particles().size()) * static_cast<double>(steps);
      const double one = world.size() > 1 ? time_on_root_alone([&] {
        dem::System s1;
        return measure(Comm::self(), s1).seconds;
      }) : 0.0;
      dem::System s;  // decomposed over the ranks when there are several
      const Timing tm = measure(world, s);
      std::string scaling;
      if (world.size() > 1)
        scaling = fmt::format(",\"ranks\":{},\"one_rank_particle_steps_per_s\":{:.4g},"
                              "\"strong_scaling_efficiency\":{:.3f},\"comm_share\":{:.3f}",
                              world.size(), work / one, one / (world.size() * tm.seconds), tm.comm);
      // Sums over the ranks (a pair across a boundary counts half on each side).
      const double n = static_cast<double>(s.global_count());
      const double contacts = static_cast<double>(s.diagnostics().contacts);
      const double pairs = world.sum(s.listed_pairs());
      const double padding = world.sum(static_cast<double>(s.neighbours().slots())) /
                             world.sum(static_cast<double>(s.neighbours().entries()));
      if (world.is_root())
        std::printf(
            "{\"bench\":\"dem\",\"grains\":%.0f,\"threads\":%d,\"steps\":%ld,"
            "\"particle_steps_per_s\":%.4g,\"seconds\":%.4g,\"particle_steps_per_cpu_s\":%.4g,"
            "\"cpu_seconds\":%.4g,\"contacts_per_grain\":%.3f,"
            "\"neighbours_per_grain\":%.3f,\"rebuilds\":%ld,\"isa\":\"%s\",\"list_padding\":%.3f,\"skin\":%g,"
            "\"model\":\"%s\",\"rolling_friction\":%g,\"bed\":\"%s\"%s}\n",
            n, t, steps, work / tm.seconds, tm.seconds, work / tm.cpu, tm.cpu, contacts / n,
            pairs / n, tm.rebuilds, dem::pair_pass_target(), padding, skin, model.c_str(), mu_r,
            source.c_str(), scaling.c_str());
      std::fflush(stdout);
    }
}

void add(CLI::App& root, int& /*exit_code*/) {
  auto* cmd = bench_command(root).add_subcommand(
      "dem", "DEM throughput (particle-steps/s) on a settled bed of the paper's grains");
  auto grains = std::make_shared<long>(20480);
  auto steps = std::make_shared<long>(2000);
  auto threads = std::make_shared<std::vector<int>>(std::vector<int>{1});
  auto bed = std::make_shared<std::string>();
  auto cache = std::make_shared<std::string>();
  auto settle = std::make_shared<long>(24000);
  auto relax = std::make_shared<long>(10000);
  auto repeat = std::make_shared<int>(1);
  auto isa = std::make_shared<std::vector<std::string>>();
  auto models = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"clamped"});
  auto skin = std::make_shared<real>(dem::DemParams{}.skin);
  auto rolling = std::make_shared<std::vector<real>>(std::vector<real>{0});
  cmd->add_option("--grains", *grains, "Grains of the lattice bed (NX x 20 x NX/4 sites)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--steps", *steps, "Timed steps per run")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", *threads, "Thread counts, one run each (e.g. 1,2)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_option("--bed", *bed, "LAMMPS data file (atom_style sphere) of a bed to use instead")
      ->check(CLI::ExistingFile);
  cmd->add_option("--cache", *cache,
                  "Settled-bed checkpoint (default sandflow-bench-dem-<NX>x20x<NZ>.chk here)");
  cmd->add_option("--settle-steps", *settle, "Settling steps at 5e-6 s")->check(CLI::NonNegativeNumber);
  cmd->add_option("--relax-steps", *relax, "Relaxation steps at 1e-6 s")->check(CLI::NonNegativeNumber);
  cmd->add_option("--repeat", *repeat, "Repetitions of the set of runs")->check(CLI::PositiveNumber);
  cmd->add_option("--isa", *isa,
                  "Instruction sets of the grain-grain kernel, one run each (default: the best; "
                  "e.g. AVX3_DL,AVX2,SSE4,SCALAR)")
      ->delimiter(',');
  cmd->add_option("--model", *models,
                  "Contact models of the timed runs, one run each (default clamped; "
                  "lammps_hooke_history, hertz_mindlin)")
      ->delimiter(',');
  cmd->add_option("--rolling-friction", *rolling,
                  "Rolling resistance mu_r of the timed runs, one run each (default 0: none; e.g. 0,0.1)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--skin", *skin, "Neighbour-list skin of the timed runs, relative to the diameter")
      ->check(CLI::PositiveNumber);
  cmd->callback([=] {
    if (!bed->empty()) require_one_rank("sandflow bench dem --bed");
    run_bench(*grains, *steps, *threads, *isa, *models, *rolling, *skin, *bed, *cache, *settle, *relax,
              *repeat);
  });
}

RegisterCommand reg(add);

}  // namespace

}  // namespace sandflow::app
