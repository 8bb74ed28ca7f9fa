#pragma once
// The grains, as a structure of arrays: one contiguous array per component, so that kernels
// are flat loops (vectorisable, GPU-portable) and grains can be re-sorted by cell for locality.
// Ids are stable for the whole run; the array index is not (re-sorting permutes it).
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace sandflow::dem {

/// Mobile grains move; fixed grains (the rough bed) take part in contacts but never move.
enum class Kind : std::uint8_t { mobile = 0, fixed = 1 };

/// One entry of the component table: a per-grain quantity, one array (a scalar) or three (a
/// vector, each with its own array name). `snapshot`: written to particle snapshots (vectors
/// under `name`, interleaved N x 3; scalars under their array name).
struct Component {
  const char* name;
  const char* units;
  bool snapshot;
};

struct Particles {
  // --- migrated with the grain (and checkpointed) ---
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> kind;       // Kind
  std::vector<std::uint16_t> material;  // index into the material table
  std::vector<real> radius, mass, inertia;  // inertia: moment of inertia 2/5 m r^2
  std::vector<real> x, y, z;     // position [m]
  std::vector<real> vx, vy, vz;  // velocity [m/s]
  std::vector<real> wx, wy, wz;  // angular velocity [rad/s]
  // Consecutive DEM steps the grain has been at rest (docs/dem.md, "Sleeping grains"); it
  // sleeps once this reaches [dem] sleep_steps. Always 0 with sleeping off.
  std::vector<std::uint16_t> rest;
  // --- recomputed every step ---
  std::vector<real> fx, fy, fz;  // total force [N] (contacts + gravity + external)
  std::vector<real> tx, ty, tz;  // total torque [N m]
  // --- set by the coupling (fluid-particle force and torque), held between fluid steps ---
  std::vector<real> fex, fey, fez;
  std::vector<real> tex, tey, tez;

  /// The component table: every per-grain array, in a fixed order. It drives resize, permute,
  /// checkpoint and snapshot (and later migration between ranks), so a new per-grain quantity
  /// is one member and one line here. f(component, arrays...) with one array or three.
  template <class Self, class F>
  static void for_each_component(Self& p, F&& f) {
    static constexpr const char* none[] = {nullptr};
    static constexpr const char* pos[] = {"x", "y", "z"};
    static constexpr const char* vel[] = {"vx", "vy", "vz"};
    static constexpr const char* ang[] = {"wx", "wy", "wz"};
    static constexpr const char* frc[] = {"fx", "fy", "fz"};
    static constexpr const char* trq[] = {"tx", "ty", "tz"};
    static constexpr const char* ffl[] = {"fex", "fey", "fez"};
    static constexpr const char* tfl[] = {"tex", "tey", "tez"};
    f(Component{"id", "", true}, none, p.id);
    f(Component{"kind", "", true}, none, p.kind);
    f(Component{"material", "", false}, none, p.material);
    f(Component{"radius", "m", true}, none, p.radius);
    f(Component{"mass", "kg", false}, none, p.mass);
    f(Component{"inertia", "kg m^2", false}, none, p.inertia);
    f(Component{"position", "m", true}, pos, p.x, p.y, p.z);
    f(Component{"velocity", "m/s", true}, vel, p.vx, p.vy, p.vz);
    f(Component{"angular_velocity", "rad/s", true}, ang, p.wx, p.wy, p.wz);
    f(Component{"rest", "steps", false}, none, p.rest);
    f(Component{"force", "N", true}, frc, p.fx, p.fy, p.fz);
    f(Component{"torque", "N m", false}, trq, p.tx, p.ty, p.tz);
    f(Component{"fluid_force", "N", true}, ffl, p.fex, p.fey, p.fez);
    f(Component{"fluid_torque", "N m", false}, tfl, p.tex, p.tey, p.tez);
  }
  /// Every array of the table, one at a time: g(array name, array).
  template <class Self, class G>
  static void for_each_array(Self& p, G&& g) {
    for_each_component(p, [&g](const Component& c, const char* const* names, auto&... a) {
      if constexpr (sizeof...(a) == 1) {
        (g(c.name, a), ...);
      } else {
        int k = 0;
        (g(names[k++], a), ...);
      }
    });
  }

  /// Arrays that files written before they existed lack: read as zeros.
  static bool optional_array(const char* name) { return std::string_view(name) == "rest"; }

  std::size_t size() const { return id.size(); }
  bool is_fixed(std::size_t i) const { return kind[i] == static_cast<std::uint8_t>(Kind::fixed); }

  /// Appends one grain at rest; mass and inertia from radius and density.
  void add(std::int64_t gid, Kind k, std::uint16_t mat, real r, real density, Vec3 pos,
           Vec3 vel = {});
  void resize(std::size_t n);
  /// Reorders every array so that new index i holds old index order[i] (a shorter order keeps
  /// only the grains it names).
  void permute(const std::vector<std::uint32_t>& order);

  /// A grain as one record of doubles, every array of the table in its order (ids and the
  /// small integers are exact in a double): what migrates between ranks.
  static std::size_t record_size();
  void pack(std::size_t i, std::vector<double>& out) const;
  /// Appends the grain of the record at rec (record_size() values).
  void unpack(const double* rec);
  void clear() { resize(0); }
};

}  // namespace sandflow::dem
