#include "driver/memory_budget.hpp"

#include <fmt/format.h>

#include "core/memory.hpp"

namespace sandflow {

MemoryBudget MemoryBudget::from_config(Config& cfg) {
  MemoryBudget b;
  b.limit_gib = cfg.section("run").real("memory_limit_gib", 0.0, non_negative());
  return b;
}

std::string MemoryBudget::check(std::uint64_t need) const {
  double limit = 0;
  std::string source;
  if (limit_gib > 0) {
    limit = limit_gib * 1024.0 * 1024.0 * 1024.0;
    source = "[run] memory_limit_gib";
  } else if (const auto a = available_memory()) {
    limit = static_cast<double>(a->bytes);
    source = a->source;
  } else {
    return fmt::format("{} (the available memory is unknown here)", format_bytes(static_cast<double>(need)));
  }
  if (static_cast<double>(need) > limit)
    throw InputError(fmt::format(
        "the case needs an estimated {} of memory, more than the {} available ({}); make it "
        "smaller, or set [run] memory_limit_gib to the memory it may use (e.g. with swap, or "
        "when the estimate is known to be pessimistic)",
        format_bytes(static_cast<double>(need)), format_bytes(limit), source));
  return fmt::format("{} of {} available ({})", format_bytes(static_cast<double>(need)),
                     format_bytes(limit), source);
}

}  // namespace sandflow
