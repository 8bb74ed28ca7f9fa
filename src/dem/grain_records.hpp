#pragma once
// The grain records the pair kernel reads (12 reals per grain, 96 bytes: three 32-byte quarters
// that never straddle a cache line): x y z r | v, the mass (-1 for a fixed grain, which counts
// as infinitely heavy) | w, 0.
//
// Inside System::run they are the grains' working state. A run packs them from the structure
// of arrays once (and after each list rebuild); between its steps advance_records applies the
// closing half kick of one step, the opening half kick of the next and its drift to the records,
// right after the kernel has summed the forces of a few hundred grains, so that a step streams
// the grains once instead of four times (kick and drift, pack, kernel, close). There are two
// sets of records: the kernel reads this step's (a grain's neighbours may lie in a part not yet
// summed), the advance writes the next step's. The structure of arrays is brought up to date
// when the run ends.
#include <cstddef>
#include <cstdint>

#include "core/types.hpp"

namespace sandflow::dem {

constexpr std::size_t record_reals = 12;

struct RecordSource {
  const real *x, *y, *z, *radius, *vx, *vy, *vz, *mass, *wx, *wy, *wz;
  const std::uint8_t* kind;  // Kind: 1 = fixed
};

/// Records [i0, i1) of rec (32-byte aligned) from grains [i0, i1) of s: with AVX-512 or AVX2
/// eight or four grains at a time, each component loaded as a vector and transposed into
/// whole record lines; else grain by grain. The same values either way.
void pack_records(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec);

/// What advance_records reads besides the records.
struct RecordMotion {
  // The contact sums of the step: force 0..2, sum of n x F_t 3..5, the rolling torque 6..8
  // (nullptr without rolling resistance); grain i's at sum[c][i - first].
  const real* sum[9];
  std::size_t first;
  const real *fex, *fey, *fez, *tex, *tey, *tez;  // external force and torque, held
  const real *inv_m, *inv_i;                      // 0 for a fixed grain
  const real *rx, *ry, *rz;                       // positions at the last rebuild
  real gx, gy, gz, dt;
};

/// Grains [i0, i1), from their records in now to their records in next (now is left as it is,
/// for the kernel still reading neighbours there): F = sum + m g + F_ext and
/// T = -r (n x F_t) + T_ext (+ the rolling torque), zero on a fixed grain; v += dt/2 F/m and
/// w += dt/2 T/I twice (the closing half kick of the step, then the opening one of the next,
/// paper eq. 1), then x += dt v. The arithmetic, and so the bits, of System::close followed by
/// System::kick_drift. Returns the largest squared distance of a grain from its position at the
/// last rebuild.
real advance_records(const RecordMotion& m, std::size_t i0, std::size_t i1, const real* now,
                     real* next);

}  // namespace sandflow::dem
