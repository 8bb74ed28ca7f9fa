// The channel case end to end on small grids: divergence after every projection, restart bit
// for bit, reproducible initial conditions, config errors, blown-run detection.
#include "cases/channel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <omp.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"

using namespace sandflow;

namespace {

const char* small_channel = R"(
[grid]
nx = 16
ny = 20
nz = 8
lx = 0.156
ly = 0.0165
lz = 0.04
stretching = "tanh_bottom"
beta = 2.0
[fluid]
nu = 1.5e-6
sgs = "k_equation"
u_bulk = 0.39
dt = 2e-4
adapt_dt = true
cfl = 0.4
[initial]
seed = 11
amplitude = 0.2
[statistics]
start = 0
interval = 2
)";

std::unique_ptr<cases::ChannelFlow> make(const std::string& text,
                                         const std::vector<std::string>& overrides = {}) {
  Config cfg = Config::from_string(text, "test.toml", overrides);
  auto spec = cases::read_channel_spec(cfg);
  cfg.finish();
  return std::make_unique<cases::ChannelFlow>(spec);
}

std::string input_error(const std::string& text, const std::vector<std::string>& ov) {
  try {
    Config cfg = Config::from_string(text, "test.toml", ov);
    cases::read_channel_spec(cfg);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// After each projection the discrete divergence is round-off: |div U| <= 1e-12 max|U| / dy_min
// (double precision, ~10^3 operations per cell), for every SGS model and both tops.
TEST(Channel, DivergenceAtRoundOffAfterEveryProjection) {
  for (const char* sgs : {"k_equation", "vreman", "dynamic_vreman", "wale", "smagorinsky", "none"})
    for (const char* top : {"free_slip", "no_slip"}) {
      auto c = make(small_channel, {std::string("fluid.sgs=\"") + sgs + "\"",
                                    std::string("fluid.top=\"") + top + "\""});
      c->prepare();
      const auto& f = c->flow();
      const real bound = 1e-12 * f.max_velocity() / f.grid().dy_min();
      EXPECT_LT(f.max_divergence(), bound) << "initial condition";
      for (int n = 0; n < 8; ++n) {
        c->advance();
        EXPECT_LT(f.max_divergence(), bound) << sgs << " " << top << " step " << n;
      }
    }
}

// With a non-uniform fluid fraction (0.5 to 1, as in and above a bed) and a divergence source
// the projected field satisfies div(eps_f U) + div(eps_s U_s) = 0 to the same round-off bound,
// with the one-equation model, Vreman's (constant and dynamic) and WALE.
TEST(Channel, VolumeFilteredContinuityAtRoundOff) {
  for (const char* sgs : {"k_equation", "vreman", "dynamic_vreman", "wale"}) {
    SCOPED_TRACE(sgs);
    auto c = make(small_channel, {std::string("fluid.sgs=\"") + sgs + "\""});
    c->prepare();
    auto& f = c->flow();
    const auto& g = f.grid();
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          f.eps_f(i, j, k) = 0.75 + 0.25 * std::tanh((g.yc(j) - 0.004) / 0.001) *
                                        (1 + 0.1 * std::sin(2 * pi * g.xc(i) / g.lx));
          f.div_src(i, j, k) = 0.5 * std::sin(2 * pi * g.xc(i) / g.lx) * std::cos(pi * g.yc(j) / g.ly);
        }
    f.project_initial();
    const real bound = 1e-12 * f.max_velocity() / g.dy_min();
    EXPECT_LT(f.max_divergence(), bound) << "initial projection";
    for (int n = 0; n < 6; ++n) {
      c->advance();
      EXPECT_LT(f.max_divergence(), bound) << "step " << n;
    }
    EXPECT_NEAR(f.bulk_velocity(), 0.39, 1e-12 * 0.39);  // superficial discharge held
  }
}

// Vreman's nu_t, constant or dynamic, and WALE's are computed from the interstitial velocity:
// with a uniform eps_f = 0.6 and the driving force scaled by eps_f (the force per unit volume
// on the fluid, model B) the velocity is that of eps_f = 1 (U the same, p scaled by eps_f). A
// model fed with eps_f U would give 0.6 times the nu_t and another flow (the dynamic
// coefficient is a ratio of sums weighted by eps_f: a uniform eps_f cancels). Tolerance 1e-10
// max|U| after 10 turbulent steps (the two runs differ only by round-off of the division by
// eps_f).
TEST(Channel, VremanUsesTheInterstitialVelocity) {
  std::string text = small_channel;
  text.replace(text.find("u_bulk = 0.39"), 13, "dpdx = -40.0");
  text.replace(text.find("[initial]"), 9, "[initial]\nvelocity = 0.39");
  for (const char* sgs : {"vreman", "dynamic_vreman", "wale"}) {
    SCOPED_TRACE(sgs);
    const std::string model = std::string("fluid.sgs=\"") + sgs + "\"";
    auto a = make(text, {model});
    auto b = make(text, {model, "fluid.dpdx=-24.0"});
    a->prepare();
    b->prepare();
    b->flow().eps_f.fill(0.6);
    for (int n = 0; n < 10; ++n) {
      a->advance();
      b->advance();
    }
    const real scale = a->flow().max_velocity();
    real diff = 0, nut = 0;
    for (std::size_t n = 0; n < a->flow().u.values().size(); ++n) {
      diff = std::max(diff, std::abs(a->flow().u.values()[n] - b->flow().u.values()[n]));
      nut = std::max(nut, a->flow().nut.values()[n]);
    }
    ASSERT_GT(nut, 0.0);  // the model is active
    EXPECT_LT(diff, 1e-10 * scale);
  }
}

// N + N steps through a checkpoint equal 2N steps bit for bit (velocity, pressure, subgrid k,
// AB2 history, adapted dt, statistics), with the one-equation model, Vreman's and WALE; the
// dynamic coefficient is updated every 5 steps, so the restart at step 6 needs the stored one.
TEST(Channel, RestartBitForBit) {
  for (const char* sgs : {"k_equation", "vreman", "dynamic_vreman", "wale"}) {
    SCOPED_TRACE(sgs);
    const std::vector<std::string> model{std::string("fluid.sgs=\"") + sgs + "\""};
    const int N = 6;
    auto a = make(small_channel, model);
    a->prepare();
    for (int n = 0; n < 2 * N; ++n) a->advance();

    auto b = make(small_channel, model);
    b->prepare();
    for (int n = 0; n < N; ++n) b->advance();
    const auto path = std::filesystem::temp_directory_path() / "sandflow_fluid_restart.chk";
    {
      io::CheckpointWriter w;
      b->save(w);
      w.write(path);
    }
    auto c = make(small_channel, model);
    c->load(io::CheckpointReader(path));
    std::filesystem::remove(path);
    for (int n = 0; n < N; ++n) c->advance();

    EXPECT_EQ(a->flow().u.values(), c->flow().u.values());
    EXPECT_EQ(a->flow().v.values(), c->flow().v.values());
    EXPECT_EQ(a->flow().w.values(), c->flow().w.values());
    EXPECT_EQ(a->flow().p.values(), c->flow().p.values());
    EXPECT_EQ(a->flow().k.values(), c->flow().k.values());
    EXPECT_EQ(a->time(), c->time());
    EXPECT_EQ(a->dt(), c->dt());
    EXPECT_EQ(a->step_count(), c->step_count());
    EXPECT_EQ(a->statistics().samples(), c->statistics().samples());
    for (int j = 0; j < 20; ++j)
      EXPECT_EQ(a->statistics().mean(cases::ChannelStatistics::UV, j),
                c->statistics().mean(cases::ChannelStatistics::UV, j));
    EXPECT_EQ(a->diagnostics(), c->diagnostics());
  }
}

// The seed fixes the initial field; another seed changes it; the bulk velocity of the initial
// field (after projection) is the target to 1e-12 relative.
TEST(Channel, InitialConditionSeeded) {
  auto a = make(small_channel), b = make(small_channel), c = make(small_channel, {"initial.seed=12"});
  a->prepare();
  b->prepare();
  c->prepare();
  EXPECT_EQ(a->flow().u.values(), b->flow().u.values());
  EXPECT_NE(a->flow().u.values(), c->flow().u.values());
  EXPECT_NEAR(a->flow().bulk_velocity(), 0.39, 1e-12 * 0.39);
}

TEST(Channel, ConfigErrorsNameTheKey) {
  EXPECT_NE(input_error(small_channel, {"fluid.dpdx=-1.0"}).find("dpdx"), std::string::npos);
  EXPECT_NE(input_error(small_channel, {"fluid.sgs=\"sigma\""}).find("sgs"), std::string::npos);
  EXPECT_NE(input_error(small_channel, {"fluid.cv=0.0"}).find("cv"), std::string::npos);
  EXPECT_NE(input_error(small_channel, {"grid.ny=1"}).find("ny"), std::string::npos);
  EXPECT_NE(input_error(small_channel, {"fluid.top=\"periodic\""}).find("stretching"),
            std::string::npos);
  EXPECT_NE(input_error(small_channel, {"fluid.cfl=0.9", "fluid.cfl_max=0.5"}).find("cfl"),
            std::string::npos);
  EXPECT_NE(input_error("[grid]\nny = 4\n", {}).find("nx"), std::string::npos);
  // An unknown key in a fluid section is rejected by finish() with the key's name.
  Config cfg = Config::from_string(small_channel, "t.toml", {"fluid.viscosity=1e-6"});
  cases::read_channel_spec(cfg);
  try {
    cfg.finish();
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("viscosity"), std::string::npos);
  }
}

