#pragma once
// Transport conditions of a run (the paper's Table 2 and regime figure): the shear-velocity
// decomposition, the Shields parameter against its critical value, the settling velocity, and
// the empirical entrainment functions the measured rates are compared with. SI units.
#include <vector>

#include "core/types.hpp"

namespace sandflow::analysis {

inline constexpr real gravity = 9.81;  // [m/s^2]

struct Sediment {
  real d = 0;                                         // grain diameter d_p [m]
  real rho_s = 0;                                     // grain density [kg/m^3]
  real rho_f = 0;                                     // fluid density [kg/m^3]
  real nu = 0;                                        // kinematic viscosity [m^2/s]
  real R() const { return (rho_s - rho_f) / rho_f; }  // submerged specific gravity R_s
  real sqrt_gRd() const;                              // velocity scale of q* [m/s]
  real Re_p() const;                                  // d sqrt(g R_s d) / nu
  real D_star() const;                                // eq. 12: d ((s - 1) g / nu^2)^(1/3)
};

/// Critical Shields parameter from Brownlie's fit of the Shields curve in terms of Re_p (as in
/// Garcia 2008, eq. 2.59): 0.22 Re_p^-0.6 + 0.06 exp(-17.77 Re_p^-0.6). For the paper's grains
/// (Re_p = 43) it gives 0.0324, Table 2's 0.032.
real shields_critical(real Re_p);
/// Shields parameter theta = u*^2 / (g R_s d).
real shields(const Sediment& s, real u_star);
/// Terminal settling velocity of a lone grain with Dallavalle's drag C_d = (0.63 +
/// 4.8/sqrt(Re))^2, Re = w d / nu (the drag law the paper's eqs. 4-7 reduce to).
real settling_velocity(const Sediment& s);
/// Transport stage T, eq. 13: (u*'^2 - u*cr^2) / u*cr^2, u*cr from shields_critical.
real transport_stage(const Sediment& s, real u_star_skin);
/// van Rijn's (1984) reference level a [m]: half the bedform height (eq. 11's d / H_d is
/// 0.5 d / a with a = H_d / 2), bounded below as he bounds it, by the bed roughness k_s and by
/// 0.01 of the flow depth. Without the bound eps_s,cr grows without limit as H_d -> 0 (12.8 on
/// the demo's flat bed), and no iso-surface separates the bed load from the suspended load.
real reference_level(real bedform_height, real k_s, real depth);
/// van Rijn's critical concentration eps_s,cr, eq. 11 written with the reference level a:
/// 0.015 (d / a) T^1.5 / D*^0.3, which is 0.03 (d / H_d) T^1.5 / D*^0.3 for a = H_d / 2.
real critical_concentration(const Sediment& s, real u_star_skin, real reference_level);

/// Shear velocity from a mean wall shear stress tau [Pa]: sqrt(tau / rho_f).
real shear_velocity(real tau, real rho_f);
/// Shear-velocity decomposition u*^2 = u*'^2 + u*''^2 (u*'' = 0 when u* <= u*').
struct ShearDecomposition {
  real total = 0, skin = 0, form = 0;
  real form_share() const { return total > 0 ? form * form / (total * total) : 0; }
};
ShearDecomposition decompose_shear(real u_star_total, real u_star_skin);

/// Empirical entrainment (pick-up) rates as volume fluxes per unit bed area [m/s]:
/// van Rijn (1984): 0.00033 D*^0.3 T^1.5 sqrt(g R_s d);
/// Smith & McLean (1977): w_s 0.65 gamma0 T / (1 + gamma0 T), gamma0 = 2.4e-3;
/// Garcia & Parker (1991): w_s A Z^5 / (1 + A Z^5 / 0.3), A = 1.3e-7, Z = (u*'/w_s) Re_p^0.6.
real entrainment_van_rijn(const Sediment& s, real u_star_skin);
real entrainment_smith_mclean(const Sediment& s, real u_star_skin, real w_s);
real entrainment_garcia_parker(const Sediment& s, real u_star_skin, real w_s);

/// The Shields diagram's curves over a range of D*, for grains of the same R_s and nu as `s`
/// (diameters d = D* (nu^2 / (R_s g))^(1/3)): theta_cr, and the Shields parameters at which
/// u*/w_s reaches van Rijn's (1984) suspension criterion (4/D* for D* <= 10, 0.4 above) and
/// Bagnold's (1966) u* = w_s.
struct ShieldsCurves {
  std::vector<real> d_star, theta_cr, theta_susp_van_rijn, theta_susp_bagnold;
};
ShieldsCurves shields_curves(const Sediment& s, real d_star_lo, real d_star_hi, int n);

}  // namespace sandflow::analysis
