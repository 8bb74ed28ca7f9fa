// Drag laws: single-sphere limits, the lone grain's terminal velocity, the fixed-bed pressure drop
// against Ergun, and the config names.
#include "coupling/drag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../input_error.hpp"
#include "coupling/root.hpp"
#include "coupling/settling.hpp"

using namespace sandflow;
using namespace sandflow::coupling;

namespace {

constexpr real rho_f = 1000, rho_s = 2500, d = 0.5e-3, g = 9.81;

// Single-sphere drag coefficient K = (pi/8) C_d rho_f d^2 |slip| of the drag (1/2) C_d rho_f
// (pi d^2 / 4) |slip| slip.
real sphere_k(real cd, real slip) { return pi / 8 * cd * rho_f * d * d * slip; }
real dallavalle(real re) {
  const real s = 0.63 + 4.8 / std::sqrt(re);
  return s * s;
}
// Beetstra et al.'s fit at phi = 0, normalised by Stokes' 3 pi mu d.
real beetstra_single(real re) {
  return 1 + 0.413 * re / 24 * (1 + 8.4 * std::pow(re, -0.343)) / (1 + 1 / std::sqrt(re));
}
real schiller_naumann(real re) { return re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44; }

// Ergun (1952): pressure drop per unit length through a fixed bed at superficial velocity us.
real ergun(real eps, real us, real nu) {
  const real es = 1 - eps, mu = rho_f * nu;
  return 150 * mu * es * es * us / (eps * eps * eps * d * d) +
         1.75 * rho_f * es * us * us / (eps * eps * eps * d);
}

// The drag law's own fixed-bed pressure drop: n K U_i, U_i = U_s / eps_f the interstitial slip.
template <class Law>
real bed_drop(Law law, real eps, real us, real nu) {
  const real n = (1 - eps) / sphere_volume(d), ui = us / eps;
  return n * law(eps, ui, d, rho_f, nu) * ui;
}

}  // namespace

// eps_f -> 1 is the lone sphere: Dallavalle (Syamlal-O'Brien, Di Felice), Schiller-Naumann
// (Gidaspow's Wen & Yu branch), Beetstra's fit at phi = 0. The laws are rearranged algebraically (C_d |slip| as a square,
// Gamma = 1 through sqrt((1 + 0.06 Re)^2)), so they agree to a few ulps: 1e-12 relative.
TEST(DragLaw, SingleSphereLimits) {
  const real nu = 1e-6;
  for (real re : {0.01, 0.1, 1.0, 10.0, 100.0, 999.0, 2000.0, 1e4}) {
    const real slip = re * nu / d;
    const real kd = sphere_k(dallavalle(re), slip), ks = sphere_k(schiller_naumann(re), slip);
    EXPECT_NEAR(SyamlalOBrien{}(1.0, slip, d, rho_f, nu) / kd, 1, 1e-12) << re;
    EXPECT_NEAR(DiFelice{}(1.0, slip, d, rho_f, nu) / kd, 1, 1e-12) << re;
    EXPECT_NEAR(Gidaspow{}(1.0, slip, d, rho_f, nu) / ks, 1, 1e-12) << re;
    EXPECT_NEAR(Beetstra{}(1.0, slip, d, rho_f, nu) / (3 * pi * rho_f * nu * d * beetstra_single(re)), 1,
                1e-12) << re;
  }
  // Zero slip: the Stokes-regime limits, finite: 2.88 pi mu d (Dallavalle's 4.8^2 / 8),
  // 3 pi mu d (Schiller-Naumann).
  const real mu = rho_f * nu;
  EXPECT_NEAR(SyamlalOBrien{}(1.0, 0, d, rho_f, nu) / (2.88 * pi * mu * d), 1, 1e-12);
  EXPECT_NEAR(DiFelice{}(1.0, 0, d, rho_f, nu) / (2.88 * pi * mu * d), 1, 1e-12);
  EXPECT_NEAR(Gidaspow{}(1.0, 0, d, rho_f, nu) / (3 * pi * mu * d), 1, 1e-12);
  EXPECT_NEAR(Beetstra{}(1.0, 0, d, rho_f, nu) / (3 * pi * mu * d), 1, 1e-12);
}

