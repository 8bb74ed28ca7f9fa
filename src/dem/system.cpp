// The DEM step (velocity Verlet, Sun et al. eqs. 1-2) and its forces: the grain-grain pass of
// the vector kernel, the walls, gravity and the external (fluid) force; the diagnostics.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/contact.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/grain_records.hpp"

namespace sandflow::dem {

int System::threads() const {
  // A parallel region costs microseconds (much more on a loaded machine): by default small
  // systems run on one thread. The results do not depend on it.
  if (threads_ > 0) return threads_;
  return p_.size() < 2048 ? 1 : omp_get_max_threads();
}

void System::init() {
  if (!(prm_.dt > 0)) throw InputError("[dem] dt must be > 0");
  setup_derived();
  check_time_step();
  rebuild(prm_.sort_interval > 0, true);
  pack_owned();
  pack_ghosts();
  compute_forces(false, Closing::no_kick);
}

System::Spring System::spring(std::size_t s) const {
  const std::size_t k = nl_.slots();
  Spring h{};
  for (std::size_t c = 0; c < hc_; ++c) h[c] = hist_[c * k + s];
  return h;
}

void System::set_spring(std::size_t s, const Spring& h) {
  const std::size_t k = nl_.slots();
  for (std::size_t c = 0; c < hc_; ++c) hist_[c * k + s] = h[c];
  row_springs_[s / nl_.lanes()] = 1;
}

namespace {
RecordSource record_source(const Particles& q) {
  return RecordSource{q.x.data(),  q.y.data(),  q.z.data(),  q.radius.data(),
                      q.vx.data(), q.vy.data(), q.vz.data(), q.mass.data(),
                      q.wx.data(), q.wy.data(), q.wz.data(), q.kind.data()};
}
}  // namespace

void System::pack_owned() {
  // What the pair loop reads of a grain, in one record of 96 bytes, so that a neighbour costs
  // two lines, not ten arrays: position and radius, velocity and the mass (the kernel derives
  // eta_n from the pair's masses; a fixed grain's is stored as -1, it counts as infinitely
  // heavy), then w. The ghosts' records follow the owned grains'.
  static_assert(static_cast<int>(Kind::fixed) == 1, "pack_records marks kind 1 fixed");
  const std::size_t n = p_.size();
  rec_.resize(n + ghosts_.size());
  rec_next_.resize(rec_.size());
  real* R = reinterpret_cast<real*>(rec_.data());
  const RecordSource own = record_source(p_);
  constexpr std::size_t block = 1024;  // grains per call
#pragma omp parallel for schedule(static) num_threads(threads())
  for (std::size_t b = 0; b < n; b += block) pack_records(own, b, std::min(n, b + block), R);
}

void System::pack_ghosts() {
  real* R = reinterpret_cast<real*>(rec_.data()) + record_reals * p_.size();
  pack_records(record_source(ghosts_), 0, ghosts_.size(), R);
}

void System::unpack_motion() {
  Particles& p = p_;
  const GrainRecord* R = rec_.data();
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads())
  for (long i = 0; i < n; ++i) {
    const real* r = R[i].v;
    p.x[i] = r[0], p.y[i] = r[1], p.z[i] = r[2];
    p.vx[i] = r[4], p.vy[i] = r[5], p.vz[i] = r[6];
    p.wx[i] = r[8], p.wy[i] = r[9], p.wz[i] = r[10];
  }
}

