#pragma once
// What the command-line tests share: running the built CLI, a scratch directory per test, and a
// small granular case to run.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace cli_support {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

inline Result sandflow(const std::string& args) {
  const std::string cmd = std::string(SANDFLOW_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A sandflow started in the background (its stdout and stderr to `output`), for tests that
// signal it while it runs.
struct Background {
  pid_t pid;
  fs::path output;
};

inline Background start_sandflow(const std::string& args, const fs::path& output) {
  const std::string cmd = "exec " + std::string(SANDFLOW_EXE) + " " + args + " > '" +
                          output.string() + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return {pid, output};
}

/// Waits (up to 60 s) until `file` contains `text`; false when it never does.
inline bool wait_for_text(const fs::path& file, const std::string& text) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find(text) != std::string::npos) return true;
    usleep(2000);
  }
  return false;
}

/// The exit code of a background sandflow, or 128 + signal when a signal ended it.
inline int wait_exit(const Background& b) {
  int status = 0;
  waitpid(b.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline fs::path scratch(const std::string& name) {
  // One folder per process: several checkouts may run their suites on one machine at once.
  const fs::path d =
      fs::temp_directory_path() / ("sandflow_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A small granular case: 200 grains falling onto one fixed layer in a 4 x 12 x 2 mm box.
inline const char* const tiny_case = R"(
[case]
type = "granular"
name = "tiny"
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.004, 0.012, 0.002]
periodic_x = true
periodic_z = true
[dem]
dt = 1e-6
[material]
density = 2500.0
k_n = 200.0
restitution = 0.3
friction = 0.4
[bed.fixed]
layers = 1
diameter = 0.5e-3
[bed.mobile]
count = 200
diameter = 0.5e-3
[bed.settle]
t_max = 0.001
[run]
t_end = 0.004
[output]
checkpoint_interval = 0.001
snapshot_interval = 0.002
diagnostics_every = 250
progress_interval = 100
)";

inline fs::path write_case(const fs::path& dir, const std::string& text = tiny_case) {
  const fs::path f = dir / "case.toml";
  std::ofstream(f) << text;
  return f;
}

inline std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cli_support
