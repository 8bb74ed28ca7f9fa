// `sandflow bench ...`: throughput benchmarks (one JSON line per run), never tests.
#include "command.hpp"

namespace sandflow::app {

CLI::App& bench_command(CLI::App& root) {
  for (auto* sub : root.get_subcommands({}))
    if (sub->get_name() == "bench") return *sub;
  auto* b = root.add_subcommand(
      "bench", "Throughput benchmarks; each prints one JSON line per run (see bench/README.md)");
  b->require_subcommand(1);
  return *b;
}

}  // namespace sandflow::app