template <ContactModel M, bool Update, bool Rolling>
void System::wall_forces(std::size_t i0, std::size_t i1, real* sums, std::size_t span, real& nc,
                         real& maxov) {
  // Only the grains of [i0, i1) that can reach a wall before the next rebuild (wall_near_, in
  // grain order), added to their sums (component c of grain i at sums[c span + i - i0]).
  const GrainRecord* __restrict R = rec_.data();
  const Particles& p = p_;
  const PairCoefficients* pc = mat_.pairs().data();
  const std::size_t nw = walls_.size(), nmat = mat_.size();
  const Wall* walls = walls_.data();
  real* __restrict whist = wall_hist_.data();
  const real dt = prm_.dt;
  const auto q0 = std::lower_bound(wall_near_.begin(), wall_near_.end(), i0);
  const auto q1 = std::lower_bound(q0, wall_near_.end(), i1);
  for (auto q = q0; q != q1; ++q) {
    const std::size_t i = *q;
    const real ri = R[i].v[3];
    for (std::size_t w = 0; w < nw; ++w) {
      const Wall& W = walls[w];
      const real pos = R[i].v[W.axis];
      const real delta = ri - W.normal * (pos - W.position);
      real* h = whist + hc_ * (nw * i + w);
      if (delta <= 0) {
        if constexpr (Update) std::fill_n(h, hc_, real(0));
        continue;
      }
      // The wall is of the grain's own material, flat and infinitely heavy: m_eff = m_i,
      // r_eff = r_i.
      const std::size_t mi = p.material[i];
      const PairCoefficients& c = pc[mi * nmat + mi];
      const ContactCoef k = contact_coef<M>(model_normal_stiffness(M, c), model_tangential_stiffness(M, c),
                                            c.friction, model_damping_factor(M, c),
                                            c.tangential_damping, p.mass[i], ri, delta);
      const real nx = W.axis == 0 ? W.normal : 0, ny = W.axis == 1 ? W.normal : 0,
                 nz = W.axis == 2 ? W.normal : 0;
      real o[6];
      const real* v = R[i].v;
      contact_law<M, Update>(nx, ny, nz, delta, v[4], v[5], v[6], ri * v[8], ri * v[9], ri * v[10], k, dt, h, o);
      real* sum = sums + (i - i0);
      for (int c6 = 0; c6 < 6; ++c6) sum[c6 * span] += o[c6];
      if constexpr (Rolling) {
        // Against a wall: R* = r_i, I_r = 7/5 m_i r_i^2 (the wall does not turn).
        const real fn = o[0] * nx + o[1] * ny + o[2] * nz;
        const RollingCoef rk = rolling_coef(k.k_n, c.rolling_friction, c.rolling_damping, ri,
                                            fn, 1.4 * p.mass[i] * ri * ri);
        real mr[3];
        rolling_torque<Update>(nx, ny, nz, v[8], v[9], v[10], rk, dt, h + 3, mr);
        for (int c3 = 0; c3 < 3; ++c3) sum[(6 + c3) * span] += mr[c3];
      }
      ++nc;
      maxov = std::max(maxov, delta / (2 * ri));
    }
  }
}

template <bool Rolling>
void System::close(std::size_t i0, std::size_t i1, const real* sums, std::size_t span, bool kick) {
  // Gravity, the external (fluid) force and, when asked, the closing half kick of velocity
  // Verlet, with the motion taken from the records (where a run advanced it). Fixed grains get
  // no force (and, with v = 0, no kick); branch-free, so that it vectorises.
  Particles& p = p_;
  const GrainRecord* __restrict R = rec_.data();
  const real gx = prm_.gravity.x, gy = prm_.gravity.y, gz = prm_.gravity.z;
  const real hk = kick ? 0.5 * prm_.dt : 0;
  const real* __restrict im = inv_m_.data();
  const real* __restrict ii = inv_i_.data();
  const real* __restrict mass = p.mass.data();
  const std::uint8_t* __restrict kind = p.kind.data();
  const real *__restrict fex = p.fex.data(), *__restrict fey = p.fey.data(), *__restrict fez = p.fez.data();
  const real *__restrict tex = p.tex.data(), *__restrict tey = p.tey.data(), *__restrict tez = p.tez.data();
  real *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  real *__restrict tx = p.tx.data(), *__restrict ty = p.ty.data(), *__restrict tz = p.tz.data();
  real *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
  real *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
  real *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
  const real* a[9];
  for (std::size_t c = 0; c < 9; ++c) a[c] = sums + c * span - i0;  // indexed by grain
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);
#pragma omp simd
  for (std::size_t i = i0; i < i1; ++i) {
    const real* r = R[i].v;
    const real m = mass[i], ri = r[3];
    const bool mobile = kind[i] != fixed;
    const real Fx = mobile ? a[0][i] + m * gx + fex[i] : 0;
    const real Fy = mobile ? a[1][i] + m * gy + fey[i] : 0;
    const real Fz = mobile ? a[2][i] + m * gz + fez[i] : 0;
    real Tx = -ri * a[3][i] + tex[i], Ty = -ri * a[4][i] + tey[i], Tz = -ri * a[5][i] + tez[i];
    if constexpr (Rolling) { Tx += a[6][i]; Ty += a[7][i]; Tz += a[8][i]; }
    Tx = mobile ? Tx : 0;
    Ty = mobile ? Ty : 0;
    Tz = mobile ? Tz : 0;
    fx[i] = Fx; fy[i] = Fy; fz[i] = Fz;
    tx[i] = Tx; ty[i] = Ty; tz[i] = Tz;
    const real ka = hk * im[i], kb = hk * ii[i];
    x[i] = r[0]; y[i] = r[1]; z[i] = r[2];
    vx[i] = r[4] + ka * Fx; vy[i] = r[5] + ka * Fy; vz[i] = r[6] + ka * Fz;
    wx[i] = r[8] + kb * Tx; wy[i] = r[9] + kb * Ty; wz[i] = r[10] + kb * Tz;
  }
}

