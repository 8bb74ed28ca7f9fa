// Transposes between grain records (grain_records.hpp: three 32-byte quarters of four reals)
// and component vectors, for the Highway kernels that read or write records (pair_kernel.cpp,
// grain_records.cpp). Included once per instruction set by those files' foreach_target, so it
// toggles its guard the way Highway's own per-target headers do.
//
// at(k) is the address of the quarter of lane k's record. With AVX-512 the eight quarters are
// loaded whole (four loads and four 256-bit inserts) and shuffled into four component vectors
// (four unpacks and four two-source permutes), with AVX2 four quarters by a 4 x 4 transpose;
// the values are those of element loads, so the bits are too.
#if defined(SANDFLOW_DEM_RECORD_TRANSPOSE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SANDFLOW_DEM_RECORD_TRANSPOSE_INL_H_
#undef SANDFLOW_DEM_RECORD_TRANSPOSE_INL_H_
#else
#define SANDFLOW_DEM_RECORD_TRANSPOSE_INL_H_
#endif

#include <hwy/highway.h>

#include "core/types.hpp"

HWY_BEFORE_NAMESPACE();
namespace sandflow::dem {
namespace HWY_NAMESPACE {

#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
/// The quarters at at(0..8) as four vectors: c[q] lane k = at(k)[q].
template <class At>
HWY_INLINE void load_quarters(At at, __m512d& c0, __m512d& c1, __m512d& c2, __m512d& c3) {
  const auto half = [&](int k) {  // records k and k + 4 in the two halves of one register
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(at(k))), _mm256_loadu_pd(at(k + 4)), 1);
  };
  const __m512d z0 = half(0), z1 = half(1), z2 = half(2), z3 = half(3);
  // t0 = [a0 a1 c0 c1 | a4 a5 c4 c5], t1 = [b0 b1 d0 d1 | ...], t2, t3 the same of grains 2, 3, 6, 7.
  const __m512d t0 = _mm512_unpacklo_pd(z0, z1), t1 = _mm512_unpackhi_pd(z0, z1);
  const __m512d t2 = _mm512_unpacklo_pd(z2, z3), t3 = _mm512_unpackhi_pd(z2, z3);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  c0 = _mm512_permutex2var_pd(t0, lo, t2);
  c1 = _mm512_permutex2var_pd(t1, lo, t3);
  c2 = _mm512_permutex2var_pd(t0, hi, t2);
  c3 = _mm512_permutex2var_pd(t1, hi, t3);
}

/// The inverse: lane k of c0..c3 to the 32-byte aligned quarter at(k).
template <class At>
HWY_INLINE void store_quarters(__m512d c0, __m512d c1, __m512d c2, __m512d c3, At at) {
  const __m512d u0 = _mm512_unpacklo_pd(c0, c1), u1 = _mm512_unpackhi_pd(c0, c1);
  const __m512d u2 = _mm512_unpacklo_pd(c2, c3), u3 = _mm512_unpackhi_pd(c2, c3);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
  const __m512i hi = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  // Grains (0, 2), (4, 6) from the even unpacks, (1, 3), (5, 7) from the odd ones.
  const __m512d w[4] = {_mm512_permutex2var_pd(u0, lo, u2), _mm512_permutex2var_pd(u0, hi, u2),
                        _mm512_permutex2var_pd(u1, lo, u3), _mm512_permutex2var_pd(u1, hi, u3)};
  const int first[4] = {0, 4, 1, 5};
  for (int q = 0; q < 4; ++q) {
    _mm256_store_pd(at(first[q]), _mm512_castpd512_pd256(w[q]));
    _mm256_store_pd(at(first[q] + 2), _mm512_extractf64x4_pd(w[q], 1));
  }
}
#elif HWY_TARGET == HWY_AVX2
/// The quarters at at(0..4) as four vectors: c[q] lane k = at(k)[q].
template <class At>
HWY_INLINE void load_quarters(At at, __m256d& c0, __m256d& c1, __m256d& c2, __m256d& c3) {
  const __m256d r0 = _mm256_loadu_pd(at(0)), r1 = _mm256_loadu_pd(at(1));
  const __m256d r2 = _mm256_loadu_pd(at(2)), r3 = _mm256_loadu_pd(at(3));
  // t0 = [a0 a1 c0 c1], t1 = [b0 b1 d0 d1], t2, t3 the same of grains 2, 3.
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// The inverse: lane k of c0..c3 to the 32-byte aligned quarter at(k) (the transpose is its
/// own inverse).
template <class At>
HWY_INLINE void store_quarters(__m256d c0, __m256d c1, __m256d c2, __m256d c3, At at) {
  const __m256d t0 = _mm256_unpacklo_pd(c0, c1), t1 = _mm256_unpackhi_pd(c0, c1);
  const __m256d t2 = _mm256_unpacklo_pd(c2, c3), t3 = _mm256_unpackhi_pd(c2, c3);
  _mm256_store_pd(at(0), _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_store_pd(at(1), _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_store_pd(at(2), _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_store_pd(at(3), _mm256_permute2f128_pd(t1, t3, 0x31));
}
#endif

}  // namespace HWY_NAMESPACE
}  // namespace sandflow::dem
HWY_AFTER_NAMESPACE();

#endif  // SANDFLOW_DEM_RECORD_TRANSPOSE_INL_H_
