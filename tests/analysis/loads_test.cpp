// Moving-frame averages, loads, vertical fluxes and layer thicknesses of a synthetic grain field
// with known profiles (synthetic_grains.hpp), against the analytic values.
#include "analysis/loads.hpp"

#include <gtest/gtest.h>

#include "../io/io_test_support.hpp"
#include "analysis/moving_frame.hpp"
#include "io/checkpoint.hpp"
#include "synthetic_grains.hpp"

using namespace sandflow;
using namespace sandflow::analysis;
using analysis::test::GrainProfile;

namespace {
// Three output times 2 s apart with U_frame = 1 mm/s: the field moves one 2 mm bin per time,
// so every X bin receives the same grains each time.
MovingFrameAverage averaged(const GrainProfile& prof, int times, int from = 0) {
  const auto bins = analysis::test::synthetic_bins();
  MovingFrameAverage m(bins);
  for (int n = from; n < times; ++n) {
    const double t = bins.t0 + 2.0 * n;
    m.add(t, analysis::test::synthetic_grains(prof, bins, t));
  }
  return m;
}
}  // namespace

TEST(Loads, SyntheticGrainFieldGivesTheAnalyticLoadsFluxesAndThicknesses) {
  const GrainProfile prof;
  const auto f = averaged(prof, 3).fields();
  ASSERT_EQ(f.samples, 3);
  // The bin fractions themselves: volume / bin volume, exact to round-off.
  const auto yc = f.y_centres();
  for (int j = 0; j < f.bins.ny(); ++j) EXPECT_NEAR(f.eps[f.at(1, j)], prof.eps(yc[j]), 1e-14);

  const real eps_cr = 0.2;
  const std::vector<real> levels{0.05, 0.1, 0.5};
  const auto p = load_profiles(f, eps_cr, levels);
  // Tolerance 1e-12 relative: every profile is linear within and across the bins involved
  // (each iso-level, 0.01 included, is crossed between two ramp centres), where interpolation
  // between centres and the linear reconstruction are exact; what is left is round-off.
  const real y_cr = prof.iso(eps_cr), y_half = prof.iso(0.5), y_dil = prof.iso(0.01);
  for (std::size_t i = 0; i < p.X.size(); ++i) {
    const real F0 = prof.f0(p.X[i]), y3 = prof.y3;
    const real qt = F0 * y3 / 2, qb = F0 * y_cr * y_cr / (2 * y3);
    EXPECT_NEAR(p.q_t[i], qt, 1e-12 * qt) << i;
    EXPECT_NEAR(p.q_b[i], qb, 1e-12 * qt) << i;
    EXPECT_NEAR(p.q_s[i], qt - qb, 1e-12 * qt) << i;
    EXPECT_NEAR(p.y_bed[i], prof.iso(0.1), 1e-12 * y3);
    EXPECT_NEAR(p.delta_b[i], y_cr - y_half, 1e-12 * y3);
    EXPECT_NEAR(p.delta_s[i], y_dil - y_cr, 1e-12 * y3);
    for (std::size_t l = 0; l < levels.size(); ++l) {
      EXPECT_NEAR(p.q_e[l][i], 0.5 * levels[l] * prof.w_up, 1e-12 * prof.w_up) << levels[l];
      EXPECT_NEAR(p.q_d[l][i], -0.5 * levels[l] * prof.w_down, 1e-12 * prof.w_up) << levels[l];
    }
    // Mean grain velocity above the 0.5 iso-surface: flux over concentration, both linear.
    const real mom = F0 * (y3 * y3 - y_half * y_half) / (2 * y3);
    const real vol = 0.5 * (0.5 + prof.eps_top) * (y3 - y_half);
    EXPECT_NEAR(p.u_layer[i], mom / vol, 1e-12 * mom / vol);
  }
  const auto sum = summarise(p);
  real qt = 0, qb = 0;
  for (real X : p.X) {
    qt += prof.f0(X) * prof.y3 / 2 / 4;
    qb += prof.f0(X) * y_cr * y_cr / (2 * prof.y3) / 4;
  }
  EXPECT_NEAR(sum.q_t, qt, 1e-12 * qt);
  EXPECT_NEAR(sum.alpha_s, (qt - qb) / qt, 1e-12);
}

