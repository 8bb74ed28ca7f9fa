// sandflow: LES-DEM of sediment transport. The command line only; every subcommand lives in its
// own app/cmd_*.cpp. Every fatal message goes to stderr and, once a run has its log, to log.txt.
// Under mpirun every rank runs this; the root alone prints the log (docs/cluster.md).
#include <fmt/format.h>

#include "command.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
#include "core/guard.hpp"
#include "core/log.hpp"
#include "git_commit.hpp"

namespace sandflow::app {
std::vector<Registrar>& command_registry() {
  static std::vector<Registrar> r;
  return r;
}

void require_one_rank(const std::string& what) {
  const Comm& world = Comm::world();
  if (world.size() > 1)
    throw InputError(fmt::format("{} runs on one rank; this run has {} (only the fluid of "
                                 "channel cases is decomposed so far: docs/cluster.md)",
                                 what, world.size()));
}
}  // namespace sandflow::app

int main(int argc, char** argv) {
  using namespace sandflow;
  comm_init(argc, argv);
  const Comm& world = Comm::world();
  if (!world.is_root()) log::set_quiet(true);
  CLI::App root{"sandflow " SANDFLOW_VERSION
                " - LES-DEM of sediment transport: grains (DEM) in turbulent water (LES)"};
  root.require_subcommand(1);
  root.set_version_flag("--version", "sandflow " SANDFLOW_VERSION " (commit " SANDFLOW_GIT_COMMIT ")");
  int exit_code = 0;
  for (auto r : app::command_registry()) r(root, exit_code);
  const int rc = run_guarded(world, [&] {
    try {
      root.parse(argc, argv);
    } catch (const CLI::ParseError& e) {  // the same on every rank: no rank waits for another
      const int parse_rc = root.exit(e);
      return parse_rc == 0 ? 0 : exit_input_error;
    }
    return exit_code;
  });
  comm_finalize();
  return rc;
}
