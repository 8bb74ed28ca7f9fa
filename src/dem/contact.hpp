#pragma once
// The contact laws, inline kernels shared by grain-grain and grain-wall contacts (no virtual
// calls): linear spring-dashpot normal force, tangential spring with history and Coulomb limit
// (Cundall & Strack 1979; paper sec. 2, eq. 1). contact_force is the default (clamped) law,
// lammps_hooke_history_force the LAMMPS one; contact_law picks one at compile time.
// Hertz-Mindlin is contact_force with coefficients that depend on the overlap (contact_coef).
#include <algorithm>
#include <cmath>

#include "core/types.hpp"
#include "dem/material.hpp"

namespace sandflow::dem {

/// Constants of one contact. eta_n = 2 gamma sqrt(m_eff k_n) from the contact's own effective
/// mass; eta_t = tangential_damping * eta_n.
struct ContactCoef {
  real k_n, k_t, mu, eta_n, eta_t;
};

/// What a contact law hands back: F = F_n n + F_t, the force on i, and c = n x F_t.
inline void contact_output(real nx, real ny, real nz, real fn, real ftx, real fty, real ftz,
                           real* F) {
  F[0] = fn * nx + ftx;
  F[1] = fn * ny + fty;
  F[2] = fn * nz + ftz;
  F[3] = ny * ftz - nz * fty;
  F[4] = nz * ftx - nx * ftz;
  F[5] = nx * fty - ny * ftx;
}

/// One contact between grain i and j (or a wall). Inputs: n, the unit normal pointing from j to
/// i; delta > 0, the overlap; v = v_i - v_j; o = r_i w_i + r_j w_j (r_j = 0, v_j = 0 for a
/// wall). h: the tangential spring elongation xi_t of this contact, rotated into the current
/// tangent plane and advanced by v_t dt when Update (false: forces at the current state, history
/// untouched). Out: F, the force on i (j receives -F), and c = n x F_t, so that the torques are
/// T_i = -r_i c and T_j = -r_j c (the lever arm to the contact point is -r_i n and +r_j n).
template <bool Update>
inline void contact_force(real nx, real ny, real nz, real delta, real vx, real vy, real vz,
                          real ox, real oy, real oz, const ContactCoef& k, real dt, real* h,
                          real* F) {
  const real vn = vx * nx + vy * ny + vz * nz;
  // Relative velocity of the contact point: v_i - v_j + n x (r_i w_i + r_j w_j).
  const real vcx = vx + (ny * oz - nz * oy);
  const real vcy = vy + (nz * ox - nx * oz);
  const real vcz = vz + (nx * oy - ny * ox);
  const real vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
  // Normal: spring and dashpot, clamped at zero: no attraction when the dashpot would pull on
  // the way out (the damping ratio accounts for it, see clamped_restitution).
  const real fn = std::max(k.k_n * delta - k.eta_n * vn, real(0));
  // Tangential spring: rotate into the current tangent plane, keeping its length.
  real hx = h[0], hy = h[1], hz = h[2];
  const real hn = hx * nx + hy * ny + hz * nz;
  if (hn != 0) {
    // Scale |h|/|h - hn n| = 1/sqrt(1 - q), q = hn^2/|h|^2. The normal drifts by ~w dt per
    // step, so q is ~1e-12: the series 1 + q/2 + 3q^2/8 (error 5q^3/16 < 4e-13 for q < 1e-4)
    // saves a square root on the hot path; the exact form otherwise.
    const real old2 = hx * hx + hy * hy + hz * hz;
    const real q = hn * hn / old2;
    hx -= hn * nx; hy -= hn * ny; hz -= hn * nz;
    real s;
    if (q < 1e-4) s = 1 + q * (0.5 + 0.375 * q);
    else {
      const real new2 = hx * hx + hy * hy + hz * hz;
      s = new2 > 0 ? std::sqrt(old2 / new2) : real(0);
    }
    hx *= s; hy *= s; hz *= s;
  }
  if constexpr (Update) { hx += vtx * dt; hy += vty * dt; hz += vtz * dt; }
  real ftx = -(k.k_t * hx + k.eta_t * vtx);
  real fty = -(k.k_t * hy + k.eta_t * vty);
  real ftz = -(k.k_t * hz + k.eta_t * vtz);
  // Coulomb: |F_t| <= mu F_n. When sliding, scale F_t to the limit and reset the spring so
  // that spring plus dashpot give exactly the limit (as LAMMPS' shear history).
  const real ft2 = ftx * ftx + fty * fty + ftz * ftz;
  const real fmax = k.mu * fn;
  if (ft2 > fmax * fmax) {
    const real s = ft2 > 0 ? fmax / std::sqrt(ft2) : real(0);
    ftx *= s; fty *= s; ftz *= s;
    const real ik = 1 / k.k_t;
    hx = -(ftx + k.eta_t * vtx) * ik;
    hy = -(fty + k.eta_t * vty) * ik;
    hz = -(ftz + k.eta_t * vtz) * ik;
  }
  if constexpr (Update) { h[0] = hx; h[1] = hy; h[2] = hz; }
  contact_output(nx, ny, nz, fn, ftx, fty, ftz, F);
}

/// LAMMPS pair gran/hooke/history (and fix wall/gran hooke/history), same interface as
/// contact_force. The formulas are those of the LAMMPS documentation (pair_gran):
/// F = (k_n delta n - m_eff gamma_n v_n) - (k_t xi_t + m_eff gamma_t v_t), i.e. eta_n =
/// m_eff gamma_n, eta_t = m_eff gamma_t, with "Ft = xmu Fn, where Ft and Fn are the total
/// tangential and normal force components". How the spring is carried was settled against
/// Debian's lmp, to round-off (tests/dem/lammps_collision_test.cpp). Against contact_force:
/// - the normal force is not clamped: on the way out the dashpot may pull the grains together;
/// - the Coulomb limit is mu |F_n|, on the full normal force;
/// - the spring is first advanced by v_t dt, then projected onto the current tangent plane
///   without restoring its length (Update false: the stored spring as it is);
/// - at the limit spring plus dashpot are scaled to it, as in contact_force, except that a
///   spring of zero length gives no tangential force at all.
template <bool Update>
inline void lammps_hooke_history_force(real nx, real ny, real nz, real delta, real vx, real vy,
                                       real vz, real ox, real oy, real oz, const ContactCoef& k,
                                       real dt, real* h, real* F) {
  const real vn = vx * nx + vy * ny + vz * nz;
  const real vtx = vx + (ny * oz - nz * oy) - vn * nx;
  const real vty = vy + (nz * ox - nx * oz) - vn * ny;
  const real vtz = vz + (nx * oy - ny * ox) - vn * nz;
  const real fn = k.k_n * delta - k.eta_n * vn;
  real hx = h[0], hy = h[1], hz = h[2];
  if constexpr (Update) {
    hx += vtx * dt; hy += vty * dt; hz += vtz * dt;
  }
  const real h2 = hx * hx + hy * hy + hz * hz;
  if constexpr (Update) {
    const real hn = hx * nx + hy * ny + hz * nz;
    hx -= hn * nx; hy -= hn * ny; hz -= hn * nz;
  }
  real ftx = -(k.k_t * hx + k.eta_t * vtx);
  real fty = -(k.k_t * hy + k.eta_t * vty);
  real ftz = -(k.k_t * hz + k.eta_t * vtz);
  const real ft2 = ftx * ftx + fty * fty + ftz * ftz;
  const real fmax = k.mu * std::abs(fn);
  if (ft2 > fmax * fmax) {
    if (h2 > 0) {
      const real s = fmax / std::sqrt(ft2);
      const real dx = k.eta_t * vtx / k.k_t, dy = k.eta_t * vty / k.k_t, dz = k.eta_t * vtz / k.k_t;
      hx = s * (hx + dx) - dx; hy = s * (hy + dy) - dy; hz = s * (hz + dz) - dz;
      ftx *= s; fty *= s; ftz *= s;
    } else {
      ftx = fty = ftz = 0;
    }
  }
  if constexpr (Update) { h[0] = hx; h[1] = hy; h[2] = hz; }
  contact_output(nx, ny, nz, fn, ftx, fty, ftz, F);
}

/// The coefficients of one contact under model M (material.hpp): g and k_n, k_t as
/// model_damping_factor and model_normal_stiffness, m_eff and r_eff the contact's. The linear
/// models take them as they are; Hertz-Mindlin scales both stiffnesses by the contact radius
/// a = sqrt(r_eff delta) and forms eta_n from the scaled k_n (Tsuji et al. 1992).
template <ContactModel M>
inline ContactCoef contact_coef(real k_n, real k_t, real mu, real g, real td, real m_eff,
                                real r_eff, real delta) {
  if constexpr (M == ContactModel::hertz_mindlin) {
    const real a = std::sqrt(r_eff * delta);
    k_n *= a;
    k_t *= a;
  }
  const real e = g * std::sqrt(m_eff * k_n);
  return {k_n, k_t, mu, e, td * e};
}

/// Rolling resistance of one contact: the elastic-plastic spring-dashpot (EPSD) of Ai et al.
/// (2011, "model C"). k_r = 2.25 k_n mu_r^2 R*^2 (Iwashita &
/// Oda 1998; k_n the contact's normal stiffness), a limit m_max = mu_r R* F_n and a dashpot
/// c_r = eta_r 2 sqrt(I_r k_r), 1/I_r = 1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2) (7/5 m r^2
/// for a sphere; a fixed grain or a wall: infinite).
struct RollingCoef {
  real k_r, m_max, c_r;
};

/// 2.25 mu_r^2 R*^2: k_r over the contact's normal stiffness.
inline real rolling_stiffness_factor(real mu_r, real r_eff) { return 2.25 * mu_r * mu_r * r_eff * r_eff; }

inline RollingCoef rolling_coef(real k_n, real mu_r, real eta_r, real r_eff, real fn, real i_r) {
  const real k_r = rolling_stiffness_factor(mu_r, r_eff) * k_n;
  return {k_r, mu_r * r_eff * fn, eta_r * 2 * std::sqrt(i_r * k_r)};
}

/// The rolling torque on i (j receives -M). w = w_i - w_j; only its part in the tangent plane
/// rolls (twisting about n is not resisted). h: the rolling spring theta_r, carried into the
/// current tangent plane at constant length as xi_t and advanced by w_t dt when Update. M =
/// -k_r theta_r - c_r w_t is held to |M| <= m_max as the tangential force is held to mu F_n:
/// scaled to the limit, the spring reset to match it (theta_r = -(M + c_r w_t) / k_r), so a fast
/// contact's dashpot cannot exceed the limit either. Every operation is odd under i <-> j (n, w
/// and theta_r change sign), so the two sides' torques are exact opposites.
template <bool Update>
inline void rolling_torque(real nx, real ny, real nz, real wx, real wy, real wz,
                           const RollingCoef& k, real dt, real* h, real* M) {
  const real wn = wx * nx + wy * ny + wz * nz;
  const real wtx = wx - wn * nx, wty = wy - wn * ny, wtz = wz - wn * nz;
  real hx = h[0], hy = h[1], hz = h[2];
  const real hn = hx * nx + hy * ny + hz * nz;
  if (hn != 0) {
    const real old2 = hx * hx + hy * hy + hz * hz;
    hx -= hn * nx; hy -= hn * ny; hz -= hn * nz;
    const real new2 = hx * hx + hy * hy + hz * hz;
    const real s = new2 > 0 ? std::sqrt(old2 / new2) : real(0);
    hx *= s; hy *= s; hz *= s;
  }
  if constexpr (Update) { hx += wtx * dt; hy += wty * dt; hz += wtz * dt; }
  real mx = -(k.k_r * hx + k.c_r * wtx), my = -(k.k_r * hy + k.c_r * wty), mz = -(k.k_r * hz + k.c_r * wtz);
  const real m2 = mx * mx + my * my + mz * mz;
  if (m2 > k.m_max * k.m_max) {
    const real s = k.m_max / std::sqrt(m2);
    mx *= s; my *= s; mz *= s;
    const real ik = k.k_r > 0 ? 1 / k.k_r : real(0);
    hx = -(mx + k.c_r * wtx) * ik;
    hy = -(my + k.c_r * wty) * ik;
    hz = -(mz + k.c_r * wtz) * ik;
  }
  if constexpr (Update) { h[0] = hx; h[1] = hy; h[2] = hz; }
  M[0] = mx; M[1] = my; M[2] = mz;
}

/// Elastic energy held by one contact (diagnostics): the normal spring's work, 1/2 k_n delta^2
/// (Hertz-Mindlin: 2/5 k_n(delta) delta^2), the tangential spring's 1/2 k_t |xi|^2 and the
/// rolling spring's 1/2 k_r |theta_r|^2 at the current stiffness; h2 = |xi|^2, r2 = |theta_r|^2.
inline real contact_energy(ContactModel m, const PairCoefficients& c, real r_eff, real delta,
                           real h2, real r2) {
  const real kr = rolling_stiffness_factor(c.rolling_friction, r_eff);
  if (m != ContactModel::hertz_mindlin)
    return 0.5 * c.k_n * delta * delta + 0.5 * c.k_t * h2 + 0.5 * kr * c.k_n * r2;
  const real a = std::sqrt(r_eff * delta);
  return 0.4 * c.k_hz * a * delta * delta + 0.5 * c.kt_hz * a * h2 + 0.5 * kr * c.k_hz * a * r2;
}

/// The law of model M, chosen at compile time (the force pass is instantiated per model).
template <ContactModel M, bool Update>
inline void contact_law(real nx, real ny, real nz, real delta, real vx, real vy, real vz, real ox,
                        real oy, real oz, const ContactCoef& k, real dt, real* h, real* F) {
  if constexpr (M != ContactModel::lammps_hooke_history)
    contact_force<Update>(nx, ny, nz, delta, vx, vy, vz, ox, oy, oz, k, dt, h, F);
  else
    lammps_hooke_history_force<Update>(nx, ny, nz, delta, vx, vy, vz, ox, oy, oz, k, dt, h, F);
}

}  // namespace sandflow::dem
