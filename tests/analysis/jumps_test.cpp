// Jump lengths from synthetic trajectories with known jumps: recovered exactly.
#include "analysis/jumps.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../io/io_test_support.hpp"
#include "io/checkpoint.hpp"

using namespace sandflow;
using namespace sandflow::analysis;

namespace {
constexpr real L = 10e-3, U_d = 0.01;

/// One output time: grain `id` at x with streamwise velocity u (one grain per call site).
struct Sample {
  std::int64_t id;
  real x, u;
};

dem::Particles frame(const std::vector<Sample>& s) {
  dem::Particles p;
  for (const auto& g : s)
    p.add(g.id, dem::Kind::mobile, 0, 0.25e-3, 2500, {g.x, 1e-3, 0}, {g.u, 0, 0});
  p.add(999, dem::Kind::fixed, 0, 0.25e-3, 2500, {1e-3, 0, 0}, {1.0, 0, 0});  // ignored
  return p;
}
}  // namespace

TEST(Jumps, HandMadeTrajectories) {
  JumpStatistics j({U_d, L, 1e-3, 10});
  const real fast = 2 * U_d, slow = 0.5 * U_d;
  // Grain 1: a 3 mm jump, then one across the periodic seam (9.5 -> 12.0 unwrapped: 2.5 mm).
  // Grain 2: already jumping at the first sample (cut), then a 1.5 mm jump, then jumping at the
  // end (cut). Grain 3 creeps below U_d throughout (no jump). Grain 4 is jumping over the first
  // two samples (cut: its start is unknown), then rests.
  const std::vector<std::vector<Sample>> times = {
      {{1, 0.0, slow}, {2, 5.0e-3, fast}, {3, 1e-3, slow}, {4, 2.0e-3, fast}},
      {{1, 1.0e-3, fast}, {2, 6.0e-3, slow}, {3, 1.1e-3, slow}, {4, 3.0e-3, fast}},
      {{1, 3.0e-3, fast}, {2, 6.5e-3, fast}, {3, 1.2e-3, slow}, {4, 4.0e-3, slow}},
      {{1, 4.0e-3, slow}, {2, 8.0e-3, slow}, {3, 1.3e-3, slow}, {4, 4.0e-3, slow}},
      {{1, 9.5e-3, fast}, {2, 8.5e-3, fast}, {3, 1.4e-3, slow}, {4, 4.0e-3, slow}},
      {{1, 1.0e-3, fast}, {2, 9.5e-3, fast}, {3, 1.5e-3, slow}, {4, 4.0e-3, slow}},
      {{1, 2.0e-3, slow}, {2, 0.5e-3, fast}, {3, 1.6e-3, slow}, {4, 4.0e-3, slow}},
  };
  for (std::size_t n = 0; n < times.size(); ++n)
    j.add(0.1 * static_cast<double>(n), frame(times[n]));
  EXPECT_EQ(j.jumps(), 3);
  EXPECT_NEAR(j.mean_length(), (3.0e-3 + 2.5e-3 + 1.5e-3) / 3, 1e-18);
  EXPECT_NEAR(j.max_length(), 3.0e-3, 1e-18);
  std::vector<long> want(10, 0);
  want[1] = 1;  // 1.5 mm
  want[2] = 1;  // 2.5 mm
  want[3] = 1;  // 3.0 mm
  EXPECT_EQ(j.counts(), want);
}

