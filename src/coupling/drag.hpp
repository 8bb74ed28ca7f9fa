#pragma once
// Drag laws: each gives the drag coefficient K [kg/s] of one grain, f_drag = K (U_f - u_p), from
// (eps_f, |U_f - u_p|, d, rho_f, nu). U_f is the interstitial fluid velocity at the grain centre
// (the superficial velocity is eps_f U_f).
//
// How eps_f enters. A published law gives the momentum-exchange coefficient beta per unit volume
// of mixture in the form where the fluid feels -eps_f grad p and the grain -V_p grad p besides
// the drag ("model A"). sandflow's fluid equation is the paper's "model B" (the whole pressure
// gradient acts on the fluid, DESIGN.md section 2), whose grain force is that drag divided by
// eps_f (paper eq. 3):
//     K = V_p beta / (eps_s eps_f),  i.e. n K = beta / eps_f,  n = eps_s / V_p grains per volume.
// Every law below returns this K. Consequences the tests check: a lone grain (eps_f -> 1) settles
// where K w = (rho_s - rho_f) V_p g; through a fixed bed the fluid loses, per unit volume,
// n K U_i = n K U_s / eps_f (U_i interstitial, U_s = eps_f U_i superficial), which is the bed's
// pressure drop per unit length; for Gidaspow below eps_f = 0.8 that is Ergun's equation.
//
// The config string is turned into a DragLaw once; kernels take the law as a template parameter
// (with_drag_law dispatches outside the loop), so the call operator inlines.
#include <cmath>
#include <string>

#include "core/types.hpp"

