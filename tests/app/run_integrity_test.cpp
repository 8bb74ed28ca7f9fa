// What a run directory is protected from: a restart whose --set does not fit the checkpoint
// (config.toml stays byte for byte), a case too large for the memory (refused before its run
// directory exists; the estimate checked against a measured peak), a finished run restarted,
// a folder that is no run, out-of-range --threads and time steps; and fatal messages are in
// log.txt. (Signals, locks and damaged checkpoints: signal_test.cpp, io/run_dir_test.cpp.)
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "cli_support.hpp"

using namespace cli_support;

namespace {

// The channel of cases/channel_open.toml on 8^3 cells, 10 steps.
std::string small_channel(const std::string& extra = "") {
  return std::string(SANDFLOW_SOURCE_DIR) + "/cases/channel_open.toml --set grid.nx=8 " +
         "--set grid.ny=8 --set grid.nz=8 --set run.t_end=0.005 --set output.snapshot_interval=0 " +
         "--set output.checkpoint_interval=0" + extra;
}

// "peak resident memory X MiB (estimate Y MiB)" of a run's output, in MiB.
std::pair<double, double> peak_and_estimate(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m,
                         std::regex("peak resident memory ([0-9.]+) MiB \\(estimate ([0-9.]+) MiB")))
    return {-1, -1};
  return {std::stod(m[1]), std::stod(m[2])};
}

}  // namespace

TEST(RunIntegrity, FailedRestartSetLeavesConfigByteIdentical) {
  const auto dir = scratch("restart_set");
  const auto run = dir / "run";
  ASSERT_EQ(sandflow("run " + small_channel(" --threads 1") + " --out " + run.string()).code, 0);
  const std::string before = slurp(run / "config.toml");
  // Another grid does not fit the checkpoint's fields.
  const Result bad = sandflow("restart " + run.string() + " --set grid.nx=16 --set run.t_end=0.01 --threads 1");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("config.toml is left as it was"), std::string::npos) << bad.output;
  EXPECT_TRUE(slurp(run / "config.toml") == before);
  // The message is in the run's log too.
  EXPECT_NE(slurp(run / "log.txt").find("this grid needs"), std::string::npos);
  // A --set that fits: the run goes on, config.toml gets the new value, the log keeps the old.
  const Result good = sandflow("restart " + run.string() + " --set run.t_end=0.01 --threads 1");
  ASSERT_EQ(good.code, 0) << good.output;
  EXPECT_NE(slurp(run / "config.toml").find("t_end = 0.01"), std::string::npos);
  const std::string log = slurp(run / "log.txt");
  EXPECT_NE(log.find("config.toml before this restart:\n" + before), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(run / "checkpoints/checkpoint_000000020.bin"));
}

TEST(RunIntegrity, RestartOfAFinishedRunChangesNothing) {
  const auto dir = scratch("restart_finished");
  const auto run = dir / "run";
  ASSERT_EQ(sandflow("run " + write_case(dir).string() + " --out " + run.string() +
                     " --set output.diagnostics_every=300").code,
            0);
  const std::string csv = slurp(run / "diagnostics.csv");
  const std::string ckpt = slurp(run / "checkpoints/checkpoint_000004000.bin");
  const Result r = sandflow("restart " + run.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("the run has already ended"), std::string::npos) << r.output;
  // 4,000 steps is off the every-300 schedule: the row of the last step is there once.
  EXPECT_TRUE(slurp(run / "diagnostics.csv") == csv) << slurp(run / "diagnostics.csv");
  EXPECT_TRUE(slurp(run / "checkpoints/checkpoint_000004000.bin") == ckpt);
}

TEST(RunIntegrity, RestartOfAFolderThatIsNoRunCreatesNothing) {
  const auto dir = scratch("restart_norun");
  std::ofstream(dir / "notes.txt") << "x";
  const Result r = sandflow("restart " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not a sandflow run directory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "checkpoints"));
  EXPECT_FALSE(fs::exists(dir / "snapshots"));
  EXPECT_FALSE(fs::exists(dir / "run.lock"));
}

