// Compiled once per instruction set (simd_targets.hpp) by Highway's foreach_target (this file
// includes itself); pair_pass dispatches to the best one the CPU supports.
#include "dem/simd_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/pair_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "dem/grain_records.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/record_transpose-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace sandflow::dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Rows ahead whose neighbours' records are prefetched, so that a miss to memory has the law of
// several rows to hide behind: on the 81,920-grain bed 2, 4 and 6 rows gave 1.29e7, 1.43e7 and
// 1.44e7 particle-steps/s (one core, 2026-12-24); the 20,480-grain bed does not notice.
constexpr std::size_t prefetch_rows = 6;

// Components off .. off+Count-1 (Count <= 4, off a multiple of 4) of the records of the grains
// j[0 .. lanes), one vector per component: with AVX-512 and AVX2 the records' quarters loaded
// whole and transposed (record_transpose-inl.hpp; eight loads and eight shuffles where four
// gathers would issue 32 element loads), elsewhere gathered at jr (12 j, where the records
// start). The values, and so the bits, are the same either way.
template <int Count, class D, class VI>
HWY_INLINE void columns(D d, const real* rec, const std::uint32_t* j, VI jr, std::size_t off,
                         hn::Vec<D>& c0, hn::Vec<D>& c1, hn::Vec<D>& c2, hn::Vec<D>& c3) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL || HWY_TARGET == HWY_AVX2
  (void)d;
  (void)jr;
  load_quarters([&](int k) { return rec + record_reals * j[k] + off; }, c0.raw, c1.raw, c2.raw, c3.raw);
#else
  (void)j;
  c0 = hn::GatherIndex(d, rec + off + 0, jr);
  c1 = hn::GatherIndex(d, rec + off + 1, jr);
  if constexpr (Count > 2) c2 = hn::GatherIndex(d, rec + off + 2, jr);
  if constexpr (Count > 3) c3 = hn::GatherIndex(d, rec + off + 3, jr);
#endif
}

