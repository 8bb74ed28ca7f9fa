#pragma once
// The grain records the pair kernel reads (12 reals per grain, 96 bytes: three 32-byte quarters
// that never straddle a cache line), built from the structure-of-arrays state once per step:
// x y z r | v, the mass (-1 for a fixed grain, which counts as infinitely heavy) | w, 0.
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

}  // namespace sandflow::dem
