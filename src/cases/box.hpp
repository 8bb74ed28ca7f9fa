#pragma once
// An axis-aligned box with per-axis periodicity: the domain the set-up stages place grains in.
#include <array>

#include "core/types.hpp"

namespace sandflow::cases {

struct Box {
  Vec3 lo, hi;
  std::array<bool, 3> periodic{false, false, false};

  real length(int axis) const { return hi[axis] - lo[axis]; }
  real volume() const { return length(0) * length(1) * length(2); }
};

/// Component `axis` of a vector, writable (Vec3 offers read access only).
inline real& component(Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

}  // namespace sandflow::cases