template <ContactModel Law, bool Rolling, bool Update, bool Multi, bool Uniform = false>
PairTally run(const PairPass& a, std::size_t g0, std::size_t g1) {
  constexpr bool Lammps = Law == ContactModel::lammps_hooke_history;
  constexpr bool Hertz = Law == ContactModel::hertz_mindlin;
  static_assert(!(Hertz && Uniform), "Hertz-Mindlin's eta_n depends on the overlap");
  static_assert(!(Lammps && Rolling), "the LAMMPS law has no rolling resistance");
  constexpr std::size_t hc = Rolling ? 6 : 3;  // spring components per slot
  const hn::ScalableTag<real> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::Rebind<std::int32_t, decltype(d)> di32;
  using V = hn::Vec<decltype(d)>;
  const std::size_t N = hn::Lanes(d);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const V half = hn::Set(d, 0.5), c375 = hn::Set(d, 0.375), qmax = hn::Set(d, 1e-4);
  const V Lx = hn::Set(d, a.Lx), iLx = hn::Set(d, a.iLx), Lz = hn::Set(d, a.Lz), iLz = hn::Set(d, a.iLz);
  const V dt = hn::Set(d, a.dt);
  V kn = hn::Set(d, a.k_n[0]), kt = hn::Set(d, a.k_t[0]), mu = hn::Set(d, a.friction[0]);
  V td = hn::Set(d, a.tangential_damping[0]), g2 = hn::Set(d, a.damping2[0]);
  const V em = hn::Set(d, Uniform ? a.eta_mobile[0] : 0), ef = hn::Set(d, Uniform ? a.eta_fixed[0] : 0);
  V mur = hn::Set(d, Rolling ? a.rolling_friction[0] : 0), etar = hn::Set(d, Rolling ? a.rolling_damping[0] : 0);
  const V c225 = hn::Set(d, 2.25), c14 = hn::Set(d, 1.4), two = hn::Set(d, 2.0);
  // A grain's record (grain_records.hpp): x y z r at 0, v and the mass at 4, w at 8.
  real* hx_ = a.hist;
  real* hy_ = a.hist + a.slots;
  real* hz_ = a.hist + 2 * a.slots;
  V contacts = zero, worst = zero;
  const auto last = hn::Set(di, static_cast<std::int64_t>(a.grains) - 1);

  for (std::size_t g = g0; g < g1; ++g) {
    if (a.skip && a.skip[g]) continue;
    const std::size_t i0 = g * N;
    // The grains of the group (the last group's missing lanes read the last grain, with no
    // neighbours); their records once, for every slot of the row.
    const auto vi = hn::Min(hn::Iota(di, static_cast<std::int64_t>(i0)), last);
    const auto len = hn::PromoteTo(di, hn::LoadU(di32, reinterpret_cast<const std::int32_t*>(a.length + i0)));
    const auto i_rec = hn::Add(hn::ShiftLeft<3>(vi), hn::ShiftLeft<2>(vi));  // 12 i: where the records start
    std::uint32_t own[hn::MaxLanes(d)];
    for (std::size_t k = 0; k < N; ++k) own[k] = static_cast<std::uint32_t>(std::min(i0 + k, a.grains - 1));
    V xi, yi, zi, ri, vxi, vyi, vzi, mi, wxi, wyi, wzi, unused = zero;
    columns<4>(d, a.rec, own, i_rec, 0, xi, yi, zi, ri);
    columns<4>(d, a.rec, own, i_rec, 4, vxi, vyi, vzi, mi);
    columns<3>(d, a.rec, own, i_rec, 8, wxi, wyi, wzi, unused);
    const V oxi = hn::Mul(ri, wxi), oyi = hn::Mul(ri, wyi), ozi = hn::Mul(ri, wzi);  // r w
    V F0 = zero, F1 = zero, F2 = zero, C0 = zero, C1 = zero, C2 = zero, M0 = zero, M1 = zero, M2 = zero;
    V worst_delta = zero, worst_rs = one, touching = zero;

    const std::size_t rows = a.group_length[g];
    for (std::size_t m = 0; m < rows; ++m) {
      const std::size_t s = a.group_start[g] + m * N;
      // The records (both lines) of the neighbours prefetch_rows rows ahead, in this group or
      // the next, so that their cache misses overlap this row's law.
      if (s + (prefetch_rows + 1) * N <= a.slots) {
        const std::uint32_t* ahead = a.nbr + s + prefetch_rows * N;
        for (std::size_t k = 0; k < N; ++k) {
          __builtin_prefetch(a.rec + record_reals * ahead[k]);
          __builtin_prefetch(a.rec + record_reals * ahead[k] + record_reals - 1);
        }
      }
      const auto vj = hn::PromoteTo(di, hn::LoadU(di32, reinterpret_cast<const std::int32_t*>(a.nbr + s)));
      const auto active = hn::RebindMask(d, hn::Lt(hn::Set(di, static_cast<std::int64_t>(m)), len));
      const auto j_rec = hn::Add(hn::ShiftLeft<3>(vj), hn::ShiftLeft<2>(vj));
      V xj, yj, zj, rj;
      columns<4>(d, a.rec, a.nbr + s, j_rec, 0, xj, yj, zj, rj);
      V dx = hn::Sub(xi, xj);
      const V dy = hn::Sub(yi, yj);
      V dz = hn::Sub(zi, zj);
      dx = hn::Sub(dx, hn::Mul(Lx, hn::Round(hn::Mul(dx, iLx))));  // minimum image
      dz = hn::Sub(dz, hn::Mul(Lz, hn::Round(hn::Mul(dz, iLz))));
      const V rs = hn::Add(ri, rj);
      const V d2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
      const auto touch = hn::And(hn::Lt(d2, hn::Mul(rs, rs)), active);
      std::uint8_t& sprung = a.row_springs[s / N];
      if (hn::AllFalse(d, touch)) {
        if constexpr (Update) {  // open contacts forget their springs (once: then they stay 0)
          if (sprung) {
            for (std::size_t c = 0; c < hc; ++c) hn::StoreU(zero, d, a.hist + c * a.slots + s);
            sprung = 0;
          }
        }
        continue;
      }
      if constexpr (Update) if (!sprung) sprung = 1;

      // The law, lane by lane as contact_force: normal n from j to i, overlap delta.
      const V dist = hn::Sqrt(d2);
      const V inv = hn::Div(one, dist);
      const V nx = hn::Mul(dx, inv), ny = hn::Mul(dy, inv), nz = hn::Mul(dz, inv);
      const V delta = hn::Sub(rs, dist);
      V vxj, vyj, vzj, mj, wxj, wyj, wzj, unused_j = zero;
      columns<4>(d, a.rec, a.nbr + s, j_rec, 4, vxj, vyj, vzj, mj);
      columns<3>(d, a.rec, a.nbr + s, j_rec, 8, wxj, wyj, wzj, unused_j);
      const V oxj = hn::Mul(rj, wxj), oyj = hn::Mul(rj, wyj), ozj = hn::Mul(rj, wzj);
      const V vx = hn::Sub(vxi, vxj);
      const V vy = hn::Sub(vyi, vyj);
      const V vz = hn::Sub(vzi, vzj);
      const V ox = hn::Add(oxi, oxj);
      const V oy = hn::Add(oyi, oyj);
      const V oz = hn::Add(ozi, ozj);
      if constexpr (Multi) {
        const auto t = hn::PromoteTo(di, hn::LoadU(di32, reinterpret_cast<const std::int32_t*>(a.type + s)));
        kn = hn::GatherIndex(d, a.k_n, t);
        kt = hn::GatherIndex(d, a.k_t, t);
        mu = hn::GatherIndex(d, a.friction, t);
        td = hn::GatherIndex(d, a.tangential_damping, t);
        g2 = hn::GatherIndex(d, a.damping2, t);
        if constexpr (Rolling) {
          mur = hn::GatherIndex(d, a.rolling_friction, t);
          etar = hn::GatherIndex(d, a.rolling_damping, t);
        }
      }
      // contact_coef: Hertz-Mindlin scales both stiffnesses by the contact radius
      // a = sqrt(R* delta), R* = r_i r_j / (r_i + r_j) (NaN in lanes out of contact: masked).
      V knc = kn, ktc = kt;
      if constexpr (Hertz) {
        const V ca = hn::Sqrt(hn::Mul(hn::Div(hn::Mul(ri, rj), rs), delta));
        knc = hn::Mul(kn, ca);
        ktc = hn::Mul(kt, ca);
      }
      // eta_n as contact_coef from the effective mass, in its order of operations; with
      // equal mobile grains its two values (against a mobile and a fixed grain), computed so.
      const auto fixed_j = hn::Lt(mj, zero);
      V eta_n;
      if constexpr (Uniform) {
        eta_n = hn::IfThenElse(fixed_j, ef, em);
        if constexpr (Multi) {
          const auto t = hn::PromoteTo(di, hn::LoadU(di32, reinterpret_cast<const std::int32_t*>(a.type + s)));
          eta_n = hn::IfThenElse(fixed_j, hn::GatherIndex(d, a.eta_fixed, t), hn::GatherIndex(d, a.eta_mobile, t));
        }
      } else {
        const V me = hn::IfThenElse(fixed_j, mi, hn::Div(hn::Mul(mi, mj), hn::Add(mi, mj)));
        eta_n = hn::Mul(g2, hn::Sqrt(hn::Mul(me, knc)));
      }
      const V eta_t = hn::Mul(td, eta_n);

      const V vn = hn::Add(hn::Add(hn::Mul(vx, nx), hn::Mul(vy, ny)), hn::Mul(vz, nz));
      const V vcx = hn::Add(vx, hn::Sub(hn::Mul(ny, oz), hn::Mul(nz, oy)));
      const V vcy = hn::Add(vy, hn::Sub(hn::Mul(nz, ox), hn::Mul(nx, oz)));
      const V vcz = hn::Add(vz, hn::Sub(hn::Mul(nx, oy), hn::Mul(ny, ox)));
      const V vtx = hn::Sub(vcx, hn::Mul(vn, nx));
      const V vty = hn::Sub(vcy, hn::Mul(vn, ny));
      const V vtz = hn::Sub(vcz, hn::Mul(vn, nz));
      V hx = hn::LoadU(d, hx_ + s), hy = hn::LoadU(d, hy_ + s), hz = hn::LoadU(d, hz_ + s);
      V fn, ftx, fty, ftz;
      // Both laws: the spring stretched by v_t dt, and F_t = -(k_t xi_t + eta_t v_t).
      const auto advance_spring = [&] {
        hx = hn::Add(hx, hn::Mul(vtx, dt));
        hy = hn::Add(hy, hn::Mul(vty, dt));
        hz = hn::Add(hz, hn::Mul(vtz, dt));
      };
      const auto spring_dashpot = [&] {
        ftx = hn::Neg(hn::Add(hn::Mul(ktc, hx), hn::Mul(eta_t, vtx)));
        fty = hn::Neg(hn::Add(hn::Mul(ktc, hy), hn::Mul(eta_t, vty)));
        ftz = hn::Neg(hn::Add(hn::Mul(ktc, hz), hn::Mul(eta_t, vtz)));
      };
      if constexpr (!Lammps) {  // contact_force
        fn = hn::Max(hn::Sub(hn::Mul(knc, delta), hn::Mul(eta_n, vn)), zero);
        // Tangential spring, rotated into the current tangent plane at constant length.
        {
          const V hn_ = hn::Add(hn::Add(hn::Mul(hx, nx), hn::Mul(hy, ny)), hn::Mul(hz, nz));
          const V old2 = hn::Add(hn::Add(hn::Mul(hx, hx), hn::Mul(hy, hy)), hn::Mul(hz, hz));
          const V q = hn::Div(hn::Mul(hn_, hn_), old2);
          const V px = hn::Sub(hx, hn::Mul(hn_, nx));
          const V py = hn::Sub(hy, hn::Mul(hn_, ny));
          const V pz = hn::Sub(hz, hn::Mul(hn_, nz));
          const V new2 = hn::Add(hn::Add(hn::Mul(px, px), hn::Mul(py, py)), hn::Mul(pz, pz));
          V sc = hn::Add(one, hn::Mul(q, hn::Add(half, hn::Mul(c375, q))));
          const auto far = hn::And(hn::Ge(q, qmax), touch);
          if (!hn::AllFalse(d, far)) {  // rare: a spring far off the tangent plane
            const V exact = hn::IfThenElseZero(hn::Gt(new2, zero), hn::Sqrt(hn::Div(old2, new2)));
            sc = hn::IfThenElse(hn::Lt(q, qmax), sc, exact);
          }
          const auto rotate = hn::Ne(hn_, zero);
          hx = hn::IfThenElse(rotate, hn::Mul(px, sc), hx);
          hy = hn::IfThenElse(rotate, hn::Mul(py, sc), hy);
          hz = hn::IfThenElse(rotate, hn::Mul(pz, sc), hz);
        }
        if constexpr (Update) advance_spring();
        spring_dashpot();
        // Coulomb limit: scale F_t to mu F_n and reset the spring to match it.
        {
          const V ft2 = hn::Add(hn::Add(hn::Mul(ftx, ftx), hn::Mul(fty, fty)), hn::Mul(ftz, ftz));
          const V fmax = hn::Mul(mu, fn);
          const auto slide = hn::And(hn::Gt(ft2, hn::Mul(fmax, fmax)), touch);
          if (!hn::AllFalse(d, slide)) {
            const V sc = hn::IfThenElseZero(hn::Gt(ft2, zero), hn::Div(fmax, hn::Sqrt(ft2)));
            const V sx = hn::Mul(ftx, sc), sy = hn::Mul(fty, sc), sz = hn::Mul(ftz, sc);
            const V ik = hn::Div(one, ktc);
            hx = hn::IfThenElse(slide, hn::Mul(hn::Neg(hn::Add(sx, hn::Mul(eta_t, vtx))), ik), hx);
            hy = hn::IfThenElse(slide, hn::Mul(hn::Neg(hn::Add(sy, hn::Mul(eta_t, vty))), ik), hy);
            hz = hn::IfThenElse(slide, hn::Mul(hn::Neg(hn::Add(sz, hn::Mul(eta_t, vtz))), ik), hz);
            ftx = hn::IfThenElse(slide, sx, ftx);
            fty = hn::IfThenElse(slide, sy, fty);
            ftz = hn::IfThenElse(slide, sz, ftz);
          }
        }
      } else {  // lammps_hooke_history_force
        fn = hn::Sub(hn::Mul(knc, delta), hn::Mul(eta_n, vn));
        if constexpr (Update) advance_spring();
        const V h2 = hn::Add(hn::Add(hn::Mul(hx, hx), hn::Mul(hy, hy)), hn::Mul(hz, hz));
        if constexpr (Update) {  // projected onto the tangent plane, length not restored
          const V hn_ = hn::Add(hn::Add(hn::Mul(hx, nx), hn::Mul(hy, ny)), hn::Mul(hz, nz));
          hx = hn::Sub(hx, hn::Mul(hn_, nx));
          hy = hn::Sub(hy, hn::Mul(hn_, ny));
          hz = hn::Sub(hz, hn::Mul(hn_, nz));
        }
        spring_dashpot();
        const V ft2 = hn::Add(hn::Add(hn::Mul(ftx, ftx), hn::Mul(fty, fty)), hn::Mul(ftz, ftz));
        const V fmax = hn::Mul(mu, hn::Abs(fn));
        const auto slide = hn::And(hn::Gt(ft2, hn::Mul(fmax, fmax)), touch);
        if (!hn::AllFalse(d, slide)) {  // Coulomb on |F_n|; no spring: no tangential force
          const V sc = hn::Div(fmax, hn::Sqrt(ft2));
          const auto spring = hn::Gt(h2, zero);
          const auto reset = hn::And(slide, spring);
          const V dx_ = hn::Div(hn::Mul(eta_t, vtx), ktc);
          const V dy_ = hn::Div(hn::Mul(eta_t, vty), ktc);
          const V dz_ = hn::Div(hn::Mul(eta_t, vtz), ktc);
          hx = hn::IfThenElse(reset, hn::Sub(hn::Mul(sc, hn::Add(hx, dx_)), dx_), hx);
          hy = hn::IfThenElse(reset, hn::Sub(hn::Mul(sc, hn::Add(hy, dy_)), dy_), hy);
          hz = hn::IfThenElse(reset, hn::Sub(hn::Mul(sc, hn::Add(hz, dz_)), dz_), hz);
          ftx = hn::IfThenElse(slide, hn::IfThenElseZero(spring, hn::Mul(ftx, sc)), ftx);
          fty = hn::IfThenElse(slide, hn::IfThenElseZero(spring, hn::Mul(fty, sc)), fty);
          ftz = hn::IfThenElse(slide, hn::IfThenElseZero(spring, hn::Mul(ftz, sc)), ftz);
        }
      }
      if constexpr (Update) {  // an open contact forgets its spring
        hn::StoreU(hn::IfThenElseZero(touch, hx), d, hx_ + s);
        hn::StoreU(hn::IfThenElseZero(touch, hy), d, hy_ + s);
        hn::StoreU(hn::IfThenElseZero(touch, hz), d, hz_ + s);
      }
      if constexpr (Rolling) {  // rolling_torque with rolling_coef, lane by lane
        const V reff = hn::Div(hn::Mul(ri, rj), rs);
        const V kr = hn::Mul(hn::Mul(hn::Mul(hn::Mul(hn::Mul(c225, mur), mur), reff), reff), knc);
        const V mmax = hn::Mul(hn::Mul(mur, reff), fn);
        // 1/I_r = 1/(7/5 m_i r_i^2) + 1/(7/5 m_j r_j^2); a fixed grain does not turn.
        const V ii = hn::Mul(hn::Mul(c14, mi), hn::Mul(ri, ri));
        const V ij = hn::Mul(hn::Mul(c14, mj), hn::Mul(rj, rj));
        const V ir = hn::IfThenElse(fixed_j, ii, hn::Div(hn::Mul(ii, ij), hn::Add(ii, ij)));
        const V cr = hn::Mul(hn::Mul(etar, two), hn::Sqrt(hn::Mul(ir, kr)));
        const V wx = hn::Sub(wxi, wxj);
        const V wy = hn::Sub(wyi, wyj);
        const V wz = hn::Sub(wzi, wzj);
        const V wn = hn::Add(hn::Add(hn::Mul(wx, nx), hn::Mul(wy, ny)), hn::Mul(wz, nz));
        const V wtx = hn::Sub(wx, hn::Mul(wn, nx));
        const V wty = hn::Sub(wy, hn::Mul(wn, ny));
        const V wtz = hn::Sub(wz, hn::Mul(wn, nz));
        real* rx_ = a.hist + 3 * a.slots;
        real* ry_ = a.hist + 4 * a.slots;
        real* rz_ = a.hist + 5 * a.slots;
        V px = hn::LoadU(d, rx_ + s), py = hn::LoadU(d, ry_ + s), pz = hn::LoadU(d, rz_ + s);
        {  // into the current tangent plane at constant length
          const V pn = hn::Add(hn::Add(hn::Mul(px, nx), hn::Mul(py, ny)), hn::Mul(pz, nz));
          const V old2 = hn::Add(hn::Add(hn::Mul(px, px), hn::Mul(py, py)), hn::Mul(pz, pz));
          const V qx = hn::Sub(px, hn::Mul(pn, nx));
          const V qy = hn::Sub(py, hn::Mul(pn, ny));
          const V qz = hn::Sub(pz, hn::Mul(pn, nz));
          const V new2 = hn::Add(hn::Add(hn::Mul(qx, qx), hn::Mul(qy, qy)), hn::Mul(qz, qz));
          const V sc = hn::IfThenElseZero(hn::Gt(new2, zero), hn::Sqrt(hn::Div(old2, new2)));
          const auto rotate = hn::Ne(pn, zero);
          px = hn::IfThenElse(rotate, hn::Mul(qx, sc), px);
          py = hn::IfThenElse(rotate, hn::Mul(qy, sc), py);
          pz = hn::IfThenElse(rotate, hn::Mul(qz, sc), pz);
        }
        if constexpr (Update) {
          px = hn::Add(px, hn::Mul(wtx, dt));
          py = hn::Add(py, hn::Mul(wty, dt));
          pz = hn::Add(pz, hn::Mul(wtz, dt));
        }
        V mx = hn::Neg(hn::Add(hn::Mul(kr, px), hn::Mul(cr, wtx)));
        V my = hn::Neg(hn::Add(hn::Mul(kr, py), hn::Mul(cr, wty)));
        V mz = hn::Neg(hn::Add(hn::Mul(kr, pz), hn::Mul(cr, wtz)));
        const V m2 = hn::Add(hn::Add(hn::Mul(mx, mx), hn::Mul(my, my)), hn::Mul(mz, mz));
        const auto limit = hn::And(hn::Gt(m2, hn::Mul(mmax, mmax)), touch);
        if (!hn::AllFalse(d, limit)) {  // held at mu_r R* F_n, the spring reset to match
          const V sc = hn::Div(mmax, hn::Sqrt(m2));
          const V sx = hn::Mul(mx, sc), sy = hn::Mul(my, sc), sz = hn::Mul(mz, sc);
          const V ik = hn::IfThenElseZero(hn::Gt(kr, zero), hn::Div(one, kr));
          px = hn::IfThenElse(limit, hn::Mul(hn::Neg(hn::Add(sx, hn::Mul(cr, wtx))), ik), px);
          py = hn::IfThenElse(limit, hn::Mul(hn::Neg(hn::Add(sy, hn::Mul(cr, wty))), ik), py);
          pz = hn::IfThenElse(limit, hn::Mul(hn::Neg(hn::Add(sz, hn::Mul(cr, wtz))), ik), pz);
          mx = hn::IfThenElse(limit, sx, mx);
          my = hn::IfThenElse(limit, sy, my);
          mz = hn::IfThenElse(limit, sz, mz);
        }
        if constexpr (Update) {
          hn::StoreU(hn::IfThenElseZero(touch, px), d, rx_ + s);
          hn::StoreU(hn::IfThenElseZero(touch, py), d, ry_ + s);
          hn::StoreU(hn::IfThenElseZero(touch, pz), d, rz_ + s);
        }
        M0 = hn::Add(M0, hn::IfThenElseZero(touch, mx));
        M1 = hn::Add(M1, hn::IfThenElseZero(touch, my));
        M2 = hn::Add(M2, hn::IfThenElseZero(touch, mz));
      }
      F0 = hn::Add(F0, hn::IfThenElseZero(touch, hn::Add(hn::Mul(fn, nx), ftx)));
      F1 = hn::Add(F1, hn::IfThenElseZero(touch, hn::Add(hn::Mul(fn, ny), fty)));
      F2 = hn::Add(F2, hn::IfThenElseZero(touch, hn::Add(hn::Mul(fn, nz), ftz)));
      C0 = hn::Add(C0, hn::IfThenElseZero(touch, hn::Sub(hn::Mul(ny, ftz), hn::Mul(nz, fty))));
      C1 = hn::Add(C1, hn::IfThenElseZero(touch, hn::Sub(hn::Mul(nz, ftx), hn::Mul(nx, ftz))));
      C2 = hn::Add(C2, hn::IfThenElseZero(touch, hn::Sub(hn::Mul(nx, fty), hn::Mul(ny, ftx))));
      touching = hn::Add(touching, hn::IfThenElseZero(touch, hn::IfThenElse(fixed_j, one, half)));
      // The largest delta / rs per lane, compared by cross-multiplication (no division per
      // slot); the ratio itself once per group.
      const auto deeper = hn::And(hn::Gt(hn::Mul(delta, worst_rs), hn::Mul(worst_delta, rs)), touch);
      worst_delta = hn::IfThenElse(deeper, delta, worst_delta);
      worst_rs = hn::IfThenElse(deeper, rs, worst_rs);
    }
    // Sums of halves and ones: exact in any order, so the tally per group changes no bits.
    const V group_worst = hn::Div(worst_delta, worst_rs);
    worst = hn::Max(worst, group_worst);
    contacts = hn::Add(contacts, touching);
    if (a.group_contacts) {
      a.group_contacts[g] = hn::GetLane(hn::SumOfLanes(d, touching));
      a.group_overlap[g] = hn::GetLane(hn::MaxOfLanes(d, group_worst));
    }
    real* f = a.force + (i0 - a.first);
    hn::StoreU(F0, d, f);
    hn::StoreU(F1, d, f + a.stride);
    hn::StoreU(F2, d, f + 2 * a.stride);
    hn::StoreU(C0, d, f + 3 * a.stride);
    hn::StoreU(C1, d, f + 4 * a.stride);
    hn::StoreU(C2, d, f + 5 * a.stride);
    if constexpr (Rolling) {
      hn::StoreU(M0, d, f + 6 * a.stride);
      hn::StoreU(M1, d, f + 7 * a.stride);
      hn::StoreU(M2, d, f + 8 * a.stride);
    }
  }
  PairTally tally;
  tally.contacts = hn::GetLane(hn::SumOfLanes(d, contacts));
  tally.worst_overlap = hn::GetLane(hn::MaxOfLanes(d, worst));
  return tally;
}

