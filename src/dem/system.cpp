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
  compute_forces(false);
  if (rolling()) close<true>(false);
  else close<false>(false);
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
  real* R = reinterpret_cast<real*>(rec_.data());
  const RecordSource own = record_source(p_);
  constexpr std::size_t block = 1024;  // grains per call
#pragma omp parallel for schedule(static) num_threads(threads())
  for (std::size_t b = 0; b < n; b += block) pack_records(own, b, std::min(n, b + block), R);
}

void System::pack_ghosts() {
  pack_records(record_source(ghosts_), 0, ghosts_.size(), reinterpret_cast<real*>(rec_.data()) + record_reals * p_.size());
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
void System::contact_forces() {
  const std::size_t n = p_.size();
  const std::size_t lanes = nl_.lanes(), stride = nl_.groups() * lanes;
  constexpr std::size_t na = Rolling ? 9 : 6;
  acc_.resize(na * stride);
  const GrainRecord* __restrict R = rec_.data();
  const PairCoefficients* pc = mat_.pairs().data();
  const Vec3 L = dom_.length();
  const real dt = prm_.dt;
  real nc = 0;
  real maxov = 0;

  // Pass 1, grain-grain: whole groups of rows per call, each grain's sum in its row order.
  const PairPass pass{R->v, nl_.length.data(), nl_.group_length.data(),
                      nl_.group_start.data(), nl_.nbr.data(),
                      mat_.size() > 1 ? ptype_.data() : nullptr, pair_kn_.data(), pair_kt_.data(),
                      pair_mu_.data(), pair_td_.data(), pair_g2_.data(),
                      pair_eta_mobile_.empty() ? nullptr : pair_eta_mobile_.data(),
                      pair_eta_fixed_.empty() ? nullptr : pair_eta_fixed_.data(),
                      Rolling ? pair_mur_.data() : nullptr, Rolling ? pair_etar_.data() : nullptr,
                      hist_.data(), row_springs_.data(), nl_.slots(), acc_.data(),
                      stride, n, dom_.periodic_x ? L.x : 0, dom_.periodic_x ? 1 / L.x : 0,
                      dom_.periodic_z ? L.z : 0, dom_.periodic_z ? 1 / L.z : 0, dt, Update,
                      M};
  constexpr std::size_t chunk = 64;  // groups per call
  const std::size_t ng = nl_.groups();
  const std::size_t nchunks = (ng + chunk - 1) / chunk;
#pragma omp parallel for schedule(static) num_threads(threads()) reduction(+ : nc) reduction(max : maxov)
  for (std::size_t c = 0; c < nchunks; ++c) {
    const PairTally t = pair_pass(pass, c * chunk, std::min(ng, (c + 1) * chunk));
    nc += t.contacts;
    maxov = std::max(maxov, t.worst_overlap);
  }

  // Pass 2, walls: only the grains that can reach one before the next rebuild (wall_near_),
  // added to their sums.
  Particles& p = p_;
  real* __restrict acc = acc_.data();
  const std::size_t nw = walls_.size();
  const Wall* walls = walls_.data();
  real* __restrict whist = wall_hist_.data();
  const std::size_t nmat = mat_.size();
  const std::uint32_t* near = wall_near_.data();
  const std::size_t nnear = wall_near_.size();
#pragma omp parallel for schedule(static) num_threads(threads()) reduction(+ : nc) reduction(max : maxov)
  for (std::size_t q = 0; q < nnear; ++q) {
    const std::size_t i = near[q];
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
      for (int c6 = 0; c6 < 6; ++c6) acc[c6 * stride + i] += o[c6];
      if constexpr (Rolling) {
        // Against a wall: R* = r_i, I_r = 7/5 m_i r_i^2 (the wall does not turn).
        const real fn = o[0] * nx + o[1] * ny + o[2] * nz;
        const RollingCoef rk = rolling_coef(k.k_n, c.rolling_friction, c.rolling_damping, ri,
                                            fn, 1.4 * p.mass[i] * ri * ri);
        real mr[3];
        rolling_torque<Update>(nx, ny, nz, v[8], v[9], v[10], rk, dt, h + 3, mr);
        for (int c3 = 0; c3 < 3; ++c3) acc[(6 + c3) * stride + i] += mr[c3];
      }
      ++nc;
      maxov = std::max(maxov, delta / (2 * ri));
    }
  }

  contacts_ = nc;
  max_overlap_ = maxov;
}

void System::compute_forces(bool update) {
  // The law and the rolling resistance are template parameters of the force pass: no dispatch
  // per contact. (read_dem_setup refuses rolling resistance with the LAMMPS law.)
  const bool r = rolling();
  switch (prm_.contact_model) {
    case ContactModel::clamped:
      if (r) return update ? contact_forces<ContactModel::clamped, true, true>() : contact_forces<ContactModel::clamped, false, true>();
      return update ? contact_forces<ContactModel::clamped, true, false>() : contact_forces<ContactModel::clamped, false, false>();
    case ContactModel::lammps_hooke_history:
      return update ? contact_forces<ContactModel::lammps_hooke_history, true, false>()
                    : contact_forces<ContactModel::lammps_hooke_history, false, false>();
    case ContactModel::hertz_mindlin:
      if (r) return update ? contact_forces<ContactModel::hertz_mindlin, true, true>()
                           : contact_forces<ContactModel::hertz_mindlin, false, true>();
      return update ? contact_forces<ContactModel::hertz_mindlin, true, false>()
                    : contact_forces<ContactModel::hertz_mindlin, false, false>();
  }
}