TEST(Loads, FlatBedSplitsIntoBedAndSuspendedLoad) {
  // The synthetic field is a flat bed. With eps_s,cr of a flat bed at theta = 0.7 (0.2649, from
  // the roughness floor of the reference level, Transport.CriticalConcentrationOnAFlatBed...)
  // the iso-surface lies in the ramp and both loads are positive; with eq. 11's unbounded
  // 13.2 there is no iso-surface and everything was counted as suspended (q_b = 0,
  // alpha_s = 1), the defect the floor removes. Same 1e-12 as above.
  const GrainProfile prof;
  const auto f = averaged(prof, 3).fields();
  for (const real eps_cr : {0.264913, 13.2456}) {
    const auto sum = summarise(load_profiles(f, eps_cr, {0.1}));
    const real y_cr = eps_cr < prof.eps_bed ? prof.iso(eps_cr) : 0;
    real qt = 0, qb = 0;
    for (real X : f.x_centres()) {
      qt += prof.f0(X) * prof.y3 / 2 / 4;
      qb += prof.f0(X) * y_cr * y_cr / (2 * prof.y3) / 4;
    }
    EXPECT_NEAR(sum.q_b, qb, 1e-12 * qt) << eps_cr;
    EXPECT_NEAR(sum.alpha_s, (qt - qb) / qt, 1e-12) << eps_cr;
  }
  const auto floored = summarise(load_profiles(f, 0.264913, {0.1}));
  EXPECT_GT(floored.q_b, 0.1 * floored.q_t);  // a bed load worth the name: 36 % of q_t here
}

TEST(Loads, CheckpointRoundTripContinuesTheSums) {
  // Two times, saved and loaded into a fresh accumulator, then the third: the same bits as
  // three uninterrupted times (the sums are added in the same order).
  io::test::ScratchDir dir;
  const GrainProfile prof;
  const auto whole = averaged(prof, 3).fields();
  {
    io::CheckpointWriter w;
    averaged(prof, 2).save(w, "frame");
    w.write(dir.path() / "c.bin");
  }
  const auto bins = analysis::test::synthetic_bins();
  MovingFrameAverage m(bins);
  m.load(io::CheckpointReader(dir.path() / "c.bin"), "frame");
  m.add(bins.t0 + 4.0, analysis::test::synthetic_grains(prof, bins, bins.t0 + 4.0));
  const auto f = m.fields();
  EXPECT_EQ(f.samples, 3);
  EXPECT_EQ(f.eps, whole.eps);
  EXPECT_EQ(f.flux_x, whole.flux_x);
  EXPECT_EQ(f.flux_up, whole.flux_up);
  // Written and read back as text: shortest round-trip form, exact.
  write_frame_fields(dir.path(), f);
  const auto back = read_frame_fields(dir.path());
  EXPECT_EQ(back.flux_x, f.flux_x);
  EXPECT_EQ(back.bins.y_edges, f.bins.y_edges);
  EXPECT_EQ(back.bins.velocity, f.bins.velocity);
  // Bins set up differently: refused, naming the checkpoint.
  auto other = bins;
  other.velocity *= 2;
  MovingFrameAverage wrong(other);
  try {
    wrong.load(io::CheckpointReader(dir.path() / "c.bin"), "frame");
    ADD_FAILURE() << "loaded into other bins";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.bin"), std::string::npos);
  }
}

TEST(Loads, FluidVelocityInTheMovingFrame) {
  // A fluid field travelling with the frame at one cell per output time, u = f(y) g(x - U t)
  // on the x faces and v = -f(y) g on the y faces: each bin's average is the cell-centre
  // interpolation of the field at t0, exact to round-off.
  const auto bins = analysis::test::synthetic_bins();
  const grid::Grid g(4, 56, 2, 8e-3, 14e-3, 2e-3, grid::Stretch::uniform, 0);
  auto shape = [](real x, real y) { return (1 + 0.3 * std::cos(2 * pi * x / 8e-3)) * y / 14e-3; };
  MovingFrameAverage m(bins);
  for (int n = 0; n < 3; ++n) {
    const double t = bins.t0 + 2.0 * n;
    field::Field u(4, 56, 2, field::Loc::face_x), v(4, 56, 2, field::Loc::face_y);
    for (int k = -1; k <= 2; ++k)
      for (int j = -1; j <= 56; ++j)
        for (int i = -1; i <= 4; ++i) {
          u(i, j, k) = shape(g.xf(i + 1) - bins.velocity * (t - bins.t0), g.yc(j));
          v(i, j, k) = -shape(g.xc(i) - bins.velocity * (t - bins.t0), g.yf(j + 1));
        }
    m.add_fluid(t, u, v, g);
  }
  const auto f = m.fields();
  EXPECT_EQ(f.fluid_samples, 3);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 56; ++j) {
      const real uc = 0.5 * (shape(g.xf(i), g.yc(j)) + shape(g.xf(i + 1), g.yc(j)));
      const real vc = -0.5 * (shape(g.xc(i), g.yf(j)) + shape(g.xc(i), g.yf(j + 1)));
      EXPECT_NEAR(f.u_f[f.at(i, j)], uc, 1e-14);
      EXPECT_NEAR(f.v_f[f.at(i, j)], vc, 1e-14);
    }
}
