// sandflow: LES-DEM of sediment transport. The command line only; every subcommand lives in its
// own app/cmd_*.cpp. Every fatal message goes to stderr and, once a run has its log, to log.txt.
#include <fmt/format.h>

#include <new>

#include "command.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace sandflow::app {
std::vector<Registrar>& command_registry() {
  static std::vector<Registrar> r;
  return r;
}
}  // namespace sandflow::app

int main(int argc, char** argv) {
  using namespace sandflow;
  CLI::App root{"sandflow " SANDFLOW_VERSION
                " - LES-DEM of sediment transport: grains (DEM) in turbulent water (LES)"};
  root.require_subcommand(1);
  root.set_version_flag("--version", SANDFLOW_VERSION);
  int exit_code = 0;
  for (auto r : app::command_registry()) r(root, exit_code);
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = root.exit(e);
    return rc == 0 ? 0 : exit_input_error;
  } catch (const InputError& e) {
    log::fatal(fmt::format("sandflow: {}", e.what()));
    return exit_input_error;
  } catch (const RunError& e) {
    log::fatal(fmt::format("sandflow: run stopped: {}", e.what()));
    return exit_run_error;
  } catch (const std::bad_alloc&) {
    log::fatal("sandflow: run stopped: out of memory (the estimate of `sandflow check` and "
               "[run] memory_limit_gib: docs/running.md)");
    return exit_run_error;
  } catch (const std::exception& e) {
    log::fatal(fmt::format("sandflow: internal error: {}", e.what()));
    return exit_run_error;
  }
  return exit_code;
}