// A fixed step far above the CFL limit stops the run with a RunError naming the CFL number.
TEST(Channel, BlownCflThrowsRunError) {
  auto c = make(small_channel, {"fluid.adapt_dt=false", "fluid.dt=0.01"});
  c->prepare();
  try {
    c->advance();
    ADD_FAILURE() << "no error";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("CFL"), std::string::npos) << e.what();
  }
}

// A snapshot writes the HDF5/XDMF field files and, with statistics sampled, the profiles CSV
// (one header line per column set, one row per cell row).
TEST(Channel, SnapshotWritesFieldsAndProfiles) {
  auto c = make(small_channel);
  c->prepare();
  for (int n = 0; n < 4; ++n) c->advance();
  const auto dir = std::filesystem::temp_directory_path() / "sandflow_fluid_snapshot";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  c->write_snapshot(dir, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "fluid_000000.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir / "fluid.xmf"));
  const std::string csv = read_file(dir / "fluid_profiles.csv");
  EXPECT_NE(csv.find("y,y_plus,U,U_plus"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + 20);
  std::filesystem::remove_all(dir);
}

// Every reduction is summed in a fixed order, and each FFT plane and tridiagonal column is
// done by one thread: the state after some steps is the same bits for 1 and 3 threads.
TEST(Channel, SameBitsForAnyThreadCount) {
  for (const char* sgs : {"k_equation", "vreman", "dynamic_vreman", "wale"}) {
    std::vector<real> u1, u3;
    const int saved = omp_get_max_threads();
    for (int threads : {1, 3}) {
      omp_set_num_threads(threads);
      auto c = make(small_channel, {std::string("fluid.sgs=\"") + sgs + "\""});
      c->prepare();
      for (int n = 0; n < 5; ++n) c->advance();
      (threads == 1 ? u1 : u3) = c->flow().u.values();
    }
    omp_set_num_threads(saved);
    EXPECT_EQ(u1, u3) << sgs;
  }
}
