#include "core/log.hpp"

#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

namespace sandflow::log {

namespace {
std::mutex mutex;
std::ofstream file;
bool quiet = false;
bool holding = false;
std::vector<std::string> held;
}  // namespace

void open_file(const std::filesystem::path& path) {
  std::lock_guard lock(mutex);
  if (file.is_open()) file.close();
  file.open(path, std::ios::app);
  for (const auto& l : held) file << l << '\n';
  file << std::flush;
  held.clear();
  holding = false;
}

void hold() {
  std::lock_guard lock(mutex);
  holding = true;
}

void close_file() {
  std::lock_guard lock(mutex);
  if (file.is_open()) file.close();
}

void set_quiet(bool q) { quiet = q; }

void line(const std::string& text) {
  std::lock_guard lock(mutex);
  if (!quiet) {
    std::fputs(text.c_str(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }
  if (file.is_open())
    file << text << '\n' << std::flush;
  else if (holding)
    held.push_back(text);
}

void fatal(const std::string& text) {
  std::lock_guard lock(mutex);
  std::fputs(text.c_str(), stderr);
  std::fputc('\n', stderr);
  std::fflush(stderr);
  if (file.is_open()) file << text << '\n' << std::flush;
}

}  // namespace sandflow::log