// The pass's runtime choices (law, rolling resistance, update, several materials, equal grains) as template
// arguments, so that no branch inside the slot loop depends on them.
template <ContactModel Law, bool... Chosen, class... Rest>
PairTally choose(const PairPass& a, std::size_t g0, std::size_t g1, bool next, Rest... rest) {
  if constexpr (sizeof...(Rest) == 0)
    return next ? run<Law, Chosen..., true>(a, g0, g1) : run<Law, Chosen..., false>(a, g0, g1);
  else
    return next ? choose<Law, Chosen..., true>(a, g0, g1, rest...)
                : choose<Law, Chosen..., false>(a, g0, g1, rest...);
}

PairTally PairPassImpl(const PairPass& a, std::size_t g0, std::size_t g1) {
  const bool multi = a.type != nullptr, uniform = a.eta_mobile != nullptr;
  const bool rolling = a.rolling_friction != nullptr;
  switch (a.law) {
    case ContactModel::clamped:
      return choose<ContactModel::clamped>(a, g0, g1, rolling, a.update, multi, uniform);
    case ContactModel::lammps_hooke_history:
      return choose<ContactModel::lammps_hooke_history, false>(a, g0, g1, a.update, multi, uniform);
    case ContactModel::hertz_mindlin: break;
  }
  return choose<ContactModel::hertz_mindlin>(a, g0, g1, rolling, a.update, multi);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }
std::size_t LaneCount() { return hn::Lanes(hn::ScalableTag<real>()); }

}  // namespace HWY_NAMESPACE
}  // namespace sandflow::dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sandflow::dem {
HWY_EXPORT(PairPassImpl);
HWY_EXPORT(TargetName);
HWY_EXPORT(LaneCount);

PairTally pair_pass(const PairPass& a, std::size_t g0, std::size_t g1) {
  return HWY_DYNAMIC_DISPATCH(PairPassImpl)(a, g0, g1);
}

std::size_t pair_pass_lanes() { return HWY_DYNAMIC_DISPATCH(LaneCount)(); }

std::vector<std::string> pair_pass_targets() {
  hwy::SetSupportedTargetsForTest(0);
  std::vector<std::string> out;
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets()) out.emplace_back(hwy::TargetName(t));
  return out;
}

void use_pair_pass_target(int index) {
  hwy::SetSupportedTargetsForTest(0);
  if (index < 0) return;
  const auto all = hwy::SupportedAndGeneratedTargets();
  hwy::SetSupportedTargetsForTest(all.at(static_cast<std::size_t>(index)));
}

const char* pair_pass_target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }
}  // namespace sandflow::dem
#endif
