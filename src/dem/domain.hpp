#pragma once
// The DEM box: periodic in x and z (each configurable), bounded in y by optional plane walls;
// a direction that is not periodic is closed by two walls.
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace sandflow::dem {

struct Domain {
  Vec3 lo{0, 0, 0}, hi{1, 1, 1};
  bool periodic_x = true, periodic_z = true;
  bool wall_bottom = true, wall_top = false;

  Vec3 length() const { return hi - lo; }
  /// The domain as the shared Box (y is never periodic for the grains).
  Box box() const { return Box{lo, hi, {periodic_x, false, periodic_z}}; }
  bool periodic(int axis) const {
    return axis == 0 ? periodic_x : (axis == 2 ? periodic_z : false);
  }
};

/// A plane wall: grains live on the side its normal (+/- the axis) points to.
struct Wall {
  int axis;       // 0 x, 1 y, 2 z
  real position;  // coordinate of the plane [m]
  real normal;    // +1: normal along +axis (a lower wall), -1: along -axis (an upper wall)
};

/// The walls the domain implies, in a fixed order (x lo/hi, bottom, top, z lo/hi).
inline std::vector<Wall> walls_of(const Domain& d) {
  std::vector<Wall> w;
  if (!d.periodic_x) { w.push_back({0, d.lo.x, 1}); w.push_back({0, d.hi.x, -1}); }
  if (d.wall_bottom) w.push_back({1, d.lo.y, 1});
  if (d.wall_top) w.push_back({1, d.hi.y, -1});
  if (!d.periodic_z) { w.push_back({2, d.lo.z, 1}); w.push_back({2, d.hi.z, -1}); }
  return w;
}

}  // namespace sandflow::dem
