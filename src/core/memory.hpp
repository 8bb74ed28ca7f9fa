#pragma once
// How much memory this machine (or this job's cgroup) can give, and how much the process has
// used: for the refusal, before anything is allocated, of a case that cannot fit.
#include <cstdint>
#include <optional>
#include <string>

namespace sandflow {

struct AvailableMemory {
  std::uint64_t bytes = 0;
  std::string source;  // where the figure comes from, for messages
};

/// The smaller of MemAvailable (/proc/meminfo) and the room left under this process's cgroup
/// limit (memory.max - memory.current, cgroup v2), when either is known.
std::optional<AvailableMemory> available_memory();

/// Peak resident set size of this process so far (getrusage ru_maxrss).
std::uint64_t peak_resident_bytes();

/// "512.0 MiB", "23.1 GiB".
std::string format_bytes(double bytes);

}  // namespace sandflow
