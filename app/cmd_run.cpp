// `sandflow run`, `sandflow restart` and `sandflow check`.
#include <omp.h>

#include <filesystem>

#include "case_factory.hpp"
#include "command.hpp"
#include "core/log.hpp"
#include "driver/driver.hpp"

namespace sandflow::app {

namespace {

struct RunOptions {
  std::string case_file;
  std::string out;
  std::vector<std::string> sets;
  bool overwrite = false;
  int threads = 0;
};

void set_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

void log_setup(const Simulation& sim) {
  for (const auto& [name, value] : sim.derived()) log::info("  {:<34} {}", name, value);
  for (const auto& w : sim.warnings()) log::warn("{}", w);
}

std::string case_name(Config& cfg, const std::string& file) {
  return cfg.section("case").string("name", std::filesystem::path(file).stem().string());
}

int run_case(const RunOptions& o) {
  set_threads(o.threads);
  Config cfg = Config::from_file(o.case_file, o.sets);
  const std::string name = case_name(cfg, o.case_file);
  const Schedule schedule = Schedule::from_config(cfg);
  auto sim = make_simulation(cfg);
  cfg.finish();
  io::RunDir dir = io::RunDir::create(o.out.empty() ? "runs/" + name : o.out, o.overwrite);
  dir.write_config(cfg.resolved_toml());
  log::open_file(dir.log_file());
  log::info("sandflow {}: case '{}' from {}, {} thread(s), output in {}", SANDFLOW_VERSION, name,
            o.case_file, omp_get_max_threads(), dir.root().string());
  log_setup(*sim);
  sim->prepare();
  Driver driver(*sim, schedule, dir);
  driver.run(false);
  log::close_file();
  return 0;
}

int restart_run(const std::string& run_dir, const std::vector<std::string>& sets, int threads) {
  set_threads(threads);
  io::RunDir dir = io::RunDir::open(run_dir);
  Config cfg = Config::from_file(dir.config_file(), sets);
  case_name(cfg, run_dir);
  const Schedule schedule = Schedule::from_config(cfg);
  auto sim = make_simulation(cfg);
  cfg.finish();
  const auto reader = dir.newest_checkpoint();
  if (!reader) throw InputError("no complete checkpoint in " + dir.checkpoint_dir().string());
  log::open_file(dir.log_file());
  log::info("sandflow {}: restart of {} from {}", SANDFLOW_VERSION, dir.root().string(),
            reader->path().string());
  if (!sets.empty()) dir.write_config(cfg.resolved_toml());
  sim->load(*reader);
  Driver driver(*sim, schedule, dir);
  driver.load(*reader);
  driver.run(true);
  log::close_file();
  return 0;
}

int check_case(const std::string& file, const std::vector<std::string>& sets) {
  Config cfg = Config::from_file(file, sets);
  const std::string name = case_name(cfg, file);
  const Schedule schedule = Schedule::from_config(cfg);
  auto sim = make_simulation(cfg);
  cfg.finish();
  log::info("{}: case '{}' is valid", file, name);
  log::info("  {:<34} {} s", "run until t_end", schedule.t_end);
  log_setup(*sim);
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
  run->add_option("--threads", opts->threads, "OpenMP threads (default: OMP_NUM_THREADS or all)");
  run->callback([opts, &exit_code] { exit_code = run_case(*opts); });

  auto ropts = std::make_shared<RunOptions>();
  auto* restart = root.add_subcommand(
      "restart", "Continue a run from the newest complete checkpoint in its run directory");
  restart->add_option("run_dir", ropts->case_file, "Run directory of an earlier `run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  restart->add_option("--set", ropts->sets,
                      "Override a value of the run's config, e.g. run.t_end=2.0 to extend it");
  restart->add_option("--threads", ropts->threads, "OpenMP threads");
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
