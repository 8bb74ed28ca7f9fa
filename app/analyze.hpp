#pragma once
// The `analyze` parent command: post-processing of a run directory; each analysis adds itself
// as a subcommand (`sandflow analyze repose RUN_DIR`).
#include <CLI/CLI.hpp>

namespace sandflow::app {

CLI::App& analyze_command(CLI::App& root);

}  // namespace sandflow::app
