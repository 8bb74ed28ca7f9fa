// `sandflow run`, `sandflow restart` and `sandflow check`.
#include <omp.h>

#include <filesystem>

#include "case_factory.hpp"
#include "core/comm.hpp"
#include "command.hpp"
#include "core/atomic_file.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "driver/driver.hpp"
#include "driver/memory_budget.hpp"

namespace sandflow::app {

namespace {

struct RunOptions {
  std::string case_file;
  std::string out;
  std::vector<std::string> sets;
  bool overwrite = false;
  int threads = 0;
};

// --threads: 0 (not given) leaves OpenMP's default (OMP_NUM_THREADS or all cores).
constexpr int max_threads = 1024;

void set_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

// "3 ranks x " on several ranks, "" on one.
std::string ranks() {
  const int n = Comm::world().size();
  return n > 1 ? fmt::format("{} ranks x ", n) : std::string();
}

void log_setup(const Simulation& sim) {
  for (const auto& [name, value] : sim.derived()) log::info("  {:<34} {}", name, value);
  for (const auto& w : sim.warnings()) log::warn("{}", w);
}

std::string case_name(Config& cfg, const std::string& file) {
  return cfg.section("case").string("name", std::filesystem::path(file).stem().string());
}

// What `check`, `run` and `restart` all read and check, before anything is created.
struct Setup {
  Schedule schedule;
  std::unique_ptr<Simulation> sim;
  std::string memory;  // the estimate against what is available, for the log
};

Setup set_up(Config& cfg) {
  Setup s;
  s.schedule = Schedule::from_config(cfg);
  const MemoryBudget budget = MemoryBudget::from_config(cfg);
  s.sim = make_simulation(cfg);
  cfg.finish();
  // A step so small that t_end is never reached (e.g. dt = 1e-300) is a typo, not a run.
  const double steps = s.schedule.t_end / s.sim->dt();
  if (!(steps <= 1e12))
    throw InputError(fmt::format("[run] t_end = {:.6g} s at a time step of {:.6g} s is {:.3g} "
                                 "steps (more than 1e12): check the time step and t_end",
                                 s.schedule.t_end, s.sim->dt(), steps));
  // The estimate is of the whole case: the ranks of one node together hold about that much
  // (each its slab, and during set-up its copy of the grains being placed).
  s.memory = budget.check(s.sim->memory_bytes());
  const int ranks = Comm::world().size();
  if (ranks > 1)
    s.memory += fmt::format(", {} per rank of {}",
                            format_bytes(static_cast<double>(s.sim->memory_bytes()) / ranks), ranks);
  return s;
}

void install_signal_handling() {
  install_stop_handlers();
  log::info("signals: SIGINT or SIGTERM checkpoints and stops (exit code {}), SIGUSR1 "
            "checkpoints and goes on",
            exit_interrupted);
}

// The end of a run in the log: how it ended, and the memory it took against the estimate.
int finish_run(RunOutcome outcome, const Setup& s) {
  const int ranks = Comm::world().size();
  log::info("peak resident memory {} (estimate {}{})",
            format_bytes(static_cast<double>(peak_resident_bytes())),
            format_bytes(static_cast<double>(s.sim->memory_bytes()) / ranks),
            ranks > 1 ? fmt::format(" per rank of {}; this is the root's peak", ranks) : "");
  log::close_file();
  return outcome == RunOutcome::interrupted ? exit_interrupted : 0;
}

int run_case(const RunOptions& o) {
  set_threads(o.threads);
  Config cfg = Config::from_file(o.case_file, o.sets);
  const std::string name = case_name(cfg, o.case_file);
  Setup s = set_up(cfg);
  // The root alone claims, writes and logs; the other ranks follow its paths.
  const Comm& world = Comm::world();
  const std::string root_dir = o.out.empty() ? "runs/" + name : o.out;
  io::RunDir dir = world.is_root() ? io::RunDir::claim(root_dir, o.overwrite)
                                   : io::RunDir::follow(root_dir);
  // A new directory gets the log at once (a long settling is logged as it goes); an earlier
  // run is removed only once the new one's initial state is built, so that a case failing in
  // its bed preparation leaves the earlier run as it was.
  const auto open_run = [&] {
    if (!world.is_root()) return;
    dir.begin();
    dir.write_config(cfg.resolved_toml());
    log::open_file(dir.log_file());
  };
  if (dir.replaces_a_run())
    log::hold();
  else
    open_run();
  log::info("sandflow {}: case '{}' from {}, {}{} thread(s), output in {}", SANDFLOW_VERSION,
            name, o.case_file, ranks(), omp_get_max_threads(), dir.root().string());
  if (!dir.lock_note().empty()) log::info("{}", dir.lock_note());
  log::info("  {:<34} {}", "memory estimate", s.memory);
  log_setup(*s.sim);
  s.sim->prepare();
  if (dir.replaces_a_run()) open_run();
  install_signal_handling();
  Driver driver(*s.sim, s.schedule, dir, world);
  return finish_run(driver.run(false), s);
}

int restart_run(const std::string& run_dir, const std::vector<std::string>& sets, int threads) {
  set_threads(threads);
  const Comm& world = Comm::world();
  // Every rank reads the config and the checkpoint; the root alone locks and writes.
  io::RunDir dir = world.is_root() ? io::RunDir::open(run_dir) : io::RunDir::follow(run_dir);
  Config cfg = Config::from_file(dir.config_file(), sets);
  case_name(cfg, run_dir);
  Setup s = set_up(cfg);
  if (world.is_root()) log::open_file(dir.log_file());
  if (!dir.lock_note().empty()) log::info("{}", dir.lock_note());
  const auto reader = dir.newest_checkpoint();
  if (!reader)
    throw InputError(fmt::format(
        "no complete checkpoint in {}: the run stopped before its first one (during the bed "
        "preparation?, see {}); start it again with `sandflow run CASE --out {} --overwrite`",
        dir.checkpoint_dir().string(), dir.log_file().string(), dir.root().string()));
  log::info("sandflow {}: restart of {} from {}, {}{} thread(s)", SANDFLOW_VERSION,
            dir.root().string(), reader->path().string(), ranks(), omp_get_max_threads());
  for (const auto& set : sets) log::info("  --set {}", set);
  log::info("  {:<34} {}", "memory estimate", s.memory);
  // The checkpoint is loaded with the new configuration before config.toml changes: a --set
  // the state does not fit (another grid, other grains) fails here and leaves it as it was.
  Driver driver(*s.sim, s.schedule, dir, world);
  try {
    s.sim->load(*reader);
    driver.load(*reader);
  } catch (const std::exception& e) {
    if (sets.empty()) throw;
    throw InputError(fmt::format("{}: the --set values do not fit the checkpoint; {} is left "
                                 "as it was",
                                 e.what(), dir.config_file().string()));
  }
  if (!sets.empty() && world.is_root()) {
    log::info("config.toml before this restart:\n{}", read_file(dir.config_file()));
    dir.write_config(cfg.resolved_toml());
  }
  install_signal_handling();
  return finish_run(driver.run(true), s);
}

int check_case(const std::string& file, const std::vector<std::string>& sets) {
  Config cfg = Config::from_file(file, sets);
  const std::string name = case_name(cfg, file);
  const Setup s = set_up(cfg);
  log::info("{}: case '{}' is valid", file, name);
  log::info("  {:<34} {} s", "run until t_end", s.schedule.t_end);
  log::info("  {:<34} {}", "memory estimate", s.memory);
  log_setup(*s.sim);
  for (const auto& [what, value] : s.sim->cost_estimate()) log::info("  {:<34} {}", what, value);
  return 0;
}

void add(CLI::App& root, int& exit_code) {
  auto opts = std::make_shared<RunOptions>();
  auto* run = root.add_subcommand("run", "Set up and run a case from its config file");
  run->add_option("case", opts->case_file, "Case file (TOML), e.g. cases/avalanche.toml")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", opts->out, "Run directory (default: runs/<case name>)");
  run->add_option("--set", opts->sets,
                  "Override a config value: section.key=value (TOML syntax), repeatable");
  run->add_flag("--overwrite", opts->overwrite, "Replace an existing run directory");
  run->add_option("--threads", opts->threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
      ->check(CLI::Range(1, max_threads));
  run->callback([opts, &exit_code] { exit_code = run_case(*opts); });

  auto ropts = std::make_shared<RunOptions>();
  auto* restart = root.add_subcommand(
      "restart", "Continue a run from the newest complete checkpoint in its run directory");
  restart->add_option("run_dir", ropts->case_file, "Run directory of an earlier `run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  restart->add_option("--set", ropts->sets,
                      "Override a value of the run's config, e.g. run.t_end=2.0 to extend it");
  restart->add_option("--threads", ropts->threads, "OpenMP threads")
      ->check(CLI::Range(1, max_threads));
  restart->callback([ropts, &exit_code] {
    exit_code = restart_run(ropts->case_file, ropts->sets, ropts->threads);
  });

  auto copts = std::make_shared<RunOptions>();
  auto* check = root.add_subcommand(
      "check", "Validate a case file and print derived quantities (masses, contact time, "
               "time-step ratios, grain count, memory) without running it");
  check->add_option("case", copts->case_file, "Case file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--set", copts->sets, "Override a config value: section.key=value");
  check->callback([copts, &exit_code] { exit_code = check_case(copts->case_file, copts->sets); });
}

const RegisterCommand reg(add);

}  // namespace

}  // namespace sandflow::app