template <ContactModel M, bool Update, bool Rolling>
real System::forces(Closing closing) {
  const std::size_t n = p_.size();
  const std::size_t lanes = nl_.lanes();
  constexpr std::size_t na = Rolling ? 9 : 6;
  // A call of the kernel takes chunk groups of rows. Its grains' sums stay in a buffer of the
  // thread (span grains, component-major), where the walls add to them and the step is closed
  // while they are in cache: they never travel to memory.
  constexpr std::size_t chunk = 64;
  const std::size_t span = chunk * lanes;
  const int nt = threads();
  sums_.resize(static_cast<std::size_t>(nt) * na * span);
  const Vec3 L = dom_.length();
  const std::size_t ng = nl_.groups();
  // Sleeping: a skipped group keeps its springs, its grains' records and totals, and the tally
  // of its last pass.
  const bool sleeping = prm_.sleep.on && closing != Closing::no_kick;
  if (sleeping) {
    skip_.resize(ng, 0);
    group_nc_.resize(ng, 0);
    group_ov_.resize(ng, 0);
  }
  PairPass pass{rec_.data()->v, nl_.length.data(), nl_.group_length.data(),
                nl_.group_start.data(), nl_.nbr.data(),
                mat_.size() > 1 ? ptype_.data() : nullptr, pair_kn_.data(), pair_kt_.data(),
                pair_mu_.data(), pair_td_.data(), pair_g2_.data(),
                pair_eta_mobile_.empty() ? nullptr : pair_eta_mobile_.data(),
                pair_eta_fixed_.empty() ? nullptr : pair_eta_fixed_.data(),
                Rolling ? pair_mur_.data() : nullptr, Rolling ? pair_etar_.data() : nullptr,
                hist_.data(), row_springs_.data(), nullptr, nullptr, nullptr, nl_.slots(),
                nullptr, 0, span, n,
                dom_.periodic_x ? L.x : 0, dom_.periodic_x ? 1 / L.x : 0,
                dom_.periodic_z ? L.z : 0, dom_.periodic_z ? 1 / L.z : 0, prm_.dt, Update, M};
  if (sleeping) {
    pass.skip = skip_.data();
    pass.group_contacts = group_nc_.data();
    pass.group_overlap = group_ov_.data();
  }
  const Particles& p = p_;
  const RecordMotion motion{{}, 0, p.fex.data(), p.fey.data(), p.fez.data(), p.tex.data(), p.tey.data(),
                            p.tez.data(), inv_m_.data(), inv_i_.data(), rx_.data(), ry_.data(),
                            rz_.data(), prm_.gravity.x, prm_.gravity.y, prm_.gravity.z, prm_.dt};
  const real* now = rec_.data()->v;
  real* next = rec_next_.data()->v;
  const std::size_t nchunks = (ng + chunk - 1) / chunk;
  real nc = 0, maxov = 0, maxd2 = 0;
  // f(i0, i1) on the maximal runs of evaluated groups of [g0, g1) (all of it without sleeping).
  const auto evaluated = [&](std::size_t g0, std::size_t g1, auto&& f) {
    for (std::size_t g = g0; g < g1;) {
      std::size_t e = g;
      while (e < g1 && !(sleeping && skip_[e])) ++e;
      if (e > g) f(g * lanes, std::min(n, e * lanes));
      g = e;
      while (g < g1 && sleeping && skip_[g]) ++g;
    }
  };
#pragma omp parallel num_threads(nt) reduction(+ : nc) reduction(max : maxov, maxd2)
  {
    real* sums = sums_.data() + static_cast<std::size_t>(omp_get_thread_num()) * na * span;
    PairPass mine = pass;
    mine.force = sums;
    RecordMotion mo = motion;
    for (std::size_t c = 0; c < na; ++c) mo.sum[c] = sums + c * span;
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < nchunks; ++c) {
      // Pass 1, grain-grain: each grain's sum in its row order. Pass 2, the walls. Then the
      // closing half kick, into the next step's records or into p_.
      const std::size_t g0 = c * chunk, g1 = std::min(ng, g0 + chunk);
      const std::size_t i0 = g0 * lanes, i1 = std::min(n, g1 * lanes);
      mine.first = mo.first = i0;
      const PairTally t = pair_pass(mine, g0, g1);
      nc += t.contacts;
      maxov = std::max(maxov, t.worst_overlap);
      if (sleeping)
        for (std::size_t g = g0; g < g1; ++g)
          if (skip_[g]) {
            nc += group_nc_[g];
            maxov = std::max(maxov, group_ov_[g]);
          }
      wall_forces<M, Update, Rolling>(i0, i1, sums, span, nc, maxov);
      evaluated(g0, g1, [&](std::size_t a, std::size_t b) {
        if (closing == Closing::into_next_step)
          maxd2 = std::max(maxd2, advance_records(mo, a, b, now, next));
        else
          close<Rolling>(a, b, sums + (a - i0), span, closing == Closing::kick);
      });
      if (sleeping)
        sleep_pass<Rolling>(i0, i1, sums, span, closing == Closing::into_next_step, now, next);
    }
  }
  contacts_ = nc;
  max_overlap_ = maxov;
  if (sleeping) tallies_valid_ = true;
  if (closing == Closing::into_next_step) rec_.swap(rec_next_);
  return maxd2;
}

