// The coupled case end to end through the command line: its stages run, a run stopped in the
// release stage and restarted ends in the uninterrupted run's state byte for byte, and bad
// coupled configs stop before any work with a message naming the key.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "cli_support.hpp"

using namespace cli_support;

namespace {

// 545 grains (132 fixed) in a 10 x 8.3 x 3 mm channel, 8 x 24 x 4 cells, 200 DEM steps per
// fluid step: settling (5,000 DEM steps), 20 fluid steps over the frozen bed, 20 released.
const char* const coupled_case = R"(
[case]
type = "coupled"
name = "tiny_coupled"
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.010, 0.0083, 0.003]
[dem]
dt = 1e-6
[material]
density = 2500.0
k_n = 200.0
restitution = 0.3
friction = 0.4
[bed.fixed]
layers = 1
diameter = 0.5e-3
[bed.mobile]
diameter = 0.5e-3
thickness = 1.5e-3
region_hi = [0.010, 0.0065, 0.003]
[bed.settle]
t_max = 0.005
[grid]
nx = 8
ny = 24
nz = 4
stretching = "tanh_bottom"
beta = 1.5
[fluid]
nu = 1.0e-6
u_bulk = 0.5
dt = 2e-4
[coupling]
flow_depth = 0.0058
frozen_duration = 0.004
[run]
t_end = 0.004
[output]
checkpoint_interval = 0.002
snapshot_interval = 0.002
diagnostics_every = 5
bed_interval = 0.001
progress_interval = 100
)";

}  // namespace

TEST(CoupledCli, StagesRunAndRestartReproducesTheUninterruptedRun) {
  const auto dir = scratch("coupled_restart");
  const std::string c = write_case(dir, coupled_case).string();
  const auto whole = dir / "whole", split = dir / "split";
  const Result w = sandflow("run " + c + " --threads 1 --out " + whole.string());
  ASSERT_EQ(w.code, 0) << w.output;
  for (const char* stage : {"stage 1 of 3: settle", "stage 2 of 3: frozen_flow", "stage 3 of 3: release"})
    EXPECT_NE(w.output.find(stage), std::string::npos) << stage << "\n" << w.output;
  // 5,000 settling steps, 20 frozen, then stop 7 fluid steps into the release.
  ASSERT_EQ(sandflow("run " + c + " --threads 1 --out " + split.string() +
                     " --set run.max_steps=5027").code, 0);
  const Result r = sandflow("restart " + split.string() + " --threads 1 --set run.max_steps=0");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string final_ckpt = "checkpoints/checkpoint_000005040.bin";
  ASSERT_TRUE(fs::exists(whole / final_ckpt)) << w.output;
  ASSERT_TRUE(fs::exists(split / final_ckpt)) << r.output;
  // Grains, contact history, fluid fields, AB2 history, coupling inputs: byte for byte.
  EXPECT_TRUE(slurp(whole / final_ckpt) == slurp(split / final_ckpt));
  EXPECT_EQ(slurp(whole / "stages.csv"), slurp(split / "stages.csv"));
  EXPECT_EQ(slurp(whole / "bed_surface.csv"), slurp(split / "bed_surface.csv"));
  // What the run leaves: the bed surface, fluid and particle snapshots for ParaView.
  for (const char* f : {"bed_surface.csv", "snapshots/particles.xmf", "snapshots/fluid.xmf"})
    EXPECT_TRUE(fs::exists(whole / f)) << f;
}

