#pragma once
// Subcommands register themselves: each app/cmd_*.cpp defines one (or a group) with a static
// RegisterCommand, so adding a command touches no other file.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "core/comm.hpp"

namespace sandflow::app {

/// Adds a subcommand to `root`. Its callback may throw InputError (exit 2) or RunError (exit 1);
/// it sets `exit_code` for any other outcome.
using Registrar = void (*)(CLI::App& root, int& exit_code);

std::vector<Registrar>& command_registry();

/// The `bench` parent command; benchmarks add themselves as its subcommands.
CLI::App& bench_command(CLI::App& root);

/// InputError when the program runs on more than one rank: `what` (a command, a case type) is
/// not decomposed yet.
void require_one_rank(const std::string& what);

/// The one-rank reference of a benchmark under mpirun: `measure()` (seconds) on rank 0 alone
/// while the other ranks sleep (spinning neighbours would slow it on shared cores); the result
/// on every rank.
template <class Measure>
double time_on_root_alone(Measure&& measure) {
  const Comm& world = Comm::world();
  double one = 0;
  if (world.is_root()) one = measure();
  world.sleeping_barrier();
  return world.max(one);
}

struct RegisterCommand {
  explicit RegisterCommand(Registrar r) { command_registry().push_back(r); }
};

}  // namespace sandflow::app
