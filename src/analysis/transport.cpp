#include "analysis/transport.hpp"

#include <algorithm>
#include <cmath>

namespace sandflow::analysis {

real Sediment::sqrt_gRd() const { return std::sqrt(gravity * R() * d); }
real Sediment::Re_p() const { return d * sqrt_gRd() / nu; }
real Sediment::D_star() const { return d * std::cbrt(R() * gravity / (nu * nu)); }

real shields_critical(real Re_p) {
  const real r = std::pow(Re_p, -0.6);
  return 0.22 * r + 0.06 * std::exp(-17.77 * r);
}

real shields(const Sediment& s, real u_star) { return u_star * u_star / (gravity * s.R() * s.d); }

real settling_velocity(const Sediment& s) {
  // Balance of submerged weight and drag: (pi/6) d^3 (rho_s - rho_f) g =
  // C_d(Re) (pi/8) rho_f d^2 w^2; fixed-point on w (C_d decreases with w: converges fast).
  real w = std::sqrt(4.0 / 3.0 * s.R() * gravity * s.d / 0.4);
  for (int it = 0; it < 200; ++it) {
    const real re = w * s.d / s.nu;
    const real cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    const real next = std::sqrt(4.0 / 3.0 * s.R() * gravity * s.d / cd);
    if (std::abs(next - w) < 1e-14 * w) return next;
    w = 0.5 * (w + next);
  }
  return w;
}

real transport_stage(const Sediment& s, real u_star_skin) {
  const real ucr2 = shields_critical(s.Re_p()) * gravity * s.R() * s.d;
  return (u_star_skin * u_star_skin - ucr2) / ucr2;
}

real reference_level(real bedform_height, real k_s, real depth) {
  return std::max({0.5 * bedform_height, k_s, 0.01 * depth});
}

real critical_concentration(const Sediment& s, real u_star_skin, real reference_level) {
  const real T = std::max<real>(transport_stage(s, u_star_skin), 0);
  return 0.015 * (s.d / reference_level) * std::pow(T, 1.5) / std::pow(s.D_star(), 0.3);
}

real shear_velocity(real tau, real rho_f) { return std::sqrt(std::max<real>(tau, 0) / rho_f); }

ShearDecomposition decompose_shear(real u_star_total, real u_star_skin) {
  const real f2 = u_star_total * u_star_total - u_star_skin * u_star_skin;
  return {u_star_total, u_star_skin, std::sqrt(std::max<real>(f2, 0))};
}

real entrainment_van_rijn(const Sediment& s, real u_star_skin) {
  const real T = std::max<real>(transport_stage(s, u_star_skin), 0);
  return 0.00033 * std::pow(s.D_star(), 0.3) * std::pow(T, 1.5) * s.sqrt_gRd();
}

real entrainment_smith_mclean(const Sediment& s, real u_star_skin, real w_s) {
  const real T = std::max<real>(transport_stage(s, u_star_skin), 0);
  const real g0 = 2.4e-3;
  return w_s * 0.65 * g0 * T / (1 + g0 * T);
}

real entrainment_garcia_parker(const Sediment& s, real u_star_skin, real w_s) {
  const real z = u_star_skin / w_s * std::pow(s.Re_p(), 0.6);
  const real az5 = 1.3e-7 * std::pow(z, 5);
  return w_s * az5 / (1 + az5 / 0.3);
}

ShieldsCurves shields_curves(const Sediment& s, real d_star_lo, real d_star_hi, int n) {
  ShieldsCurves c;
  const real scale = std::cbrt(s.nu * s.nu / (s.R() * gravity));  // d per unit D*
  for (int i = 0; i < n; ++i) {
    const real ds = d_star_lo * std::pow(d_star_hi / d_star_lo, static_cast<real>(i) / (n - 1));
    Sediment g = s;
    g.d = ds * scale;
    const real ws = settling_velocity(g);
    const real ratio = ds <= 10 ? 4 / ds : 0.4;
    c.d_star.push_back(ds);
    c.theta_cr.push_back(shields_critical(g.Re_p()));
    c.theta_susp_van_rijn.push_back(shields(g, ratio * ws));
    c.theta_susp_bagnold.push_back(shields(g, ws));
  }
  return c;
}

}  // namespace sandflow::analysis