template <bool Rolling>
void System::sleep_pass(std::size_t i0, std::size_t i1, const real* sums, std::size_t span,
                        bool into_next, const real* now, real* next) {
  Particles& p = p_;
  const SleepParams& sl = prm_.sleep;
  const std::size_t lanes = nl_.lanes();
  const Vec3 gv = prm_.gravity;
  const real g = std::sqrt(gv.x * gv.x + gv.y * gv.y + gv.z * gv.z);
  const real* a[9];
  for (std::size_t c = 0; c < (Rolling ? 9 : 6); ++c) a[c] = sums + c * span - i0;
  // Frozen where it is: the record carried over, or p_ taken from it, at rest.
  const auto hold = [&](std::size_t i, const real* in) {
    if (into_next) {
      std::copy_n(in, record_reals, next + record_reals * i);
    } else {
      p.x[i] = in[0], p.y[i] = in[1], p.z[i] = in[2];
      p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0;
    }
  };
  // Whether a grain touching sleeper i moves faster than sleep_speed: a moving grain wakes
  // what it touches, however gently it pushes.
  const Vec3 L = dom_.length();
  const real Lx = dom_.periodic_x ? L.x : 0, iLx = dom_.periodic_x ? 1 / L.x : 0;
  const real Lz = dom_.periodic_z ? L.z : 0, iLz = dom_.periodic_z ? 1 / L.z : 0;
  const auto moving_partner = [&](std::size_t i, const real* in) {
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const real* o = now + record_reals * nl_.nbr[nl_.slot(i, m)];
      if (o[7] < 0) continue;  // fixed
      const real v2 = o[4] * o[4] + o[5] * o[5] + o[6] * o[6];
      if (!(v2 >= sl.speed * sl.speed * g * 2 * o[3])) continue;
      real dx = in[0] - o[0], dy = in[1] - o[1], dz = in[2] - o[2];
      dx -= Lx * std::nearbyint(dx * iLx);
      dz -= Lz * std::nearbyint(dz * iLz);
      const real reach = in[3] + o[3];
      if (dx * dx + dy * dy + dz * dz < reach * reach) return true;
    }
    return false;
  };
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);
  const std::uint16_t asleep_at = static_cast<std::uint16_t>(sl.steps);
  for (std::size_t grp = i0 / lanes, b = i0; b < i1; ++grp, b += lanes)
    for (std::size_t i = b, e = std::min(i1, b + lanes); i < e; ++i) {
      const real* in = now + record_reals * i;
      if (skip_[grp]) {  // nothing around it moves: its totals in p_ still hold
        hold(i, in);
        continue;
      }
      if (p.kind[i] == fixed) continue;
      const real m = p.mass[i], r = in[3];
      const bool sleeper = p.rest[i] >= asleep_at;
      if (!sleeper) {  // awake: at rest only if the step left it slow (checked first: cheap)
        const real* o = next + record_reals * i;
        const real v2 = into_next ? o[4] * o[4] + o[5] * o[5] + o[6] * o[6]
                                  : p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        const real w2 = into_next ? o[8] * o[8] + o[9] * o[9] + o[10] * o[10]
                                  : p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i];
        const real vs2 = sl.speed * sl.speed * g * 2 * r;  // (speed sqrt(g d))^2
        if (!(v2 < vs2 && r * r * w2 < vs2)) {
          p.rest[i] = 0;
          continue;
        }
      }
      // The net force and torque of the step, as close and advance_records sum them.
      const real F[3] = {a[0][i] + m * gv.x + p.fex[i], a[1][i] + m * gv.y + p.fey[i],
                         a[2][i] + m * gv.z + p.fez[i]};
      real T[3] = {-r * a[3][i] + p.tex[i], -r * a[4][i] + p.tey[i], -r * a[5][i] + p.tez[i]};
      if constexpr (Rolling) { T[0] += a[6][i]; T[1] += a[7][i]; T[2] += a[8][i]; }
      const real F2 = F[0] * F[0] + F[1] * F[1] + F[2] * F[2], W2 = m * m * g * g;
      const auto totals = [&] {
        p.fx[i] = F[0], p.fy[i] = F[1], p.fz[i] = F[2];
        p.tx[i] = T[0], p.ty[i] = T[1], p.tz[i] = T[2];
      };
      if (sleeper) {
        if (F2 > sl.wake_force * sl.wake_force * W2 || moving_partner(i, in)) {
          p.rest[i] = 0;  // woken: the step just taken from rest stands
        } else {
          hold(i, in);
          totals();
        }
        continue;
      }
      p.rest[i] = F2 < sl.force * sl.force * W2 ? static_cast<std::uint16_t>(p.rest[i] + 1) : 0;
      if (p.rest[i] < asleep_at) continue;
      // Falls asleep where the step's forces found it (before the next drift: as step() does).
      if (into_next) {
        real* out = next + record_reals * i;
        std::copy_n(in, record_reals, out);
        out[4] = out[5] = out[6] = out[8] = out[9] = out[10] = 0;
      } else {
        p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0;
      }
      totals();
    }
}

