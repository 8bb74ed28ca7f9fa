#pragma once
// The grains, as a structure of arrays: one contiguous array per component, so that kernels
// are flat loops (vectorisable, GPU-portable) and grains can be re-sorted by cell for locality.
// Ids are stable for the whole run; the array index is not (re-sorting permutes it).
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace sandflow::dem {

/// Mobile grains move; fixed grains (the rough bed) take part in contacts but never move.
enum class Kind : std::uint8_t { mobile = 0, fixed = 1 };

struct Particles {
  // --- migrated with the grain (and checkpointed) ---
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> kind;       // Kind
  std::vector<std::uint16_t> material;  // index into the material table
  std::vector<real> radius, mass, inertia;  // inertia: moment of inertia 2/5 m r^2
  std::vector<real> x, y, z;     // position [m]
  std::vector<real> vx, vy, vz;  // velocity [m/s]
  std::vector<real> wx, wy, wz;  // angular velocity [rad/s]
  // --- recomputed every step ---
  std::vector<real> fx, fy, fz;  // total force [N] (contacts + gravity + external)
  std::vector<real> tx, ty, tz;  // total torque [N m]
  // --- set by the coupling (fluid-particle force and torque), held between fluid steps ---
  std::vector<real> fex, fey, fez;
  std::vector<real> tex, tey, tez;

  std::size_t size() const { return id.size(); }
  bool is_fixed(std::size_t i) const { return kind[i] == static_cast<std::uint8_t>(Kind::fixed); }

  /// Appends one grain at rest; mass and inertia from radius and density.
  void add(std::int64_t gid, Kind k, std::uint16_t mat, real r, real density, Vec3 pos,
           Vec3 vel = {});
  void resize(std::size_t n);
  /// Reorders every array so that new index i holds old index order[i].
  void permute(const std::vector<std::uint32_t>& order);
  void clear() { resize(0); }
};

}  // namespace sandflow::dem
