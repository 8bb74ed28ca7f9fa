// Compiled once per instruction set by Highway's foreach_target (this file includes itself), as
// the pair kernel; pack_records dispatches to the best one the CPU supports.
#include "dem/simd_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/record_pack.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstring>

#include "dem/record_pack.hpp"

HWY_BEFORE_NAMESPACE();
namespace sandflow::dem {
namespace HWY_NAMESPACE {

// One grain's record, as the vector paths build it.
inline void pack_one(const RecordSource& s, std::size_t i, real* r) {
  const real v[record_reals] = {s.x[i],  s.y[i],  s.z[i],  s.radius[i], s.vx[i], s.vy[i],
                                s.vz[i], s.kind[i] == 1 ? -1 : s.mass[i], s.wx[i], s.wy[i],
                                s.wz[i], 0};
  for (std::size_t c = 0; c < record_reals; ++c) r[c] = v[c];
}

constexpr std::size_t R = record_reals;

#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
// c[0..8) hold one component each of eight grains; grain k's eight go to out + R k.
inline void store_transposed(const __m512d (&c)[8], real* out) {
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  __m512d u[8];  // u[2p]: [c2p_k c2p+1_k] of even grains k, u[2p+1] of odd ones
  for (int p = 0; p < 4; ++p) {
    u[2 * p] = _mm512_unpacklo_pd(c[2 * p], c[2 * p + 1]);
    u[2 * p + 1] = _mm512_unpackhi_pd(c[2 * p], c[2 * p + 1]);
  }
  // w[0..4): components 0-3 of grains (0, 4), (1, 5), (2, 6), (3, 7); w[4..8) components 4-7.
  __m512d w[8];
  for (int h = 0; h < 2; ++h) {
    __m512d* q = w + 4 * h;
    const __m512d* t = u + 4 * h;
    q[0] = _mm512_permutex2var_pd(t[0], lo, t[2]);
    q[1] = _mm512_permutex2var_pd(t[1], lo, t[3]);
    q[2] = _mm512_permutex2var_pd(t[0], hi, t[2]);
    q[3] = _mm512_permutex2var_pd(t[1], hi, t[3]);
  }
  for (int k = 0; k < 4; ++k) {  // an odd grain's 64 bytes straddle two lines
    _mm512_storeu_pd(out + R * k, _mm512_shuffle_f64x2(w[k], w[4 + k], 0x44));
    _mm512_storeu_pd(out + R * (k + 4), _mm512_shuffle_f64x2(w[k], w[4 + k], 0xEE));
  }
}

// c[0..4) hold one component each of eight grains; grain k's four go to out + R k.
inline void store_transposed(const __m512d (&c)[4], real* out) {
  const __m512d u0 = _mm512_unpacklo_pd(c[0], c[1]), u1 = _mm512_unpackhi_pd(c[0], c[1]);
  const __m512d u2 = _mm512_unpacklo_pd(c[2], c[3]), u3 = _mm512_unpackhi_pd(c[2], c[3]);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
  const __m512i hi = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  // Grains (0, 2), (4, 6) from the even unpacks, (1, 3), (5, 7) from the odd ones.
  const __m512d w[4] = {_mm512_permutex2var_pd(u0, lo, u2), _mm512_permutex2var_pd(u0, hi, u2),
                        _mm512_permutex2var_pd(u1, lo, u3), _mm512_permutex2var_pd(u1, hi, u3)};
  const int first[4] = {0, 4, 1, 5};
  for (int q = 0; q < 4; ++q) {
    _mm256_store_pd(out + R * first[q], _mm512_castpd512_pd256(w[q]));
    _mm256_store_pd(out + R * (first[q] + 2), _mm512_extractf64x4_pd(w[q], 1));
  }
}

void PackImpl(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  std::size_t i = i0;
  const __m512d minus_one = _mm512_set1_pd(-1), zero = _mm512_setzero_pd();
  const __m128i fixed = _mm_set1_epi8(1);
  for (; i + 8 <= i1; i += 8) {
    const __mmask8 f = static_cast<__mmask8>(
        _mm_cmpeq_epi8_mask(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(s.kind + i)), fixed));
    const __m512d m = _mm512_mask_blend_pd(f, _mm512_loadu_pd(s.mass + i), minus_one);
    const __m512d first[8] = {_mm512_loadu_pd(s.x + i),  _mm512_loadu_pd(s.y + i),  _mm512_loadu_pd(s.z + i),
                              _mm512_loadu_pd(s.radius + i), _mm512_loadu_pd(s.vx + i),
                              _mm512_loadu_pd(s.vy + i), _mm512_loadu_pd(s.vz + i), m};
    const __m512d last[4] = {_mm512_loadu_pd(s.wx + i), _mm512_loadu_pd(s.wy + i), _mm512_loadu_pd(s.wz + i), zero};
    store_transposed(first, rec + R * i);
    store_transposed(last, rec + R * i + 8);
  }
  for (; i < i1; ++i) pack_one(s, i, rec + R * i);
}
#elif HWY_TARGET == HWY_AVX2
// c[0..4) hold one component each of four grains; grain k's four go to out + R k.
inline void store_transposed(const __m256d (&c)[4], real* out) {
  const __m256d t0 = _mm256_unpacklo_pd(c[0], c[1]), t1 = _mm256_unpackhi_pd(c[0], c[1]);
  const __m256d t2 = _mm256_unpacklo_pd(c[2], c[3]), t3 = _mm256_unpackhi_pd(c[2], c[3]);
  _mm256_store_pd(out, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_store_pd(out + R, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_store_pd(out + 2 * R, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_store_pd(out + 3 * R, _mm256_permute2f128_pd(t1, t3, 0x31));
}

void PackImpl(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  std::size_t i = i0;
  const __m256d minus_one = _mm256_set1_pd(-1), zero = _mm256_setzero_pd();
  for (; i + 4 <= i1; i += 4) {
    // The four kind bytes widened to a lane mask (all ones where fixed).
    int k4;
    std::memcpy(&k4, s.kind + i, sizeof k4);
    const __m256i k = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(k4));
    const __m256d f = _mm256_castsi256_pd(_mm256_cmpeq_epi64(k, _mm256_set1_epi64x(1)));
    const __m256d m = _mm256_blendv_pd(_mm256_loadu_pd(s.mass + i), minus_one, f);
    real* out = rec + R * i;
    store_transposed({_mm256_loadu_pd(s.x + i), _mm256_loadu_pd(s.y + i), _mm256_loadu_pd(s.z + i),
                      _mm256_loadu_pd(s.radius + i)}, out);
    store_transposed({_mm256_loadu_pd(s.vx + i), _mm256_loadu_pd(s.vy + i), _mm256_loadu_pd(s.vz + i), m}, out + 4);
    store_transposed({_mm256_loadu_pd(s.wx + i), _mm256_loadu_pd(s.wy + i), _mm256_loadu_pd(s.wz + i), zero}, out + 8);
  }
  for (; i < i1; ++i) pack_one(s, i, rec + R * i);
}
#else
void PackImpl(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  for (std::size_t i = i0; i < i1; ++i) pack_one(s, i, rec + R * i);
}
#endif

}  // namespace HWY_NAMESPACE
}  // namespace sandflow::dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sandflow::dem {
HWY_EXPORT(PackImpl);

void pack_records(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  HWY_DYNAMIC_DISPATCH(PackImpl)(s, i0, i1, rec);
}
}  // namespace sandflow::dem
#endif
