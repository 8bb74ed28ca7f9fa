// Transport conditions against the paper's Table 2 and hand calculations.
#include "analysis/transport.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/bedform_analysis.hpp"

using namespace sandflow;
using namespace sandflow::analysis;

namespace {
// Table 1's grains and water, with nu = 1.0e-6: Table 2's Re_p = 43 needs it (Table 1's
// 1.5e-6 gives Re_p = 28.6; checked below).
Sediment paper(real nu = 1.0e-6) { return {0.5e-3, 2500, 1000, nu}; }

/// `v` rounded to `digits` decimals, as the paper prints it.
real printed(real v, int digits) {
  const real f = std::pow(10.0, digits);
  return std::round(v * f) / f;
}
}  // namespace

TEST(Transport, ReynoldsNumberOfTheGrainsNeedsNuOfOneMillionth) {
  EXPECT_EQ(printed(paper().Re_p(), 0), 43);
  EXPECT_NEAR(paper(1.5e-6).Re_p(), 28.6, 0.05);
  // Brownlie's Shields curve at Re_p = 42.9: 0.0324, printed 0.032 in Table 2.
  EXPECT_EQ(printed(shields_critical(paper().Re_p()), 3), 0.032);
}

TEST(Transport, TableTwoFromItsSkinFrictionShearVelocities) {
  // Cases 2-4 reproduce every printed digit of theta, theta/theta_cr and w_s/u*' (w_s = 0.06
  // m/s from Table 1). Case 1 reproduces w_s/u*' = 1.88 and u*'' = 0.019, but its printed
  // theta = 0.15 and theta/theta_cr = 4.6 need u*' = 0.0332 m/s: with the printed 0.032 the
  // same formulas give 0.14 and 4.3 (a rounding or transcription slip in the table).
  const real u_skin[4] = {0.032, 0.045, 0.057, 0.069};
  const real theta[4] = {0.14, 0.28, 0.44, 0.65};  // case 1: the paper prints 0.15
  const real ratio[4] = {4.3, 8.5, 13.6, 20.0};    // case 1: the paper prints 4.6
  const real ws_u[4] = {1.88, 1.33, 1.05, 0.87};
  const auto s = paper();
  const real tcr = shields_critical(s.Re_p());
  for (int c = 0; c < 4; ++c) {
    const real th = shields(s, u_skin[c]);
    EXPECT_EQ(printed(th, 2), theta[c]) << "case " << c + 1;
    EXPECT_EQ(printed(th / tcr, 1), ratio[c]) << "case " << c + 1;
    EXPECT_EQ(printed(0.06 / u_skin[c], 2), ws_u[c]) << "case " << c + 1;
  }
  EXPECT_EQ(printed(shields(s, 0.0332), 2), 0.15);
  EXPECT_EQ(printed(shields(s, 0.0332) / tcr, 1), 4.6);
  // The decomposition u*''^2 = u*^2 - u*'^2 and its share (all four cases; case 3's u*'' is
  // printed 0.043, the rounded inputs give 0.0440).
  const real u_tot[4] = {0.037, 0.081, 0.072, 0.088};
  const real form[4] = {0.019, 0.067, 0.044, 0.055};
  const real share[4] = {0.25, 0.69, 0.37, 0.39};
  for (int c = 0; c < 4; ++c) {
    const auto sd = decompose_shear(u_tot[c], u_skin[c]);
    EXPECT_EQ(printed(sd.form, 3), form[c]) << "case " << c + 1;
    EXPECT_EQ(printed(sd.form_share(), 2), share[c]) << "case " << c + 1;
  }
}

TEST(Transport, BedformTransportRateOfTableTwo) {
  // Eq. 10 with the table's U_d and H_d: q_bf* = 0.06 (case 1) and 0.93 (case 2).
  const auto s = paper();
  const real scale = s.d * s.sqrt_gRd();
  EXPECT_EQ(printed(bedform_transport(0.017 * 0.39, 3.1 * s.d) / scale, 2), 0.06);
  EXPECT_EQ(printed(bedform_transport(0.053 * 0.52, 11.6 * s.d) / scale, 2), 0.93);
}

TEST(Transport, VanRijnCriticalConcentrationByHand) {
  // Case 1 (u*' = 0.032 m/s, H_d = 3.1 d_p, nu = 1e-6), step by step on a calculator:
  //   D* = 0.5e-3 (1.5 * 9.81 / 1e-12)^(1/3) = 0.5e-3 * 24504.93 = 12.2525
  //   Re_p = 0.5e-3 sqrt(9.81 * 1.5 * 0.5e-3) / 1e-6 = 42.8879; Re_p^-0.6 = 0.104857
  //   theta_cr = 0.22 * 0.104857 + 0.06 exp(-17.77 * 0.104857) = 0.0230686 + 0.0093094
  //            = 0.0323781
  //   u*cr^2 = 0.0323781 * 9.81 * 1.5 * 0.5e-3 = 2.38222e-4 m^2/s^2
  //   T = (1.024e-3 - 2.38222e-4) / 2.38222e-4 = 3.29852
  //   eps_cr = 0.03 (1 / 3.1) 3.29852^1.5 / 12.2525^0.3 = 0.03 * 0.322581 * 5.99071 / 2.12064
  //          = 0.0273383
  // Tolerance 1e-5 relative: the hand values carry six digits.
  const auto s = paper();
  EXPECT_NEAR(s.D_star(), 12.2525, 1e-5 * 12.2525);
  EXPECT_NEAR(shields_critical(s.Re_p()), 0.0323781, 1e-5 * 0.0323781);
  EXPECT_NEAR(transport_stage(s, 0.032), 3.29852, 1e-5 * 3.29852);
  // Eq. 11 as printed: the reference level a = H_d / 2, with no roughness floor.
  EXPECT_NEAR(critical_concentration(s, 0.032, reference_level(3.1 * s.d, 0, 0.0115)), 0.0273383,
              1e-5 * 0.0273383);
}