void System::update_skip() {
  const std::size_t n = p_.size(), lanes = nl_.lanes(), ng = nl_.groups();
  still_.resize(n + ghosts_.size());
  for (std::size_t i = 0; i < n; ++i) still_[i] = p_.is_fixed(i) || asleep(i);
  // Another rank's grain counts as moving unless fixed: its sleep is not known here.
  for (std::size_t j = 0; j < ghosts_.size(); ++j) still_[n + j] = ghosts_.is_fixed(j);
  skip_.assign(ng, 0);
  if (!tallies_valid_) return;  // a new list: every group is passed once first
  const long G = static_cast<long>(ng);
#pragma omp parallel for schedule(static) num_threads(threads())
  for (long g = 0; g < G; ++g) {
    const std::size_t i0 = static_cast<std::size_t>(g) * lanes, i1 = std::min(n, i0 + lanes);
    bool quiet = true;
    for (std::size_t i = i0; i < i1 && quiet; ++i) quiet = still_[i];
    for (std::size_t i = i0; i < i1 && quiet; ++i)
      for (std::size_t m = 0; m < nl_.length[i] && quiet; ++m) quiet = still_[nl_.nbr[nl_.slot(i, m)]];
    skip_[static_cast<std::size_t>(g)] = quiet;
  }
}

