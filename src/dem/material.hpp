#pragma once
// Grain materials and the contact coefficients derived from them: the linear spring-dashpot
// (paper sec. 2, Cundall & Strack 1979, Tsuji et al. 1993) and Hertz-Mindlin with the damping
// of Tsuji et al. (1992). Grain size is not a material property: the radius is per grain, so
// the damping coefficient is formed per contact from the contact's own effective mass (see
// contact_coef in contact.hpp: eta_n = 2 gamma sqrt(m_eff k_n) for the linear springs).
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace sandflow::dem {

struct Material {
  real density = 2500.0;       // [kg/m^3]
  real k_n = 200.0;            // normal spring stiffness [N/m]
  real k_t = 200.0 * 2 / 7;    // tangential spring stiffness [N/m]
  real restitution = 0.3;      // normal coefficient of restitution e, in (0, 1]
  real friction = 0.4;         // Coulomb friction coefficient mu, >= 0
  real tangential_damping = 0.5;  // eta_t / eta_n (LAMMPS gamma_t = gamma_n / 2)
  real youngs_modulus = 0;     // Y [Pa] of the Hertz-Mindlin model (0: not given)
  real poisson_ratio = 0.25;   // nu of the Hertz-Mindlin model, in [0, 0.5)
  real rolling_friction = 0;   // mu_r of the rolling resistance (contact.hpp), >= 0; 0: none
  real rolling_damping = 0.3;  // eta_r: the rolling dashpot's fraction of critical, in [0, 1]
};

/// Restitution of the linear spring-dashpot whose normal force is clamped at zero (no
/// attraction), for damping ratio zeta < 1. With x(t) = v0/w_d exp(-zeta w t) sin(w_d t) the
/// force k x + eta x' vanishes at w_d t* = pi - 2 asin(zeta), where x' = -v0 exp(-zeta w t*);
/// the grains then separate freely, so e = exp(-zeta (pi - 2 asin zeta) / sqrt(1 - zeta^2)).
/// (The unclamped model gives exp(-zeta pi / sqrt(1 - zeta^2)), i.e. gamma = -ln e /
/// sqrt(pi^2 + ln^2 e); with the clamp that gamma would give e = 0.397 for e = 0.3.)
/// The range is (exp(-2), 1]: exp(-2) is the limit zeta -> 1.
inline real clamped_restitution(real zeta) {
  return std::exp(-zeta * (pi - 2 * std::asin(zeta)) / std::sqrt(1 - zeta * zeta));
}
inline constexpr real min_restitution = 0.1353352832366127;  // exp(-2)

/// The damping ratio gamma that gives restitution e with the clamped normal force: the
/// inverse of clamped_restitution (monotone), by bisection to round-off. 0 for e = 1.
inline real damping_ratio(real e) {
  if (e >= 1) return 0;
  real a = 0, b = 1;
  for (int it = 0; it < 200 && b - a > 1e-16; ++it) {
    const real m = 0.5 * (a + b);
    (clamped_restitution(m) > e ? a : b) = m;
  }
  return 0.5 * (a + b);
}

/// Duration of a binary contact (first touch to separation, overlap back to zero) of the
/// clamped linear spring-dashpot: t_c = (pi - 2 asin gamma + sin(2 asin gamma)) / w_d with
/// w_d = sqrt(k_n/m_eff - (eta_n/(2 m_eff))^2) = sqrt(k_n/m_eff) sqrt(1 - gamma^2): the force
/// phase to w_d t*, then free separation over x(t*)/|x'(t*)| = sin(w_d t*)/w_d.
inline real contact_time(real gamma, real k_n, real m_eff) {
  const real wd = std::sqrt(k_n / m_eff) * std::sqrt(1 - gamma * gamma);
  const real a = std::asin(gamma);
  return (pi - 2 * a + std::sin(2 * a)) / wd;
}
inline real contact_time(const Material& m, real m_eff) {
  return contact_time(damping_ratio(m.restitution), m.k_n, m_eff);
}

/// The damping ratio that gives restitution e when the normal force is not clamped (LAMMPS
/// gran/hooke/history): e = exp(-zeta pi / sqrt(1 - zeta^2)) inverted, zeta = -ln e /
/// sqrt(pi^2 + ln^2 e). 0 for e = 1.
inline real unclamped_damping_ratio(real e) {
  if (e >= 1) return 0;
  const real l = std::log(e);
  return -l / std::sqrt(pi * pi + l * l);
}

/// Duration of a binary contact with the unclamped force: the overlap is a damped half
/// oscillation, t_c = pi / w_d, w_d = sqrt(k_n/m_eff) sqrt(1 - zeta^2).
inline real unclamped_contact_time(real zeta, real k_n, real m_eff) {
  return pi / (std::sqrt(k_n / m_eff) * std::sqrt(1 - zeta * zeta));
}

/// Hertz-Mindlin with Tsuji et al.'s (1992) damping, clamped as contact_force: with the
/// contact radius a = sqrt(R* delta) (R* = r_i r_j / (r_i + r_j), r_i against a wall),
///   F_n = max(0, k_n(delta) delta - eta_n v_n),  k_n(delta) = 4/3 Y* a,
///   k_t(delta) = 8 G* a (Mindlin's no-slip stiffness),  eta_n = alpha sqrt(m_eff k_n(delta)),
/// i.e. eta_n = alpha sqrt(m_eff K) delta^(1/4) for F = K delta^(3/2). In x = delta / x0,
/// t = t' v0 / x0 with x0 = (m_eff v0^2 / K)^(2/5), an impact at v0 obeys
///   x'' = -max(0, x^(3/2) + alpha x^(1/4) x'),  x(0) = 0, x'(0) = 1,
/// free of v0: e depends on alpha alone, and t_c = tau(alpha) (m_eff / K)^(2/5) v0^(-1/5).
/// hertz_impact integrates it (RK4, step 2.5e-4: e and tau to ~1e-6; the x^(1/4) at touch
/// lowers the order to ~1.25); tau(0) = 3.2181, Hertz's elastic 2.868 (m_eff^2/(R* Y*^2
/// v0))^(1/5) (Johnson 1985, eq. 11.24).
struct HertzImpact {
  real restitution, duration;  // e and tau of the dimensionless impact
};
HertzImpact hertz_impact(real alpha);

/// The alpha that gives restitution e (hertz_impact inverted by bisection; e decreases with
/// alpha): 0 for e = 1.
real hertz_damping(real e);

/// Contact time of a Hertz-Mindlin impact at speed v0 between grains of effective radius and
/// mass r_eff, m_eff, with k_hz = 4/3 Y* (and the alpha of the contact).
real hertz_contact_time(real alpha, real k_hz, real r_eff, real m_eff, real v0);

/// Y* and G* of a pair of materials (Johnson 1985): 1/Y* = (1 - nu_a^2)/Y_a + (1 - nu_b^2)/Y_b,
/// 1/G* = 2 (2 - nu_a)(1 + nu_a)/Y_a + 2 (2 - nu_b)(1 + nu_b)/Y_b (a wall: the grain's own
/// material on both sides).
real effective_youngs(const Material& a, const Material& b);
real effective_shear(const Material& a, const Material& b);

/// The contact law ([dem] contact_model; docs/dem.md): today's clamped spring-dashpot, LAMMPS
/// pair gran/hooke/history reproduced, or Hertz-Mindlin (contact.hpp).
enum class ContactModel : std::uint8_t { clamped, lammps_hooke_history, hertz_mindlin };

/// Contact coefficients of a pair of materials (index a*count+b). Identical materials give the
/// material's own values; different ones combine as: k harmonic mean 2ab/(a+b) (springs in
/// series of the two halves), gamma, mu and the tangential damping ratio arithmetic means.
/// Hertz-Mindlin: k_hz = 4/3 Y*, kt_hz = 8 G* (effective_youngs, effective_shear), alpha the
/// mean of the two materials' hertz_damping (0 when a material has no Young's modulus).
/// Rolling resistance: mu_r and eta_r arithmetic means.
struct PairCoefficients {
  real k_n, k_t, gamma, friction, tangential_damping;
  real gamma_unclamped;  // the damping ratio of the unclamped model (unclamped_damping_ratio)
  real k_hz, kt_hz, alpha;
  real rolling_friction, rolling_damping;
};

/// What a contact model forms eta_n = g sqrt(m_eff k) with: g = 2 gamma and k = k_n for the
/// linear models (each model's own inverse of the restitution, so that e holds in both), g =
/// alpha and k = k_n(delta) for Hertz-Mindlin.
inline real model_damping_factor(ContactModel m, const PairCoefficients& c) {
  return m == ContactModel::clamped ? 2.0 * c.gamma
         : m == ContactModel::lammps_hooke_history ? 2.0 * c.gamma_unclamped
                                                   : c.alpha;
}
/// The stiffness a contact model's pair pass scales (Hertz-Mindlin: by a = sqrt(R* delta)).
inline real model_normal_stiffness(ContactModel m, const PairCoefficients& c) {
  return m == ContactModel::hertz_mindlin ? c.k_hz : c.k_n;
}
inline real model_tangential_stiffness(ContactModel m, const PairCoefficients& c) {
  return m == ContactModel::hertz_mindlin ? c.kt_hz : c.k_t;
}

/// The duration of a binary contact of two grains of a material pair under a model, for the
/// time-step check: m_eff and r_eff of the pair; Hertz-Mindlin at impact speed v0 (t_c falls
/// as v0^(-1/5)).
real model_contact_time(ContactModel m, const PairCoefficients& c, real m_eff, real r_eff,
                        real v0);

class MaterialTable {
 public:
  std::uint16_t add(const Material& m);
  std::size_t size() const { return materials_.size(); }
  const Material& operator[](std::size_t i) const { return materials_[i]; }
  const PairCoefficients& pair(std::size_t a, std::size_t b) const {
    return pairs_[a * materials_.size() + b];
  }
  const std::vector<PairCoefficients>& pairs() const { return pairs_; }
  void clear() { materials_.clear(); pairs_.clear(); }

 private:
  void rebuild_pairs();
  std::vector<Material> materials_;
  std::vector<PairCoefficients> pairs_;
};

}  // namespace sandflow::dem