TEST(Transport, CriticalConcentrationOnAFlatBedIsBoundedByTheBedRoughness) {
  // A flat bed (H_d = 0.1 d) at theta = 0.7: eq. 11 with a = H_d / 2 gives
  //   T = 0.7 / 0.0323781 - 1 = 20.6196, T^1.5 = 93.6308
  //   eps_cr = 0.03 (1 / 0.1) 93.6308 / 2.12064 = 13.2456,
  // no concentration of a granular bed. Van Rijn's floor a >= k_s = 2.5 d gives
  //   eps_cr = 0.015 (1 / 2.5) 93.6308 / 2.12064 = 0.264913,
  // inside the bed-load layer's range (0.01, 0.5). Tolerance 1e-5 relative (six hand digits).
  const auto s = paper();
  const real u = std::sqrt(0.7 * gravity * s.R() * s.d), h = 0.0115;
  EXPECT_NEAR(critical_concentration(s, u, reference_level(0.1 * s.d, 0, 0)), 13.2456,
              1e-5 * 13.2456);
  // The depth's bound alone (0.01 H_b = 0.23 d) leaves it above 1: 13.2456 * 0.05 / 0.23.
  EXPECT_NEAR(critical_concentration(s, u, reference_level(0.1 * s.d, 0, h)), 2.87948,
              1e-5 * 2.87948);
  const real a = reference_level(0.1 * s.d, 2.5 * s.d, h);
  EXPECT_DOUBLE_EQ(a, 2.5 * s.d);
  EXPECT_NEAR(critical_concentration(s, u, a), 0.264913, 1e-5 * 0.264913);
  // The other two bounds: half the bedform height once it is above k_s, and 0.01 of the depth.
  EXPECT_DOUBLE_EQ(reference_level(11.6 * s.d, 2.5 * s.d, h), 5.8 * s.d);
  EXPECT_DOUBLE_EQ(reference_level(0, 2.5 * s.d, 1.0), 0.01);
}

TEST(Transport, SettlingVelocityOfALoneGrain) {
  // Dallavalle's drag C_d = (0.63 + 4.8 / sqrt(Re))^2 balancing the submerged weight:
  // nu = 1.5e-6 (Table 1) gives w = 0.0573 m/s (Re = 19.1, C_d = 2.987); nu = 1e-6 gives
  // 0.0682 m/s (Re = 34.1, C_d = 2.108). Table 1 prints 0.06, the value Table 2's w_s/u*'
  // uses. Tolerance 1e-3 relative on the three-digit values; the balance itself to round-off.
  EXPECT_NEAR(settling_velocity(paper(1.5e-6)), 0.0573, 1e-3 * 0.0573);
  const real w = settling_velocity(paper());
  EXPECT_NEAR(w, 0.0682, 1e-3 * 0.0682);
  const real re = w * 0.5e-3 / 1e-6, cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  EXPECT_NEAR(cd * 0.75 * w * w / (1.5 * 9.81 * 0.5e-3), 1.0, 1e-12);
}

TEST(Transport, EntrainmentFunctionsByHand) {
  // Case 2 (u*' = 0.045 m/s, nu = 1e-6, w_s = 0.06 m/s), continuing the numbers above:
  //   T = (2.025e-3 - 2.38222e-4) / 2.38222e-4 = 7.50049
  //   van Rijn: 0.00033 * 12.2525^0.3 * 7.50049^1.5 * sqrt(9.81 * 1.5 * 0.5e-3)
  //           = 0.00033 * 2.12064 * 20.5416 * 0.0857759 = 1.23305e-3 m/s
  //   Smith & McLean: 0.06 * 0.65 * 2.4e-3 * 7.50049 / (1 + 2.4e-3 * 7.50049) = 6.89632e-4 m/s
  //   Garcia & Parker: Z = 0.045 / 0.06 * 42.8879^0.6 = 0.75 * 9.53677 = 7.15257;
  //           A Z^5 = 1.3e-7 * 18720.3 = 2.43363e-3; E = 0.06 * 2.43363e-3 / (1 + 2.43363e-3 / 0.3)
  //           = 1.44843e-4 m/s
  // Tolerance 1e-5 relative (six-digit hand values).
  const auto s = paper();
  EXPECT_NEAR(entrainment_van_rijn(s, 0.045), 1.23305e-3, 1e-5 * 1.23305e-3);
  EXPECT_NEAR(entrainment_smith_mclean(s, 0.045, 0.06), 6.89632e-4, 1e-5 * 6.89632e-4);
  EXPECT_NEAR(entrainment_garcia_parker(s, 0.045, 0.06), 1.44843e-4, 1e-5 * 1.44843e-4);
}
