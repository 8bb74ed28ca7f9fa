#pragma once
// An axis-aligned box with per-axis periodicity: the one description of a case's domain, from
// which the DEM domain (dem::Domain::box), the set-up stages and the fluid grid of a coupled case
// are made.
#include <array>

#include "core/types.hpp"

namespace sandflow {

struct Box {
  Vec3 lo, hi;
  std::array<bool, 3> periodic{false, false, false};

  real length(int axis) const { return hi[axis] - lo[axis]; }
  real volume() const { return length(0) * length(1) * length(2); }
};

/// Component `axis` of a vector, writable (Vec3 offers read access only).
inline real& component(Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

}  // namespace sandflow
