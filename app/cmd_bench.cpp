// `sandflow bench ...`: throughput benchmarks (one JSON line per run), never tests.
#include "command.hpp"

namespace sandflow::app {

CLI::App& bench_command(CLI::App& root) {
  if (auto* b = root.get_subcommand_no_throw("bench")) return *b;
  auto* b = root.add_subcommand(
      "bench", "Throughput benchmarks; each prints one JSON line per run (see bench/README.md)");
  b->require_subcommand(1);
  return *b;
}

}  // namespace sandflow::app