template <bool Rolling>
void System::close(bool kick) {
  // Gravity, the external (fluid) force and, when asked, the closing half kick of velocity
  // Verlet, with the motion taken from the records (where a run advanced it). Fixed grains get
  // no force (and, with v = 0, no kick); branch-free, so that it vectorises.
  Particles& p = p_;
  const std::size_t n = p.size(), stride = nl_.groups() * nl_.lanes();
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
  const real* __restrict acc = acc_.data();
  const real *__restrict a0 = acc, *__restrict a1 = acc + stride, *__restrict a2 = acc + 2 * stride;
  const real *__restrict a3 = acc + 3 * stride, *__restrict a4 = acc + 4 * stride, *__restrict a5 = acc + 5 * stride;
  // The rolling torques (read only with rolling resistance).
  const real *__restrict a6 = acc + 6 * stride, *__restrict a7 = acc + 7 * stride, *__restrict a8 = acc + 8 * stride;
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);
#pragma omp parallel for simd schedule(static) num_threads(threads())
  for (std::size_t i = 0; i < n; ++i) {
    const real* r = R[i].v;
    const real m = mass[i], ri = r[3];
    const bool mobile = kind[i] != fixed;
    const real Fx = mobile ? a0[i] + m * gx + fex[i] : 0;
    const real Fy = mobile ? a1[i] + m * gy + fey[i] : 0;
    const real Fz = mobile ? a2[i] + m * gz + fez[i] : 0;
    real Tx = -ri * a3[i] + tex[i], Ty = -ri * a4[i] + tey[i], Tz = -ri * a5[i] + tez[i];
    if constexpr (Rolling) { Tx += a6[i]; Ty += a7[i]; Tz += a8[i]; }
    Tx = mobile ? Tx : 0;
    Ty = mobile ? Ty : 0;
    Tz = mobile ? Tz : 0;
    fx[i] = Fx; fy[i] = Fy; fz[i] = Fz;
    tx[i] = Tx; ty[i] = Ty; tz[i] = Tz;
    const real a = hk * im[i], b = hk * ii[i];
    x[i] = r[0]; y[i] = r[1]; z[i] = r[2];
    vx[i] = r[4] + a * Fx; vy[i] = r[5] + a * Fy; vz[i] = r[6] + a * Fz;
    wx[i] = r[8] + b * Tx; wy[i] = r[9] + b * Ty; wz[i] = r[10] + b * Tz;
  }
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
  real maxd2 = 0;
#pragma omp parallel for simd schedule(static) num_threads(threads()) reduction(max : maxd2)
  for (std::size_t i = 0; i < n; ++i) {
    const real a = h * im[i], b = h * ii[i];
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

bool System::close_kick_drift() {
  const std::size_t n = p_.size(), stride = nl_.groups() * nl_.lanes();
  const Particles& p = p_;
  const real* acc = acc_.data();
  RecordMotion m{{}, p.fex.data(), p.fey.data(), p.fez.data(), p.tex.data(), p.tey.data(), p.tez.data(),
                 inv_m_.data(), inv_i_.data(), rx_.data(), ry_.data(), rz_.data(),
                 prm_.gravity.x, prm_.gravity.y, prm_.gravity.z, prm_.dt};
  for (std::size_t c = 0; c < (rolling() ? 9u : 6u); ++c) m.sum[c] = acc + c * stride;
  real* R = reinterpret_cast<real*>(rec_.data());
  real maxd2 = 0;
  constexpr std::size_t block = 1024;  // grains per call, the pack's blocks
#pragma omp parallel for schedule(static) num_threads(threads()) reduction(max : maxd2)
  for (std::size_t b = 0; b < n; b += block) maxd2 = std::max(maxd2, advance_records(m, b, std::min(n, b + block), R));
  return 4 * maxd2 > skin_ * skin_;
}

void System::run(long steps) {
  // Velocity Verlet (paper eq. 1): each step a half kick and the drift, the list rebuilt when a
  // grain has moved more than half the skin, the forces, the closing half kick. The first step
  // starts from p_ as the caller left it; the steps after it advance the records the kernel
  // reads, and p_ takes the motion back when a rebuild needs it and when the run ends.
  if (steps <= 0) return;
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
    compute_forces(true);
    ++step_;
    time_ += prm_.dt;
    if (++s == steps) break;
    stale = close_kick_drift();
  }
  if (rolling()) close<true>(true);
  else close<false>(true);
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
                           static_cast<double>(d.mobile)};
  comm().sum(sums);
  d.kinetic_translational = sums[0];
  d.kinetic_rotational = sums[1];
  d.potential_gravity = sums[2];
  d.elastic = sums[3];
  d.contacts = static_cast<std::size_t>(std::llround(sums[4]));
  d.mobile = static_cast<std::size_t>(sums[5]);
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
