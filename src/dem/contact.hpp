#pragma once
// The contact law, one inline kernel shared by grain-grain and grain-wall contacts (no virtual
// calls): linear spring-dashpot normal force, tangential spring with history and Coulomb limit
// (Cundall & Strack 1979; paper sec. 2, eq. 1).
#include <algorithm>
#include <cmath>

#include "core/types.hpp"

namespace sandflow::dem {

/// Constants of one contact. eta_n = 2 gamma sqrt(m_eff k_n) from the contact's own effective
/// mass; eta_t = tangential_damping * eta_n.
struct ContactCoef {
  real k_n, k_t, mu, eta_n, eta_t;
};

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
  F[0] = fn * nx + ftx;
  F[1] = fn * ny + fty;
  F[2] = fn * nz + ftz;
  F[3] = ny * ftz - nz * fty;
  F[4] = nz * ftx - nx * ftz;
  F[5] = nx * fty - ny * ftx;
}

}  // namespace sandflow::dem