// Hindrance: every law raises a grain's drag as the suspension gets denser (eps_f 0.9 -> 0.4),
// at fixed slip; Syamlal-O'Brien by 1/Gamma^2 with Gamma -> eps_f^4.14 at low Re.
TEST(DragLaw, DragGrowsWithSolidFraction) {
  const real nu = 1e-6, slip = 0.01;
  real prev_so = 0, prev_df = 0, prev_gi = 0, prev_be = 0;
  for (real eps : {0.95, 0.9, 0.7, 0.5, 0.4}) {
    const real so = SyamlalOBrien{}(eps, slip, d, rho_f, nu);
    const real df = DiFelice{}(eps, slip, d, rho_f, nu);
    const real gi = Gidaspow{}(eps, slip, d, rho_f, nu);
    EXPECT_GT(so, prev_so);
    EXPECT_GT(df, prev_df);
    const real be = Beetstra{}(eps, slip, d, rho_f, nu);
    EXPECT_GT(gi, prev_gi);
    EXPECT_GT(be, prev_be);
    prev_so = so, prev_df = df, prev_gi = gi, prev_be = be;
  }
  // Low-Re Syamlal-O'Brien: K(eps) / K(1) -> 1 / eps^4.14 (Gamma = A at Re = 0).
  const real eps = 0.6;
  EXPECT_NEAR(SyamlalOBrien{}(eps, 0, d, rho_f, nu) / SyamlalOBrien{}(1, 0, d, rho_f, nu) *
                  std::pow(eps, 4.14), 1, 1e-12);
}

// Zero slip in a suspension, each law's closed form (1e-12 relative): Syamlal-O'Brien
// 2.88 pi mu d / eps_f^4.14 (Gamma = A), Di Felice 2.88 pi mu d eps_f^-3.7 (chi = 3.7 at Re = 0),
// Wen & Yu 3 pi mu d eps_f^-3.65 (eps_f >= 0.8), Ergun 150 eps_s mu V_p / (eps_f d)^2, Beetstra
// 3 pi mu d (10 phi / eps_f^2 + eps_f^2 (1 + 1.5 sqrt(phi))).
TEST(DragLaw, ZeroSlipSuspensionLimits) {
  const real nu = 1e-6, mu = rho_f * nu;
  for (real eps : {0.45, 0.6, 0.85, 0.95}) {
    const real dal = 2.88 * pi * mu * d;
    EXPECT_NEAR(SyamlalOBrien{}(eps, 0, d, rho_f, nu) / (dal / std::pow(eps, 4.14)), 1, 1e-12);
    EXPECT_NEAR(DiFelice{}(eps, 0, d, rho_f, nu) / (dal * std::pow(eps, -3.7)), 1, 1e-12);
    const real gi = eps >= 0.8 ? 3 * pi * mu * d * std::pow(eps, -3.65)
                               : 150 * (1 - eps) * mu * sphere_volume(d) / (eps * eps * d * d);
    EXPECT_NEAR(Gidaspow{}(eps, 0, d, rho_f, nu) / gi, 1, 1e-12) << eps;
    const real phi = 1 - eps;
    const real be = 3 * pi * mu * d * (10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi)));
    EXPECT_NEAR(Beetstra{}(eps, 0, d, rho_f, nu) / be, 1, 1e-12) << eps;
  }
}

// The bisection finds cbrt(2) to its tolerance and refuses an interval without a sign change.
TEST(BracketedRoot, FindsRootAndChecksBracket) {
  const auto f = [](real x) { return x * x * x - 2; };
  EXPECT_NEAR(bracketed_root(f, 0, 2, 1e-14), std::cbrt(2.0), 1e-14);
  EXPECT_NEAR(bracketed_root(f, 2, 0, 1e-14), std::cbrt(2.0), 1e-14);
  EXPECT_THROW(bracketed_root(f, 2, 3, 1e-12), RunError);
}

// Dallavalle's balance (pi/8) rho_f d^2 (0.63 w + 4.8 sqrt(nu w / d))^2 = weight is a quadratic
// in sqrt(w): the closed form that the lone grain (eps_f = 1, Gamma = 1) must reproduce.
namespace {
real dallavalle_settling(real nu) {
  const real weight = (rho_s - rho_f) * sphere_volume(d) * g;
  const real a = 0.63, b = 4.8 * std::sqrt(nu / d), c = std::sqrt(8 * weight / (pi * rho_f * d * d));
  const real s = (-b + std::sqrt(b * b + 4 * a * c)) / (2 * a);
  return s * s;
}
}  // namespace