TEST(RunIntegrity, RestartWithoutCheckpointSaysWhyInTheLog) {
  const auto dir = scratch("restart_nockpt");
  const auto run = dir / "run";
  ASSERT_EQ(sandflow("run " + write_case(dir).string() + " --out " + run.string()).code, 0);
  fs::remove_all(run / "checkpoints");
  const Result r = sandflow("restart " + run.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
  EXPECT_NE(slurp(run / "log.txt").find("sandflow: no complete checkpoint in"), std::string::npos);
}

TEST(RunIntegrity, CaseTooLargeForTheMemoryIsRefusedBeforeItsRunDirectoryExists) {
  const auto dir = scratch("memory");
  const std::string c = write_case(dir).string();
  const auto run = dir / "run";
  // The tiny case needs about 0.4 MiB; a limit of 0.1 MiB (1e-4 GiB) refuses it.
  const std::string limit = " --set run.memory_limit_gib=1e-4";
  for (const std::string& cmd : {"check " + c + limit, "run " + c + limit + " --out " + run.string(),
                                 "check " + small_channel(limit)}) {
    const Result r = sandflow(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("the case needs an estimated"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[run] memory_limit_gib"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(run));
  // Both case types print their estimate.
  for (const std::string& cmd : {"check " + c, "check " + small_channel()}) {
    const Result r = sandflow(cmd);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("memory estimate"), std::string::npos) << r.output;
  }
}

TEST(RunIntegrity, MemoryEstimatesBoundTheMeasuredPeak) {
  // Each case type on a size where its arrays dominate (40-55 MiB), against the peak resident
  // memory the run reports, less the bare process (program, libraries: the peak of the tiny
  // case less its 0.4 MiB estimate). The estimate is to bound the peak from above (refusing
  // what cannot fit) without refusing much that can: measured / estimate in [0.4, 1.0], with
  // 2 MiB for the allocator's and libraries' variation between runs. Measured: 0.93 for the
  // channel; 0.53 for the grains, freshly inserted at a solid fraction of 0.1, which have fewer
  // neighbour slots than the 8 per grain of a settled bed that the estimate counts.
  const auto dir = scratch("memory_measured");
  const std::string c = write_case(dir).string();
  const Result tiny = sandflow("run " + c + " --out " + (dir / "tiny").string() +
                               " --set run.t_end=0.00001 --set bed.settle.t_max=0.00001");
  ASSERT_EQ(tiny.code, 0) << tiny.output;
  const auto [tiny_peak, tiny_est] = peak_and_estimate(tiny.output);
  ASSERT_GT(tiny_peak, 0) << tiny.output;
  const double bare = tiny_peak - tiny_est;
  const std::string grains = "run " + c + " --out " + (dir / "grains").string() +
                             " --set bed.mobile.count=20000 --set domain.hi=[0.03,0.03,0.02]"
                             " --set run.t_end=0.00002 --set bed.settle.t_max=0.00001";
  const std::string fluid = "run " + std::string(SANDFLOW_SOURCE_DIR) +
                            "/cases/channel_open.toml --out " + (dir / "fluid").string() +
                            " --set grid.nx=48 --set grid.ny=48 --set grid.nz=48"
                            " --set run.max_steps=3 --set output.snapshot_interval=0";
  for (const std::string& cmd : {grains, fluid}) {
    const Result r = sandflow(cmd + " --threads 1");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto [peak, est] = peak_and_estimate(r.output);
    ASSERT_GT(est, 30) << r.output;
    EXPECT_LE(peak - bare, est + 2) << cmd << "\n" << r.output;
    EXPECT_GE(peak - bare, 0.4 * est - 2) << cmd << "\n" << r.output;
  }
}

TEST(RunIntegrity, ThreadsAndTimeStepOutOfRangeAreInputErrors) {
  const auto dir = scratch("threads");
  const std::string c = write_case(dir).string();
  for (const char* n : {"0", "-1", "100000"}) {
    const Result r = sandflow("run " + c + " --out " + (dir / "run").string() + " --threads " + n);
    EXPECT_EQ(r.code, 2) << n << "\n" << r.output;
    EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "run"));
  const Result r = sandflow("check " + c + " --set dem.dt=1e-300");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("steps (more than 1e12)"), std::string::npos) << r.output;
}

TEST(RunIntegrity, OverwriteKeepsTheEarlierRunWhenTheNewOneFailsItsSetUp) {
  const auto dir = scratch("overwrite_failed");
  const std::string c = write_case(dir).string();
  const auto run = dir / "run";
  ASSERT_EQ(sandflow("run " + c + " --out " + run.string()).code, 0);
  const std::string config = slurp(run / "config.toml"), log = slurp(run / "log.txt");
  const auto ckpt = run / "checkpoints/checkpoint_000004000.bin";
  const std::string state = slurp(ckpt);
  // 20,000 grains do not fit the box: the case is valid, its bed preparation fails.
  const std::string too_many = " --set bed.mobile.count=20000";
  const Result r = sandflow("run " + c + " --out " + run.string() + " --overwrite" + too_many);
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("cannot hold 20000 grains"), std::string::npos) << r.output;
  EXPECT_TRUE(slurp(run / "config.toml") == config);
  EXPECT_TRUE(slurp(run / "log.txt") == log);
  EXPECT_TRUE(slurp(ckpt) == state);
  // The same failure in a new directory leaves its log, with the message; the next run there
  // is told that there is no checkpoint to restart from.
  const auto fresh = dir / "fresh";
  EXPECT_NE(sandflow("run " + c + " --out " + fresh.string() + too_many).code, 0);
  EXPECT_NE(slurp(fresh / "log.txt").find("cannot hold 20000 grains"), std::string::npos);
  const Result again = sandflow("run " + c + " --out " + fresh.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("holds no checkpoint to restart from"), std::string::npos)
      << again.output;
}

TEST(RunIntegrity, CheckOpensTheInitialStateFile) {
  const auto dir = scratch("check_initial");
  const std::string c = write_case(dir).string();
  // A snapshot of 200 mobile grains of 0.6 mm on 32 fixed ones, to start a case from.
  ASSERT_EQ(sandflow("run " + c + " --out " + (dir / "src").string() +
                     " --set bed.mobile.diameter=0.6e-3 --set run.t_end=0.00001")
                .code,
            0);
  const auto file = dir / "src/snapshots/particles_000000.h5";
  auto with_initial = [&](const fs::path& f) {
    const auto d = dir / f.stem();
    fs::create_directories(d);
    return write_case(d, std::string(tiny_case) + "[bed.initial]\nfrom = \"" + f.string() + "\"\n")
        .string();
  };
  const Result r = sandflow("check " + with_initial(file));
  ASSERT_EQ(r.code, 0) << r.output;
  // The file's grains and diameter, not the config's 0.5 mm [bed.mobile].
  EXPECT_NE(r.output.find("32 + 200 = 232"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max mobile)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("; 0.0006 m"), std::string::npos) << r.output;
  const Result missing = sandflow("check " + with_initial(dir / "nope.h5"));
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find((dir / "nope.h5").string()), std::string::npos) << missing.output;
}
