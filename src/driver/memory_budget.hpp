#pragma once
// The memory check of `check`, `run` and `restart`: the case's estimate (Simulation::
// memory_bytes) against what the machine has, before the run directory exists or anything is
// allocated. [run] memory_limit_gib replaces the machine's figure (swap, or an estimate known
// to be pessimistic; or a smaller limit to stay within a share of a node).
#include <cstdint>
#include <string>

#include "config/config.hpp"

namespace sandflow {

struct MemoryBudget {
  double limit_gib = 0;  // [run] memory_limit_gib; 0: the memory available on this machine

  static MemoryBudget from_config(Config& cfg);
  /// InputError naming the estimate, the limit and its source when `need` exceeds the limit;
  /// otherwise the line for the log ("estimate X of Y available").
  std::string check(std::uint64_t need) const;
};

}  // namespace sandflow
