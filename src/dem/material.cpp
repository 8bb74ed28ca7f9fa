#include "dem/material.hpp"

namespace sandflow::dem {

namespace {
real harmonic(real a, real b) { return a == b ? a : 2 * a * b / (a + b); }
real mean(real a, real b) { return a == b ? a : 0.5 * (a + b); }
}  // namespace

HertzImpact hertz_impact(real alpha) {
  // RK4 on (x, x'); the force is zero once x <= 0 or once it would pull, so the grains then
  // separate at constant speed: the crossing of x = 0 interpolates linearly.
  const auto acc = [alpha](real x, real v) {
    if (x <= 0) return real(0);
    const real f = x * std::sqrt(x) + alpha * std::sqrt(std::sqrt(x)) * v;
    return f > 0 ? -f : real(0);
  };
  constexpr real h = 2.5e-4;
  real x = 0, v = 1, t = 0;
  for (;;) {
    const real a1 = acc(x, v);
    const real x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1, a2 = acc(x2, v2);
    const real x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2, a3 = acc(x3, v3);
    const real x4 = x + h * v3, v4 = v + h * a3, a4 = acc(x4, v4);
    const real xn = x + h / 6 * (v + 2 * v2 + 2 * v3 + v4);
    const real vn = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (xn <= 0 && t > 0) return {-vn, t + h * x / (x - xn)};
    x = xn, v = vn, t += h;
  }
}

real hertz_damping(real e) {
  if (e >= 1) return 0;
  real lo = 0, hi = 1;
  while (hertz_impact(hi).restitution > e) lo = hi, hi *= 2;
  while (hi - lo > 1e-10 * hi) {
    const real m = 0.5 * (lo + hi);
    (hertz_impact(m).restitution > e ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

real hertz_contact_time(real alpha, real k_hz, real r_eff, real m_eff, real v0) {
  const real K = k_hz * std::sqrt(r_eff);  // F = K delta^(3/2)
  return hertz_impact(alpha).duration * std::pow(m_eff / K, 0.4) * std::pow(v0, -0.2);
}

real effective_youngs(const Material& a, const Material& b) {
  return 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
              (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

real effective_shear(const Material& a, const Material& b) {
  return 1 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
              2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}

real model_contact_time(ContactModel m, const PairCoefficients& c, real m_eff, real r_eff,
                        real v0) {
  switch (m) {
    case ContactModel::clamped: return contact_time(c.gamma, c.k_n, m_eff);
    case ContactModel::lammps_hooke_history: return unclamped_contact_time(c.gamma_unclamped, c.k_n, m_eff);
    case ContactModel::hertz_mindlin: break;
  }
  return hertz_contact_time(c.alpha, c.k_hz, r_eff, m_eff, v0);
}

std::uint16_t MaterialTable::add(const Material& m) {
  materials_.push_back(m);
  rebuild_pairs();
  return static_cast<std::uint16_t>(materials_.size() - 1);
}

void MaterialTable::rebuild_pairs() {
  const std::size_t n = materials_.size();
  pairs_.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const Material& A = materials_[a];
      const Material& B = materials_[b];
      const bool hertz = A.youngs_modulus > 0 && B.youngs_modulus > 0;
      pairs_[a * n + b] = {harmonic(A.k_n, B.k_n), harmonic(A.k_t, B.k_t),
                           mean(damping_ratio(A.restitution), damping_ratio(B.restitution)),
                           mean(A.friction, B.friction),
                           mean(A.tangential_damping, B.tangential_damping),
                           mean(unclamped_damping_ratio(A.restitution),
                                unclamped_damping_ratio(B.restitution)),
                           hertz ? 4.0 / 3.0 * effective_youngs(A, B) : 0,
                           hertz ? 8 * effective_shear(A, B) : 0,
                           hertz ? mean(hertz_damping(A.restitution), hertz_damping(B.restitution)) : 0,
                           mean(A.rolling_friction, B.rolling_friction),
                           mean(A.rolling_damping, B.rolling_damping)};
    }
}

}  // namespace sandflow::dem