// The paper's grains alone with Syamlal-O'Brien: the root finder's answer equals Dallavalle's
// closed form (1e-10 relative: the bisection stops at 1e-12 of its bracket), and for Table 1's
// nu = 1.5e-6 it lies in the 0.057-0.06 m/s of the paper (Table 1: 0.06). Table 2's nu = 1e-6
// (its Re_p = 43) gives 0.068 m/s with the same law.
TEST(SettlingVelocity, PaperGrainsSyamlalOBrien) {
  for (real nu : {1e-6, 1.5e-6}) {
    const real w = settling_velocity(DragLaw::syamlal_obrien, 1, {d, rho_s}, {rho_f, nu}, g);
    std::printf("Syamlal-O'Brien lone grain, nu = %g: w_s = %.5f m/s\n", nu, w);
    EXPECT_NEAR(w / dallavalle_settling(nu), 1, 1e-10);
  }
  const real w = settling_velocity(DragLaw::syamlal_obrien, 1, {d, rho_s}, {rho_f, 1.5e-6}, g);
  EXPECT_GE(w, 0.057);
  EXPECT_LE(w, 0.060);
}

// Every law's lone-grain settling velocity balances the submerged weight (1e-9: the bisection's
// 1e-12 bracket) and equals the table of docs/coupling.md to its 4 digits.
TEST(SettlingVelocity, EveryLawBalancesWeight) {
  const real weight = (rho_s - rho_f) * sphere_volume(d) * g;
  const DragLaw laws[4] = {DragLaw::syamlal_obrien, DragLaw::di_felice, DragLaw::gidaspow,
                           DragLaw::beetstra};
  const real table[4][2] = {{0.0573, 0.0682}, {0.0573, 0.0682}, {0.0619, 0.0734}, {0.0628, 0.0720}};
  for (int l = 0; l < 4; ++l)
    for (int n = 0; n < 2; ++n) {
      const real nu = n == 0 ? 1.5e-6 : 1e-6;
      const real w = settling_velocity(laws[l], 1, {d, rho_s}, {rho_f, nu}, g);
      const real k = with_drag_law(laws[l], [&](auto law) { return law(1.0, w, d, rho_f, nu); });
      EXPECT_NEAR(k * w / weight, 1, 1e-9) << to_string(laws[l]);
      EXPECT_NEAR(w, table[l][n], 5e-5) << to_string(laws[l]) << " nu " << nu;
    }
}

// Syamlal-O'Brien's design: in a suspension the balance K w = (rho_s - rho_f) V_p g is
// Dallavalle's lone-grain balance at w / Gamma (C_d's sqrt(Gamma / Re) is Dallavalle at
// Re / Gamma), so the settling slip is w = Gamma(eps_f, Re(w)) w_t (Garside & Al-Dibouni's
// velocity ratio): 1e-9, the bisection's tolerance. Printed: the grains' velocity in a box of zero
// net volume flux, u_p = eps_f w, and its Richardson-Zaki exponent ln(u_p / w_t) / ln(eps_f).
TEST(SettlingVelocity, SyamlalOBrienSuspensionIsGammaTimesLoneGrain) {
  const real nu = 1.5e-6;
  const real wt = settling_velocity(DragLaw::syamlal_obrien, 1, {d, rho_s}, {rho_f, nu}, g);
  for (real eps : {0.95, 0.9, 0.8, 0.7, 0.6, 0.5}) {
    const real w = settling_velocity(DragLaw::syamlal_obrien, eps, {d, rho_s}, {rho_f, nu}, g);
    const real re = d * w / nu, a = std::pow(eps, 4.14);
    const real b = eps <= 0.85 ? 0.8 * std::pow(eps, 1.28) : std::pow(eps, 2.65);
    const real gam = 0.5 * (a - 0.06 * re + std::sqrt(0.0036 * re * re + 0.12 * re * (2 * b - a) + a * a));
    EXPECT_NEAR(w / (gam * wt), 1, 1e-9) << eps;
    std::printf("eps_f %.2f: slip %.5f m/s, u_p = eps_f w = %.5f m/s, Richardson-Zaki n = %.3f\n", eps,
                w, eps * w, std::log(eps * w / wt) / std::log(eps));
  }
}

// A grain of 20 um settles at Stokes' velocity (rho_s - rho_f) g d^2 / (18 mu) slowed by
// Schiller-Naumann's 1 + 0.15 Re^0.687 (Re ~ 5e-3 here): within 0.5 % of Stokes, and exactly
// (1e-9) on the balance with the Re correction evaluated at the answer.
TEST(SettlingVelocity, StokesLimitGidaspow) {
  const real ds = 20e-6, nu = 1e-6, mu = rho_f * nu;
  const real stokes = (rho_s - rho_f) * g * ds * ds / (18 * mu);
  const real w = settling_velocity(DragLaw::gidaspow, 1, {ds, rho_s}, {rho_f, nu}, g);
  EXPECT_NEAR(w / stokes, 1, 5e-3);
  EXPECT_LT(w, stokes);
  EXPECT_NEAR(w * (1 + 0.15 * std::pow(ds * w / nu, 0.687)) / stokes, 1, 1e-9);
}