// The frozen stage and its development criterion through a run. The tiny box's flow is laminar
// and its default window (two flow-through times, 0.04 s) outlasts the 0.004 s stage: the stage
// reaches its limit and the release warns. With the criterion made trivial (windows of 1 ms,
// any change, any v'), it is met after two windows and the stage ends there, after 10 of its 20
// fluid steps, without the warning. The diagnostics carry the indicators.
TEST(CoupledCli, FrozenStageEndsOnItsCriterionOrWarnsAtItsLimit) {
  const auto dir = scratch("coupled_frozen");
  const std::string c = write_case(dir, coupled_case).string();
  const std::string warning = "did not meet the development criterion";
  const Result limit = sandflow("run " + c + " --threads 1 --out " + (dir / "limit").string());
  ASSERT_EQ(limit.code, 0) << limit.output;
  EXPECT_NE(limit.output.find("stage 2 (frozen_flow) ended at t = 0.009 s after 20 steps: time "
                              "limit reached before its criterion"), std::string::npos)
      << limit.output;
  EXPECT_NE(limit.output.find(warning), std::string::npos) << limit.output;
  const std::string header = slurp(dir / "limit" / "diagnostics.csv").substr(0, 200);
  for (const char* col : {"u_star", "u_rms_bed", "v_rms_bed", "w_rms_bed"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  const Result met = sandflow("run " + c + " --threads 1 --out " + (dir / "met").string() +
                              " --set coupling.frozen_window=0.001 --set "
                              "coupling.frozen_tolerance=1e9 --set coupling.frozen_v_floor=0");
  ASSERT_EQ(met.code, 0) << met.output;
  EXPECT_NE(met.output.find("stage 2 (frozen_flow) ended at t = 0.007 s after 10 steps: its "
                            "criterion met\n"),
            std::string::npos)
      << met.output;
  EXPECT_EQ(met.output.find(warning), std::string::npos) << met.output;
  // frozen_end = "duration": the stage has no criterion to miss; its end says so.
  const Result fixed = sandflow("run " + c + " --threads 1 --out " + (dir / "fixed").string() +
                                " --set coupling.frozen_end=\\\"duration\\\"");
  ASSERT_EQ(fixed.code, 0) << fixed.output;
  EXPECT_NE(fixed.output.find("stage 2 (frozen_flow) ended at t = 0.009 s after 20 steps: its "
                              "set duration\n"),
            std::string::npos)
      << fixed.output;
}

TEST(CoupledCli, BadConfigsNameTheirKey) {
  const auto dir = scratch("coupled_bad");
  const std::string c = write_case(dir, coupled_case).string();
  struct Case {
    std::string set, expect;
  };
  for (const Case& k : std::vector<Case>{
           {"coupling.bandwidth=0", "bandwidth"},
           {"coupling.bandwidth_vertical=-1", "bandwidth_vertical"},
           {"fluid.dt=2.5e-6", "whole multiple"},
           {"coupling.flow_depth=0.02", "flow_depth"},
           {"coupling.drag=\\\"stokes\\\"", "syamlal_obrien"},
           {"coupling.eps_s_max=1.5", "eps_s_max"},
           {"domain.lo=[0.001,0.0,0.0]", "lo"},
           {"grid.lx=0.01", "lx"},
           {"coupling.frozen_end=\\\"never\\\"", "frozen_end"},
           {"coupling.frozen_window=0", "frozen_window"},
           {"coupling.frozen_tolerance=0", "frozen_tolerance"},
       }) {
    const auto out = dir / "run";
    const Result r = sandflow("run " + c + " --out " + out.string() + " --overwrite --set " + k.set);
    EXPECT_EQ(r.code, 2) << k.set << "\n" << r.output;
    EXPECT_NE(r.output.find(k.expect), std::string::npos) << k.set << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out / "checkpoints")) << k.set;  // stopped before any work
  }
}

