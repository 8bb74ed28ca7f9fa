#include "core/memory.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <fstream>
#include <sstream>

namespace sandflow {

namespace {
std::optional<std::uint64_t> read_number(const std::string& file) {
  std::ifstream in(file);
  std::string word;
  if (!(in >> word) || word == "max") return std::nullopt;
  try {
    return std::stoull(word);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::uint64_t> meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::uint64_t kib = 0;
  while (in >> key >> kib) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kib * 1024;
  }
  return std::nullopt;
}

// Room left under this process's memory cgroup: (limit, usage) file names under the cgroup
// v2 folder ("0::/PATH" in /proc/self/cgroup) or the v1 memory controller ("N:memory:/PATH",
// the folder seen from inside a container being the controller's root).
std::optional<AvailableMemory> cgroup_room() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    std::string dir, limit_file, usage_file;
    if (line.rfind("0::", 0) == 0) {
      dir = "/sys/fs/cgroup" + line.substr(3);
      limit_file = "memory.max", usage_file = "memory.current";
    } else if (const auto at = line.find(":memory:"); at != std::string::npos) {
      dir = "/sys/fs/cgroup/memory" + line.substr(at + 8);
      if (!std::ifstream(dir + "/memory.limit_in_bytes")) dir = "/sys/fs/cgroup/memory";
      limit_file = "memory.limit_in_bytes", usage_file = "memory.usage_in_bytes";
    } else {
      continue;
    }
    const auto max = read_number(dir + "/" + limit_file);
    const auto cur = read_number(dir + "/" + usage_file);
    if (max && cur)
      return AvailableMemory{*max > *cur ? *max - *cur : 0,
                             "the cgroup limit " + dir + "/" + limit_file};
  }
  return std::nullopt;
}
}  // namespace

std::optional<AvailableMemory> available_memory() {
  std::optional<AvailableMemory> best;
  if (const auto m = meminfo_available()) best = AvailableMemory{*m, "MemAvailable, /proc/meminfo"};
  if (const auto c = cgroup_room(); c && (!best || c->bytes < best->bytes)) best = c;
  return best;
}

std::uint64_t peak_resident_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024;  // ru_maxrss is in KiB on Linux
}

std::string format_bytes(double bytes) {
  if (bytes >= 1024.0 * 1024 * 1024) return fmt::format("{:.1f} GiB", bytes / (1024.0 * 1024 * 1024));
  return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024));
}

}  // namespace sandflow