TEST(Jumps, RandomJumpsRecoveredExactlyThroughACheckpoint) {
  // 200 grains, each alternating rests and jumps of random lengths (0.3 to 38 mm, crossing the
  // 10 mm seam many times, steps < 4 mm, 0.1 s apart, at 3 U_d: within L/2 of the step the
  // velocities predict); the histogram of the generated lengths is recovered count for count,
  // with a save/load halfway.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> len(0.3e-3, 38e-3);
  const int grains = 200, samples = 120;
  std::vector<std::vector<real>> x(grains, std::vector<real>(samples));
  std::vector<std::vector<real>> u(grains, std::vector<real>(samples));
  JumpParams prm{U_d, L, 2e-3, 15};
  std::vector<long> want(15, 0);
  long want_over = 0, want_n = 0;
  for (int g = 0; g < grains; ++g) {
    real pos = 0.37e-3 * g;
    int n = 0;
    while (n < samples) {
      // Rest for 2 samples, then jump over k samples covering a random length.
      for (int r = 0; r < 2 && n < samples; ++r, ++n) {
        x[g][n] = pos;
        u[g][n] = 0.2 * U_d;
      }
      const real l = len(rng);
      const int k = 1 + static_cast<int>(l / 4e-3);  // steps of < 4 mm < L/2
      if (n + k >= samples) break;                   // would end after the window: cut
      for (int s = 0; s < k; ++s, ++n) {
        x[g][n] = pos + l * s / k;
        u[g][n] = 3 * U_d;
      }
      pos += l;
      // The landing sample (slow) ends the jump: its length is pos - start = l.
      const long b = static_cast<long>(std::floor(l / prm.bin_width));
      (b >= prm.bins ? want_over : want[static_cast<std::size_t>(b)])++;
      ++want_n;
    }
    for (; n < samples; ++n) {
      x[g][n] = pos;
      u[g][n] = 0.2 * U_d;
    }
  }
  auto sample = [&](int n) {
    dem::Particles p;
    for (int g = 0; g < grains; ++g) {
      real xw = std::fmod(x[g][n], L);
      p.add(g, dem::Kind::mobile, 0, 0.25e-3, 2500, {xw, 1e-3, 0}, {u[g][n], 0, 0});
    }
    return p;
  };
  io::test::ScratchDir dir;
  {
    JumpStatistics first(prm);
    for (int n = 0; n < samples / 2; ++n) first.add(0.1 * n, sample(n));
    io::CheckpointWriter w;
    first.save(w, "jumps");
    w.write(dir.path() / "c.bin");
  }
  JumpStatistics j(prm);
  j.load(io::CheckpointReader(dir.path() / "c.bin"), "jumps");
  for (int n = samples / 2; n < samples; ++n) j.add(0.1 * n, sample(n));
  EXPECT_GT(want_n, 1000);
  EXPECT_EQ(j.jumps(), want_n);
  EXPECT_EQ(j.counts(), want);
  EXPECT_EQ(j.overflow(), want_over);
  j.write(dir.path());
  const auto h = read_jump_histogram(dir.path());
  ASSERT_EQ(h.count.size(), 15u);
  real integral = 0;
  for (std::size_t b = 0; b < 15; ++b) {
    EXPECT_EQ(h.count[b], want[b]);
    integral += h.pdf[b] * (h.hi[b] - h.lo[b]);
  }
  // The density integrates to the share of jumps inside the histogram's range.
  EXPECT_NEAR(integral, static_cast<real>(want_n - want_over) / static_cast<real>(want_n), 1e-12);
}

TEST(Jumps, StepsLongerThanHalfTheBoxFollowTheVelocity) {
  // A saltating grain at 0.35 m/s sampled every 0.02 s moves 7 mm = 0.7 L between samples: the
  // image of each step nearest to zero would be -3 mm (a jump of -9 mm, counted as 0), the one
  // nearest to u dt is the step. Rest, three fast samples, landing 1 mm on: the jump runs from
  // the first fast sample to the landing, 7 + 7 + 1 = 15 mm (nearest to zero: -3 - 3 + 1 = -5).
  // A creeping grain beside it keeps its small steps.
  JumpStatistics j({U_d, L, 1e-3, 40});
  const real u = 0.35, dt = 0.02;
  const std::vector<std::vector<Sample>> times = {
      {{1, 2.0e-3, 0}, {2, 5.0e-3, 0.1 * U_d}},
      {{1, std::fmod(2.0e-3 + 7e-3, L), u}, {2, 5.1e-3, 0.1 * U_d}},
      {{1, std::fmod(2.0e-3 + 14e-3, L), u}, {2, 5.2e-3, 0.1 * U_d}},
      {{1, std::fmod(2.0e-3 + 21e-3, L), u}, {2, 5.3e-3, 0.1 * U_d}},
      {{1, std::fmod(2.0e-3 + 22e-3, L), 0.0}, {2, 5.4e-3, 0.1 * U_d}},
  };
  for (std::size_t n = 0; n < times.size(); ++n) j.add(dt * static_cast<double>(n), frame(times[n]));
  EXPECT_EQ(j.jumps(), 1);
  EXPECT_NEAR(j.mean_length(), 15e-3, 1e-15);
}