// Gidaspow below eps_f = 0.8 is Ergun's equation: n K U_i = Ergun(U_s) to round-off (1e-12),
// at low and high superficial Reynolds numbers.
TEST(PackedBedDrag, GidaspowIsErgunBelowPoint8) {
  const real nu = 1.5e-6;
  for (real eps : {0.36, 0.4, 0.5, 0.7, 0.79})
    for (real res : {0.01, 1.0, 10.0, 300.0}) {
      const real us = res * nu / d;
      EXPECT_NEAR(bed_drop(Gidaspow{}, eps, us, nu) / ergun(eps, us, nu), 1, 1e-12)
          << eps << " " << res;
    }
}

// The other laws' fixed-bed pressure drop relative to Ergun (a property of each law, recorded in
// docs/coupling.md; asserted here to the 4 digits printed there so the docs stay true):
//   Re_s = U_s d / nu       0.1    1      10
//   Syamlal-O'Brien 0.4   0.7483 0.5241 0.6781
//                   0.5   0.9236 0.6980 0.7497
//   Di Felice       0.4   0.9614 0.9431 0.9035
//                   0.5   0.7942 0.8087 0.8166
//   Beetstra        0.4   1.2087 1.1886 1.1036   (Carman-Kozeny's 180 against Ergun's 150)
//                   0.5   1.2281 1.2042 1.1079
TEST(PackedBedDrag, RatioToErgunOfOtherLaws) {
  const real nu = 1.5e-6;
  const real res_list[3] = {0.1, 1.0, 10.0};
  const real eps_list[2] = {0.4, 0.5};
  const real so_ref[2][3] = {{0.7483, 0.5241, 0.6781}, {0.9236, 0.6980, 0.7497}};
  const real df_ref[2][3] = {{0.9614, 0.9431, 0.9035}, {0.7942, 0.8087, 0.8166}};
  const real be_ref[2][3] = {{1.2087, 1.1886, 1.1036}, {1.2281, 1.2042, 1.1079}};
  for (int e = 0; e < 2; ++e)
    for (int r = 0; r < 3; ++r) {
      const real eps = eps_list[e], us = res_list[r] * nu / d, ref = ergun(eps, us, nu);
      const real so = bed_drop(SyamlalOBrien{}, eps, us, nu) / ref;
      const real df = bed_drop(DiFelice{}, eps, us, nu) / ref;
      const real be = bed_drop(Beetstra{}, eps, us, nu) / ref;
      std::printf("eps_f %.1f Re_s %5.1f: Syamlal-O'Brien / Ergun %.4f, Di Felice / Ergun %.4f, "
                  "Beetstra / Ergun %.4f\n", eps, res_list[r], so, df, be);
      EXPECT_NEAR(so, so_ref[e][r], 6e-5);
      EXPECT_NEAR(df, df_ref[e][r], 6e-5);
      EXPECT_NEAR(be, be_ref[e][r], 6e-5);
    }
}

TEST(DragLaw, NamesRoundTripAndBadNameListsAllowed) {
  for (DragLaw law : {DragLaw::syamlal_obrien, DragLaw::di_felice, DragLaw::gidaspow, DragLaw::beetstra})
    EXPECT_EQ(drag_law_from_string(to_string(law)), law);
  const std::string msg = test::input_error_of([] { drag_law_from_string("ergun"); });
  EXPECT_NE(msg.find("'ergun'"), std::string::npos);
  for (const char* name : {"syamlal_obrien", "di_felice", "gidaspow", "beetstra"})
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
}

// The functor reached through the enum is the one named.
TEST(DragLaw, DispatchCallsTheNamedLaw) {
  const real args[5] = {0.6, 0.02, d, rho_f, 1e-6};
  const auto eval = [&](auto law) { return law(args[0], args[1], args[2], args[3], args[4]); };
  EXPECT_EQ(with_drag_law(DragLaw::syamlal_obrien, eval), eval(SyamlalOBrien{}));
  EXPECT_EQ(with_drag_law(DragLaw::di_felice, eval), eval(DiFelice{}));
  EXPECT_EQ(with_drag_law(DragLaw::gidaspow, eval), eval(Gidaspow{}));
  EXPECT_EQ(with_drag_law(DragLaw::beetstra, eval), eval(Beetstra{}));
}
