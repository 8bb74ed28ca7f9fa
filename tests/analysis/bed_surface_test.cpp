// The bed surface eta(x): the eps_s = 0.1 iso-surface of a cell-centred field on a stretched
// grid, searched from the top, interpolated linearly, averaged over z; and its recorder.
#include "analysis/bed_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../input_error.hpp"
#include "../io/io_test_support.hpp"
#include "core/atomic_file.hpp"

using namespace sandflow;
using namespace sandflow::analysis;

namespace {
// A stretched grid (refined at the bottom, as the paper's) and a field linear in y in every
// column, 0.6 at y = 0 falling to 0 at y = h(i, k): the linear interpolation between the two
// straddling centres is then exact, eta(i, k) = h (1 - 0.1 / 0.6).
grid::Grid test_grid() {
  return grid::Grid(6, 40, 3, 0.012, 0.016, 0.003, grid::Stretch::tanh_bottom, 1.5);
}

real column_top(int i, int k) { return 0.004 + 0.0007 * i + 0.0003 * k; }

field::Field linear_bed(const grid::Grid& g) {
  field::Field f(g.nx, g.ny, g.nz, field::Loc::cell);
  for (int k = -1; k <= g.nz; ++k)
    for (int j = -1; j <= g.ny; ++j)
      for (int i = -1; i <= g.nx; ++i) {
        const int ii = std::clamp(i, 0, g.nx - 1), kk = std::clamp(k, 0, g.nz - 1);
        f(i, j, k) = std::max<real>(0, 0.6 * (1 - g.yc(j) / column_top(ii, kk)));
      }
  return f;
}
}  // namespace

TEST(BedSurface, LinearColumnsGiveTheExactIsoHeightAveragedOverZ) {
  const auto g = test_grid();
  auto f = linear_bed(g);
  // A dilute cloud above the bed (eps 0.05 < 0.1) and a grain-sized spike above it
  // (eps 0.3 in one cell near the top): the search from the top finds the spike in the
  // spiked column, so place it in column i = 5, k = 0 only and check that column alone.
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        if (g.yc(j) > column_top(i, k) + 0.001) f(i, j, k) = 0.05;
  const auto eta = bed_surface(f, g);
  ASSERT_EQ(eta.size(), 6u);
  for (int i = 0; i < g.nx; ++i) {
    real want = 0;
    for (int k = 0; k < g.nz; ++k) want += column_top(i, k) * (1 - 0.1 / 0.6) / g.nz;
    EXPECT_NEAR(eta[static_cast<std::size_t>(i)], want, 1e-15) << "column " << i;
  }
  // The top-down search: a cell above 0.1 high in the column wins over the bed beneath it.
  const int jt = g.ny - 3;
  f(5, jt, 0) = 0.3;
  const auto spiked = bed_surface(f, g);
  // Between centre jt (0.3) and jt+1 (0.05): 0.1 is reached 0.2/0.25 of the way up.
  const real y_spike = g.yc(jt) + (0.1 - 0.3) * (g.yc(jt + 1) - g.yc(jt)) / (0.05 - 0.3);
  const real old = column_top(5, 0) * (1 - 0.1 / 0.6);
  EXPECT_NEAR(spiked[5] - eta[5], (y_spike - old) / g.nz, 1e-15);
}

TEST(BedSurface, EmptyColumnIsTheBottomAndFullColumnTheTopCentre) {
  const grid::Grid g(2, 8, 1, 0.002, 0.004, 0.001, grid::Stretch::uniform, 0);
  field::Field f(2, 8, 1, field::Loc::cell);
  for (int j = 0; j < 8; ++j) f(1, j, 0) = 0.5;
  const auto eta = bed_surface(f, g);
  EXPECT_EQ(eta[0], g.yf(0));
  EXPECT_EQ(eta[1], g.yc(7));
}

TEST(BedSurface, RecorderWritesNamedColumnsAndCutsBackOnRestart) {
  io::test::ScratchDir dir;
  const auto g = test_grid();
  const auto f = linear_bed(g);
  {
    BedSurfaceRecorder rec(g);
    rec.create(dir.path());
    for (int n = 0; n < 4; ++n) rec.record(0.1 * n, f);
  }
  {
    BedSurfaceRecorder rec(g);
    rec.open(dir.path(), 0.15);  // a restart from a checkpoint at t = 0.15 s
    rec.record(0.2, f);
  }
  const auto s = read_bed_surface(dir.path() / "bed_surface.csv");
  ASSERT_EQ(s.time.size(), 3u);
  EXPECT_EQ(s.time[2], 0.2);
  ASSERT_EQ(s.x.size(), 6u);
  for (int i = 0; i < g.nx; ++i) EXPECT_EQ(s.x[static_cast<std::size_t>(i)], g.xc(i));
  EXPECT_NEAR(s.length(), g.lx, 1e-15);
  const auto eta = bed_surface(f, g);
  for (std::size_t i = 0; i < eta.size(); ++i)
    EXPECT_EQ(s.eta[2][i], eta[i]);  // exact text round trip
}

TEST(BedSurface, MalformedFilesNameTheFileAndLine) {
  io::test::ScratchDir dir;
  const auto f = dir.path() / "bed_surface.csv";
  using test::input_error_of;
  EXPECT_NE(input_error_of([&] { read_bed_surface(f); }).find("bed_surface.csv does not exist"),
            std::string::npos);
  write_file_atomic(f, "time,x=0.5,x=1.5\n0,1,1\n0.1,1,zz\n");
  EXPECT_NE(input_error_of([&] { read_bed_surface(f); }).find("line 3: column \"x=1.5\""),
            std::string::npos);
  write_file_atomic(f, "time,x=0.5,y=1.5\n0,1,1\n0.1,1,1\n");
  EXPECT_NE(input_error_of([&] { read_bed_surface(f); }).find("\"y=1.5\""), std::string::npos);
  write_file_atomic(f, "time,x=0.5,x=1.5\n0,1,1\n0.1,1\n");
  EXPECT_NE(input_error_of([&] { read_bed_surface(f); }).find("line 3: 2 values for 3 columns"),
            std::string::npos);
}
