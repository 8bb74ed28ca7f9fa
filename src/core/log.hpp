#pragma once
// The run log: every line goes to stdout and, once a run directory exists, to its log file.
#include <fmt/format.h>

#include <filesystem>
#include <string>

namespace sandflow::log {

/// Also append every following line to `path` (the run directory's log), after the lines held
/// since hold().
void open_file(const std::filesystem::path& path);
/// Keeps the following lines until open_file() writes them: the log of a run whose directory is
/// opened after its set-up.
void hold();
void close_file();
/// Silence stdout (tests, benchmarks); the log file, if open, still gets every line.
void set_quiet(bool quiet);
void line(const std::string& text);
/// A message that ends the program: to stderr and, when one is open, to the log file.
void fatal(const std::string& text);

template <class... Args>
void info(fmt::format_string<Args...> f, Args&&... args) {
  line(fmt::format(f, std::forward<Args>(args)...));
}
template <class... Args>
void warn(fmt::format_string<Args...> f, Args&&... args) {
  line("warning: " + fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace sandflow::log