void System::wake_by_force() {
  Particles& p = p_;
  const Vec3 gv = prm_.gravity;
  const real g2 = gv.x * gv.x + gv.y * gv.y + gv.z * gv.z, k2 = prm_.sleep.wake_force * prm_.sleep.wake_force;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i) || !asleep(i)) continue;
    const real F2 = p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i] + p.fz[i] * p.fz[i];
    if (F2 > k2 * p.mass[i] * p.mass[i] * g2) p.rest[i] = 0;
  }
}

real System::compute_forces(bool update, Closing closing) {
  // The law and the rolling resistance are template parameters of the force pass: no dispatch
  // per contact. (read_dem_setup refuses rolling resistance with the LAMMPS law.)
  const bool r = rolling();
  switch (prm_.contact_model) {
    case ContactModel::clamped:
      if (r) return update ? forces<ContactModel::clamped, true, true>(closing)
                           : forces<ContactModel::clamped, false, true>(closing);
      return update ? forces<ContactModel::clamped, true, false>(closing)
                    : forces<ContactModel::clamped, false, false>(closing);
    case ContactModel::lammps_hooke_history:
      return update ? forces<ContactModel::lammps_hooke_history, true, false>(closing)
                    : forces<ContactModel::lammps_hooke_history, false, false>(closing);
    case ContactModel::hertz_mindlin:
      if (r) return update ? forces<ContactModel::hertz_mindlin, true, true>(closing)
                           : forces<ContactModel::hertz_mindlin, false, true>(closing);
      return update ? forces<ContactModel::hertz_mindlin, true, false>(closing)
                    : forces<ContactModel::hertz_mindlin, false, false>(closing);
  }
  return 0;
}

bool System::kick_drift() {
  const std::size_t n = p_.size();
  const real dt = prm_.dt, h = 0.5 * prm_.dt;
  Particles& p = p_;
  // Fixed grains have v = 0 and F = T = 0, so the same arithmetic leaves them where they are:
  // no branch, and the loop vectorises.
  const real* __restrict im = inv_m_.data();
  const real* __restrict ii = inv_i_.data();
  const real *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  const real *__restrict tx = p.tx.data(), *__restrict ty = p.ty.data(), *__restrict tz = p.tz.data();
  real *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
  real *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
  real *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
  const real *__restrict rx = rx_.data(), *__restrict ry = ry_.data(), *__restrict rz = rz_.data();
  // A sleeper (v = w = 0) takes no kick, so it stays put; without sleeping rest is 0 and the
  // factor exactly 1.
  const std::uint16_t* __restrict rest = p.rest.data();
  const std::uint16_t asleep_at = static_cast<std::uint16_t>(prm_.sleep.steps);
  real maxd2 = 0;
#pragma omp parallel for simd schedule(static) num_threads(threads()) reduction(max : maxd2)
  for (std::size_t i = 0; i < n; ++i) {
    const real on = rest[i] >= asleep_at ? 0 : 1;
    const real a = h * im[i] * on, b = h * ii[i] * on;
    const real ux = vx[i] + a * fx[i], uy = vy[i] + a * fy[i], uz = vz[i] + a * fz[i];
    vx[i] = ux; vy[i] = uy; vz[i] = uz;
    wx[i] += b * tx[i]; wy[i] += b * ty[i]; wz[i] += b * tz[i];
    const real X = x[i] + dt * ux, Y = y[i] + dt * uy, Z = z[i] + dt * uz;
    x[i] = X; y[i] = Y; z[i] = Z;
    const real dx = X - rx[i], dy = Y - ry[i], dz = Z - rz[i];
    maxd2 = std::max(maxd2, dx * dx + dy * dy + dz * dz);
  }
  return 4 * maxd2 > skin_ * skin_;
}

