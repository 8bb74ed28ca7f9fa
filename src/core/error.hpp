#pragma once
// Two kinds of failure with their own exit codes: bad input (2) and a run that cannot go on (1);
// and the exit code of a run stopped by a signal, which can go on (3).
#include <stdexcept>
#include <string>

namespace sandflow {

/// Bad input: a config key, a command-line argument, a missing file. Exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A run that cannot continue (NaN, blown CFL, I/O failure). Exit code 1.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int exit_input_error = 2;
inline constexpr int exit_run_error = 1;
/// Stopped by SIGINT or SIGTERM after writing a checkpoint: `sandflow restart` continues it.
inline constexpr int exit_interrupted = 3;

}  // namespace sandflow
