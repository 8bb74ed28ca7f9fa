// Compiled once per instruction set by Highway's foreach_target (this file includes itself), as
// the pair kernel; pack_records and advance_records dispatch to the best one the CPU supports.
#include "dem/simd_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/grain_records.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstring>

#include "dem/grain_records.hpp"
#include "dem/record_transpose-inl.hpp"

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
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2
#if HWY_TARGET == HWY_AVX2
// The masses of grains i..i+4, -1 where the kind byte says fixed.
inline __m256d mass_or_fixed(const RecordSource& s, std::size_t i) {
  int k4;
  std::memcpy(&k4, s.kind + i, sizeof k4);
  const __m256i k = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(k4));
  const __m256d f = _mm256_castsi256_pd(_mm256_cmpeq_epi64(k, _mm256_set1_epi64x(1)));
  return _mm256_blendv_pd(_mm256_loadu_pd(s.mass + i), _mm256_set1_pd(-1), f);
}
#else
// The masses of grains i..i+8, -1 where the kind byte says fixed.
inline __m512d mass_or_fixed(const RecordSource& s, std::size_t i) {
  const __mmask8 f = static_cast<__mmask8>(_mm_cmpeq_epi8_mask(
      _mm_loadl_epi64(reinterpret_cast<const __m128i*>(s.kind + i)), _mm_set1_epi8(1)));
  return _mm512_mask_blend_pd(f, _mm512_loadu_pd(s.mass + i), _mm512_set1_pd(-1));
}
#endif

// Each component loaded as a vector of eight (AVX-512) or four (AVX2) grains, and the vectors
// transposed into the records' quarters.
void PackImpl(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  const hn::ScalableTag<real> d;
  const std::size_t N = hn::Lanes(d);
  const auto zero = hn::Zero(d).raw;
  std::size_t i = i0;
  for (; i + N <= i1; i += N) {
    const auto ld = [&](const real* c) { return hn::LoadU(d, c + i).raw; };
    real* out = rec + R * i;
    const auto at = [&](std::size_t off) { return [=](int k) { return out + off + R * k; }; };
    store_quarters(ld(s.x), ld(s.y), ld(s.z), ld(s.radius), at(0));
    store_quarters(ld(s.vx), ld(s.vy), ld(s.vz), mass_or_fixed(s, i), at(4));
    store_quarters(ld(s.wx), ld(s.wy), ld(s.wz), zero, at(8));
  }
  for (; i < i1; ++i) pack_one(s, i, rec + R * i);
}
#else
void PackImpl(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  for (std::size_t i = i0; i < i1; ++i) pack_one(s, i, rec + R * i);
}
#endif

// One grain of advance_records, in the order of operations of System's close and kick_drift.
template <bool Rolling>
inline real advance_one(const RecordMotion& a, std::size_t i, const real* r, real* o) {
  const real h = 0.5 * a.dt;
  const real m = r[7], ri = r[3];
  const bool mobile = m >= 0;  // -1 marks a fixed grain
  const std::size_t k = i - a.first;
  const real Fx = mobile ? a.sum[0][k] + m * a.gx + a.fex[i] : 0;
  const real Fy = mobile ? a.sum[1][k] + m * a.gy + a.fey[i] : 0;
  const real Fz = mobile ? a.sum[2][k] + m * a.gz + a.fez[i] : 0;
  real Tx = -ri * a.sum[3][k] + a.tex[i], Ty = -ri * a.sum[4][k] + a.tey[i], Tz = -ri * a.sum[5][k] + a.tez[i];
  if constexpr (Rolling) { Tx += a.sum[6][k]; Ty += a.sum[7][k]; Tz += a.sum[8][k]; }
  Tx = mobile ? Tx : 0;
  Ty = mobile ? Ty : 0;
  Tz = mobile ? Tz : 0;
  const real ka = h * a.inv_m[i], kb = h * a.inv_i[i];
  real v[3] = {r[4] + ka * Fx, r[5] + ka * Fy, r[6] + ka * Fz};  // the closing half kick
  v[0] += ka * Fx; v[1] += ka * Fy; v[2] += ka * Fz;              // the opening one
  real w[3] = {r[8] + kb * Tx, r[9] + kb * Ty, r[10] + kb * Tz};
  w[0] += kb * Tx; w[1] += kb * Ty; w[2] += kb * Tz;
  const real X = r[0] + a.dt * v[0], Y = r[1] + a.dt * v[1], Z = r[2] + a.dt * v[2];
  const real out[R] = {X, Y, Z, ri, v[0], v[1], v[2], m, w[0], w[1], w[2], r[11]};
  for (std::size_t c = 0; c < R; ++c) o[c] = out[c];
  const real dx = X - a.rx[i], dy = Y - a.ry[i], dz = Z - a.rz[i];
  return dx * dx + dy * dy + dz * dz;
}