void System::shift_external(real sign) {
  Particles& p = p_;
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads())
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] == fixed) continue;
    p.fx[i] += sign * p.fex[i], p.fy[i] += sign * p.fey[i], p.fz[i] += sign * p.fez[i];
    p.tx[i] += sign * p.tex[i], p.ty[i] += sign * p.tey[i], p.tz[i] += sign * p.tez[i];
  }
}

void System::run(long steps) {
  // Velocity Verlet (paper eq. 1): each step a half kick and the drift, the list rebuilt when a
  // grain has moved more than half the skin, the forces, the closing half kick. The first step
  // starts from p_ as the caller left it; the steps after it advance the records the kernel
  // reads, and p_ takes the motion back when a rebuild needs it and when the run ends.
  if (steps <= 0) return;
  if (prm_.sleep.on) wake_by_force();  // the external force may have changed since the last run
  bool stale = kick_drift();
  for (long s = 0;;) {
    if (decomposed()) stale = comm().any(stale);  // every rank rebuilds at the same step
    if (stale) {
      if (s > 0) unpack_motion();
      rebuild(prm_.sort_interval > 0 && step_ + 1 - last_sort_ >= prm_.sort_interval);
    }
    if (s == 0 || stale) pack_owned();
    if (decomposed()) {
      if (!stale) refresh_ghosts();
      pack_ghosts();
    }
    if (prm_.sleep.on) update_skip();
    // The step's closing half kick, and (but after the last step) the next step's opening half
    // kick and drift, in the records.
    const bool last = ++s == steps;
    const real moved2 = compute_forces(true, last ? Closing::kick : Closing::into_next_step);
    ++step_;
    time_ += prm_.dt;
    if (last) break;
    stale = 4 * moved2 > skin_ * skin_;
  }
}