// A bed read from a file is checked against the fluid domain and the solid-fraction cap before
// the flow starts.
TEST(CoupledCli, InitialBedOutsideTheFluidOrAboveTheCapIsRefused) {
  const auto dir = scratch("coupled_bed");
  const std::string c = write_case(dir, coupled_case).string();
  // A settled bed from a short run (its stage-boundary snapshot), then the same grains with
  // one lifted above the top of the domain.
  const auto settle = dir / "settle";
  ASSERT_EQ(sandflow("run " + c + " --threads 1 --out " + settle.string() +
                     " --set run.max_steps=5001 --set output.snapshot_interval=0").code, 0);
  const auto bed = settle / "snapshots/particles_000001.h5";
  ASSERT_TRUE(fs::exists(bed));
  const Result tight = sandflow("run " + c + " --out " + (dir / "a").string() +
                                " --set bed.initial.from=\\\"" + bed.string() +
                                "\\\" --set coupling.eps_s_max=0.2");
  EXPECT_EQ(tight.code, 2) << tight.output;
  EXPECT_NE(tight.output.find("[coupling] eps_s_max"), std::string::npos) << tight.output;
  const Result high = sandflow("run " + c + " --out " + (dir / "b").string() +
                               " --set bed.initial.from=\\\"" + bed.string() +
                               "\\\" --set domain.hi=[0.010,0.0015,0.003]"
                               " --set bed.mobile.region_hi=[0.010,0.0015,0.003]"
                               " --set coupling.flow_depth=0.001");
  EXPECT_EQ(high.code, 2) << high.output;
  EXPECT_NE(high.output.find("outside the fluid domain"), std::string::npos) << high.output;
}

// `check` times the case briefly and prints its cost: a DEM rate and a fluid step measured on
// this machine, and the cost per simulated second they give (positive and finite; the rate
// within the 1e5 .. 1e9 grain-steps/s any machine gives).
TEST(CoupledCli, CheckPrintsTheCostFromAShortTiming) {
  const auto dir = scratch("coupled_check");
  const Result r = sandflow("check " + write_case(dir, coupled_case).string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(fcc block\)\s+([0-9.e+]+) grain-steps/s)")))
      << r.output;
  const double rate = std::stod(m[1]);
  EXPECT_GT(rate, 1e5);
  EXPECT_LT(rate, 1e9);
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(cost per simulated second\s+([0-9.e+-]+) h)")))
      << r.output;
  EXPECT_GT(std::stod(m[1]), 0);
}

// `bench coupled --from RUN` times a run's own steps from its newest checkpoint (here the tiny
// case's, in its release): one JSON line with the run's grains, the parts of the step nested as
// they are measured (smoothing within averaging within coupling), no Case 1 projection, and
// the run directory left as it was. --skin goes with --from only; a directory that is not a run
// is refused by name.
TEST(CoupledCli, BenchFromARunTimesItsOwnSteps) {
  const auto dir = scratch("coupled_bench_from");
  const std::string c = write_case(dir, coupled_case).string();
  const auto run = dir / "run";
  ASSERT_EQ(sandflow("run " + c + " --threads 1 --out " + run.string()).code, 0);
  const std::string before = slurp(run / "checkpoints/checkpoint_000005040.bin");
  const std::string cache = " --cache " + (dir / "cache").string();
  const Result r = sandflow("bench coupled --from " + run.string() + " --steps 2 --threads 1 --skin 0.2" + cache);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto num = [&](const std::string& key) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(r.output, m, std::regex("\"" + key + "\":([0-9.e+-]+)"))) << key << "\n" << r.output;
    return m.size() > 1 ? std::stod(m[1]) : -1.0;
  };
  EXPECT_EQ(num("grains"), 545);
  const double coupling = num("coupling_s"), averaging = num("averaging_s"), smoothing = num("smoothing_s");
  EXPECT_GT(smoothing, 0);
  EXPECT_LE(smoothing, averaging);
  EXPECT_LE(averaging, coupling);
  EXPECT_LE(coupling, num("seconds_per_fluid_step"));
  EXPECT_GE(num("list_builds_per_fluid_step"), 0);
  EXPECT_NE(r.output.find("\"projected_case1_hours\":null"), std::string::npos) << r.output;
  EXPECT_TRUE(slurp(run / "checkpoints/checkpoint_000005040.bin") == before);
  const Result skin = sandflow("bench coupled --skin 0.2 --steps 1" + cache);
  EXPECT_NE(skin.code, 0);
  EXPECT_NE(skin.output.find("--skin"), std::string::npos) << skin.output;
  const Result none = sandflow("bench coupled --from " + dir.string() + " --steps 1" + cache);
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.output.find("not a run directory"), std::string::npos) << none.output;
}