namespace sandflow::coupling {

enum class DragLaw { syamlal_obrien, di_felice, gidaspow, beetstra };

/// "syamlal_obrien", "di_felice", "gidaspow", "beetstra"; anything else is an InputError listing them.
DragLaw drag_law_from_string(const std::string& s);
const char* to_string(DragLaw law);

/// The fluid's density [kg/m^3] and kinematic viscosity [m^2/s].
struct FluidProps {
  real rho_f, nu;
};

inline real sphere_volume(real d) { return pi / 6 * d * d * d; }

/// Syamlal & O'Brien (MFIX, 1993) with the Garside & Al-Dibouni (1977) velocity-ratio correction:
/// paper eqs. 3-7. Inputs eps_f, slip |U_f - u_p|, d, rho_f, nu.
///   Re = d |U_f - u_p| / nu (eq. 5 with the fluid density: the seed prints rho_s there),
///   A = eps_f^4.14, B = 0.8 eps_f^1.28 (eps_f <= 0.85) or eps_f^2.65 (eq. 7),
///   Gamma = 0.5 (A - 0.06 Re + sqrt((0.06 Re)^2 + 0.12 Re (2B - A) + A^2)) (eq. 6),
///   C_d = (0.63 + 4.8 sqrt(Gamma / Re))^2 (eq. 4 as in MFIX and Dallavalle; the seed prints 0.48),
///   K = (3/4) C_d rho_f |U_f - u_p| V_p / (Gamma^2 d) (eqs. 3-4: beta V_p / (eps_s eps_f)).
/// C_d |U_f - u_p| = (0.63 sqrt(slip) + 4.8 sqrt(Gamma nu / d))^2 keeps K finite at zero slip.
/// eps_f -> 1: Gamma = 1, Dallavalle's single-sphere drag.
struct SyamlalOBrien {
  real operator()(real eps_f, real slip, real d, real rho_f, real nu) const {
    const real re = d * slip / nu;
    const real a = std::pow(eps_f, 4.14);
    const real b = eps_f <= 0.85 ? 0.8 * std::pow(eps_f, 1.28) : std::pow(eps_f, 2.65);
    const real r = 0.06 * re;
    const real gam = 0.5 * (a - r + std::sqrt(r * r + 0.12 * re * (2 * b - a) + a * a));
    const real s = 0.63 * std::sqrt(slip) + 4.8 * std::sqrt(gam * nu / d);
    return 0.75 * s * s * rho_f * sphere_volume(d) / (gam * gam * d);
  }
};

/// Di Felice (1994), in the form of Xu & Yu (1997): inputs eps_f, slip, d, rho_f, nu.
///   Re = eps_f d |U_f - u_p| / nu (superficial slip),
///   C_d0 = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle),
///   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),
///   model-A drag f = (pi/8) C_d0 rho_f d^2 eps_f^2 |U_f - u_p| (U_f - u_p) eps_f^-chi,
///   K = f / (eps_f (U_f - u_p)) = (pi/8) C_d0 rho_f d^2 |U_f - u_p| eps_f^(1 - chi).
/// C_d0 |U_f - u_p| eps_f = (0.63 sqrt(eps_f slip) + 4.8 sqrt(nu / d))^2 at any slip; at Re = 0
/// chi -> 3.7 (the exponential vanishes). eps_f -> 1: Dallavalle's single-sphere drag.
struct DiFelice {
  real operator()(real eps_f, real slip, real d, real rho_f, real nu) const {
    const real re = eps_f * d * slip / nu;
    const real l = 1.5 - std::log10(re);
    const real chi = re > 0 ? 3.7 - 0.65 * std::exp(-0.5 * l * l) : 3.7;
    const real s = 0.63 * std::sqrt(eps_f * slip) + 4.8 * std::sqrt(nu / d);
    return pi / 8 * s * s * rho_f * d * d * std::pow(eps_f, -chi);
  }
};

/// Gidaspow (1994): Ergun (1952) below eps_f = 0.8, Wen & Yu (1966) above. Inputs eps_f, slip,
/// d, rho_f, nu; mu = rho_f nu, eps_s = 1 - eps_f, Re = d |U_f - u_p| / nu.
///   eps_f < 0.8:  beta = 150 eps_s^2 mu / (eps_f d^2) + 1.75 eps_s rho_f |U_f - u_p| / d,
///                 K = V_p / eps_f (150 eps_s mu / (eps_f d^2) + 1.75 rho_f |U_f - u_p| / d);
///   eps_f >= 0.8: beta = (3/4) C_d eps_s eps_f rho_f |U_f - u_p| eps_f^-2.65 / d,
///                 C_d = 24 / (eps_f Re) (1 + 0.15 (eps_f Re)^0.687) for eps_f Re < 1000, else 0.44,
///                 K = (3/4) C_d rho_f |U_f - u_p| V_p eps_f^-2.65 / d.
/// eps_f -> 1: Schiller & Naumann's single-sphere drag, 3 pi mu d (1 + 0.15 Re^0.687).
struct Gidaspow {
  real operator()(real eps_f, real slip, real d, real rho_f, real nu) const {
    const real mu = rho_f * nu, v = sphere_volume(d);
    if (eps_f < 0.8)
      return v / eps_f * (150 * (1 - eps_f) * mu / (eps_f * d * d) + 1.75 * rho_f * slip / d);
    const real re = eps_f * d * slip / nu;
    const real cd_slip = re < 1000 ? 24 * nu / (eps_f * d) * (1 + 0.15 * std::pow(re, 0.687))
                                   : 0.44 * slip;  // C_d |U_f - u_p|
    return 0.75 * cd_slip * rho_f * v * std::pow(eps_f, -2.65) / d;
  }
};

/// Beetstra, van der Hoef & Kuipers (2007), fitted to lattice-Boltzmann flow through random
/// arrays of spheres. Inputs eps_f, slip, d, rho_f, nu; phi = 1 - eps_f, Re = eps_f d |U_f - u_p| / nu
/// (superficial). The normalised drag
///   F = 10 phi / eps_f^2 + eps_f^2 (1 + 1.5 sqrt(phi))
///     + 0.413 Re / (24 eps_f^2) (1 / eps_f + 3 phi eps_f + 8.4 Re^-0.343)
///                               / (1 + 10^(3 phi) Re^(-(1 + 4 phi) / 2))
/// gives the model-A drag 3 pi mu d eps_f |U_f - u_p| F, so K = 3 pi mu d F (eps_f cancels).
/// eps_f -> 1: F = 1 + 0.413 Re / 24 (1 + 8.4 Re^-0.343) / (1 + Re^-0.5), Stokes at Re -> 0.
struct Beetstra {
  real operator()(real eps_f, real slip, real d, real rho_f, real nu) const {
    const real phi = 1 - eps_f, e2 = eps_f * eps_f, re = eps_f * d * slip / nu;
    real f = 10 * phi / e2 + e2 * (1 + 1.5 * std::sqrt(phi));
    if (re > 0)
      f += 0.413 * re / (24 * e2) * (1 / eps_f + 3 * phi * eps_f + 8.4 * std::pow(re, -0.343)) /
           (1 + std::pow(10.0, 3 * phi) * std::pow(re, -0.5 * (1 + 4 * phi)));
    return 3 * pi * rho_f * nu * d * f;
  }
};

/// Calls f with the law's functor, so that code templated on it is dispatched once.
template <class F>
decltype(auto) with_drag_law(DragLaw law, F&& f) {
  switch (law) {
    case DragLaw::di_felice: return f(DiFelice{});
    case DragLaw::gidaspow: return f(Gidaspow{});
    case DragLaw::beetstra: return f(Beetstra{});
    case DragLaw::syamlal_obrien: break;
  }
  return f(SyamlalOBrien{});
}

}  // namespace sandflow::coupling