Diagnostics System::diagnostics() const {
  Diagnostics d;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.is_fixed(i)) continue;
    const real v2 = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
    const real w2 = p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i];
    d.kinetic_translational += 0.5 * p_.mass[i] * v2;
    d.kinetic_rotational += 0.5 * p_.inertia[i] * w2;
    d.potential_gravity -= p_.mass[i] * (prm_.gravity.x * p_.x[i] + prm_.gravity.y * p_.y[i] + prm_.gravity.z * p_.z[i]);
    d.max_speed = std::max(d.max_speed, std::sqrt(v2));
    ++d.mobile;
    if (asleep(i)) ++d.sleeping;
  }
  const Vec3 L = dom_.length();
  const real Lx = dom_.periodic_x ? L.x : 0, iLx = dom_.periodic_x ? 1 / L.x : 0;
  const real Lz = dom_.periodic_z ? L.z : 0, iLz = dom_.periodic_z ? 1 / L.z : 0;
  const std::size_t nm = mat_.size(), n = p_.size();
  const Particles& g = ghosts_;
  for (std::size_t i = 0; i < nl_.rows(); ++i)
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const std::size_t s = nl_.slot(i, m);
      const std::uint32_t j = nl_.nbr[s];
      const bool own = j < n;
      const real xj = own ? p_.x[j] : g.x[j - n], yj = own ? p_.y[j] : g.y[j - n];
      const real zj = own ? p_.z[j] : g.z[j - n], rj = own ? p_.radius[j] : g.radius[j - n];
      real dx = p_.x[i] - xj, dy = p_.y[i] - yj, dz = p_.z[i] - zj;
      dx -= Lx * std::nearbyint(dx * iLx);
      dz -= Lz * std::nearbyint(dz * iLz);
      const real delta = p_.radius[i] + rj - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta <= 0) continue;
      const PairCoefficients& c = mat_.pair(p_.material[i], material_of(j));
      const Spring h = spring(s);
      const real ri = p_.radius[i];
      d.elastic += (fixed_of(j) ? 1 : 0.5) * contact_energy(prm_.contact_model, c, ri * rj / (ri + rj), delta,
                                                          h[0] * h[0] + h[1] * h[1] + h[2] * h[2],
                                                          h[3] * h[3] + h[4] * h[4] + h[5] * h[5]);
    }
  const std::size_t nw = walls_.size();
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::size_t w = 0; w < nw && !p_.is_fixed(i); ++w) {
      const Wall& W = walls_[w];
      const real pos = W.axis == 0 ? p_.x[i] : (W.axis == 1 ? p_.y[i] : p_.z[i]);
      const real delta = p_.radius[i] - W.normal * (pos - W.position);
      if (delta <= 0) continue;
      const PairCoefficients& c = mat_.pairs()[p_.material[i] * (nm + 1)];
      const real* h = &wall_hist_[hc_ * (nw * i + w)];
      const real r2 = hc_ == 6 ? h[3] * h[3] + h[4] * h[4] + h[5] * h[5] : 0;
      d.elastic += contact_energy(prm_.contact_model, c, p_.radius[i], delta,
                                  h[0] * h[0] + h[1] * h[1] + h[2] * h[2], r2);
    }
  d.contacts = contacts();
  d.max_overlap = max_overlap_;
  if (!decomposed()) return d;
  // The sums over the ranks (each pair across a boundary counted half on each side).
  std::vector<double> sums{d.kinetic_translational, d.kinetic_rotational, d.potential_gravity,
                           d.elastic, contacts_,
                           static_cast<double>(d.mobile), static_cast<double>(d.sleeping)};
  comm().sum(sums);
  d.kinetic_translational = sums[0];
  d.kinetic_rotational = sums[1];
  d.potential_gravity = sums[2];
  d.elastic = sums[3];
  d.contacts = static_cast<std::size_t>(std::llround(sums[4]));
  d.mobile = static_cast<std::size_t>(sums[5]);
  d.sleeping = static_cast<std::size_t>(sums[6]);
  d.max_overlap = comm().max(d.max_overlap);
  d.max_speed = comm().max(d.max_speed);
  return d;
}

namespace {
// Component c0..c0+2 of a pair's springs from a's side (zero if the pair has no slot).
template <class Slots, class Get>
Vec3 pair_spring(const Slots& nl, const std::vector<std::int64_t>& ids, std::int64_t a,
                 std::int64_t b, std::size_t c0, Get&& get) {
  for (std::size_t i = 0; i < nl.rows(); ++i)
    for (std::size_t m = 0; m < nl.length[i]; ++m) {
      const std::size_t s = nl.slot(i, m);
      const std::int64_t ia = ids[i], ib = ids[nl.nbr[s]];
      const auto h = get(s);
      const Vec3 v{h[c0], h[c0 + 1], h[c0 + 2]};
      if (ia == a && ib == b) return v;
      if (ia == b && ib == a) return {-v.x, -v.y, -v.z};
    }
  return {};
}
}  // namespace

Vec3 System::tangential_history(std::int64_t a, std::int64_t b) const {
  return pair_spring(nl_, hist_ids_, a, b, 0, [this](std::size_t s) { return spring(s); });
}

Vec3 System::rolling_history(std::int64_t a, std::int64_t b) const {
  return pair_spring(nl_, hist_ids_, a, b, 3, [this](std::size_t s) { return spring(s); });
}

}  // namespace sandflow::dem