template <bool Rolling>
real AdvanceRun(const RecordMotion& a, std::size_t i0, std::size_t i1, const real* now, real* next) {
  std::size_t i = i0;
  real worst = 0;
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2
  // Whole vectors of grains, their records transposed to components and back.
  const hn::ScalableTag<real> d;
  using V = hn::Vec<decltype(d)>;
  const std::size_t N = hn::Lanes(d);
  const V zero = hn::Zero(d), h = hn::Set(d, 0.5 * a.dt), dt = hn::Set(d, a.dt);
  const V gx = hn::Set(d, a.gx), gy = hn::Set(d, a.gy), gz = hn::Set(d, a.gz);
  V far = zero;
  const auto ld = [&](const real* p) { return hn::LoadU(d, p + i); };
  const auto sum = [&](int c) { return hn::LoadU(d, a.sum[c] + (i - a.first)); };
  for (; i + N <= i1; i += N) {
    const real* from = now + R * i;
    real* to = next + R * i;
    const auto in = [&](std::size_t off) { return [=](int k) { return from + off + R * k; }; };
    const auto out = [&](std::size_t off) { return [=](int k) { return to + off + R * k; }; };
    V x, y, z, r, vx, vy, vz, m, wx, wy, wz, pad;
    load_quarters(in(0), x.raw, y.raw, z.raw, r.raw);
    load_quarters(in(4), vx.raw, vy.raw, vz.raw, m.raw);
    load_quarters(in(8), wx.raw, wy.raw, wz.raw, pad.raw);
    const auto mobile = m >= zero;
    const V Fx = hn::IfThenElseZero(mobile, hn::Add(hn::Add(sum(0), hn::Mul(m, gx)), ld(a.fex)));
    const V Fy = hn::IfThenElseZero(mobile, hn::Add(hn::Add(sum(1), hn::Mul(m, gy)), ld(a.fey)));
    const V Fz = hn::IfThenElseZero(mobile, hn::Add(hn::Add(sum(2), hn::Mul(m, gz)), ld(a.fez)));
    const V nr = hn::Neg(r);
    V Tx = hn::Add(hn::Mul(nr, sum(3)), ld(a.tex));
    V Ty = hn::Add(hn::Mul(nr, sum(4)), ld(a.tey));
    V Tz = hn::Add(hn::Mul(nr, sum(5)), ld(a.tez));
    if constexpr (Rolling) {
      Tx = hn::Add(Tx, sum(6));
      Ty = hn::Add(Ty, sum(7));
      Tz = hn::Add(Tz, sum(8));
    }
    Tx = hn::IfThenElseZero(mobile, Tx);
    Ty = hn::IfThenElseZero(mobile, Ty);
    Tz = hn::IfThenElseZero(mobile, Tz);
    const V ka = hn::Mul(h, ld(a.inv_m)), kb = hn::Mul(h, ld(a.inv_i));
    const V kx = hn::Mul(ka, Fx), ky = hn::Mul(ka, Fy), kz = hn::Mul(ka, Fz);
    vx = hn::Add(hn::Add(vx, kx), kx);
    vy = hn::Add(hn::Add(vy, ky), ky);
    vz = hn::Add(hn::Add(vz, kz), kz);
    const V lx = hn::Mul(kb, Tx), ly = hn::Mul(kb, Ty), lz = hn::Mul(kb, Tz);
    wx = hn::Add(hn::Add(wx, lx), lx);
    wy = hn::Add(hn::Add(wy, ly), ly);
    wz = hn::Add(hn::Add(wz, lz), lz);
    x = hn::Add(x, hn::Mul(dt, vx));
    y = hn::Add(y, hn::Mul(dt, vy));
    z = hn::Add(z, hn::Mul(dt, vz));
    const V dx = hn::Sub(x, ld(a.rx)), dy = hn::Sub(y, ld(a.ry)), dz = hn::Sub(z, ld(a.rz));
    far = hn::Max(far, hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz)));
    store_quarters(x.raw, y.raw, z.raw, r.raw, out(0));
    store_quarters(vx.raw, vy.raw, vz.raw, m.raw, out(4));
    store_quarters(wx.raw, wy.raw, wz.raw, pad.raw, out(8));
  }
  worst = hn::GetLane(hn::MaxOfLanes(d, far));
#endif
  for (; i < i1; ++i) worst = std::max(worst, advance_one<Rolling>(a, i, now + R * i, next + R * i));
  return worst;
}

real AdvanceImpl(const RecordMotion& a, std::size_t i0, std::size_t i1, const real* now, real* next) {
  return a.sum[6] ? AdvanceRun<true>(a, i0, i1, now, next) : AdvanceRun<false>(a, i0, i1, now, next);
}

}  // namespace HWY_NAMESPACE
}  // namespace sandflow::dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sandflow::dem {
HWY_EXPORT(PackImpl);
HWY_EXPORT(AdvanceImpl);

void pack_records(const RecordSource& s, std::size_t i0, std::size_t i1, real* rec) {
  HWY_DYNAMIC_DISPATCH(PackImpl)(s, i0, i1, rec);
}

real advance_records(const RecordMotion& m, std::size_t i0, std::size_t i1, const real* now, real* next) {
  return HWY_DYNAMIC_DISPATCH(AdvanceImpl)(m, i0, i1, now, next);
}
}  // namespace sandflow::dem
#endif
