// A run stopped by the batch system: SIGUSR1 writes a checkpoint and the run goes on, SIGTERM
// writes a checkpoint and a snapshot and stops with exit code 3 (second signal:
// tests/driver/stop_signal_test.cpp);
// while it runs nobody else may write its directory; a damaged checkpoint is skipped for the
// one before; and `restart` reaches the uninterrupted run's final state bit for bit.
#include <gtest/gtest.h>
#include <signal.h>

#include <regex>
#include <string>

#include "cli_support.hpp"

using namespace cli_support;

TEST(Signals, TermStopsWithACheckpointThatRestartContinuesBitForBit) {
  const auto dir = scratch("signals");
  const std::string c = write_case(dir).string();
  // 1,000 settling steps and 20,000 run steps (about a second): long enough to be signalled in
  // the middle (in either stage: the driver runs both).
  const std::string longer = " --set run.t_end=0.02 --set output.checkpoint_interval=0.002";
  const auto whole = dir / "whole", split = dir / "split";
  ASSERT_EQ(sandflow("run " + c + " --out " + whole.string() + longer).code, 0);

  const Background b = start_sandflow("run " + c + " --out " + split.string() + longer,
                                      dir / "split.out");
  ASSERT_TRUE(wait_for_text(b.output, "SIGUSR1 checkpoints")) << slurp(b.output);
  kill(b.pid, SIGUSR1);
  ASSERT_TRUE(wait_for_text(b.output, "the run goes on")) << slurp(b.output);
  // Nobody else writes the directory while the run holds it: not a new run, not a restart.
  // (The run is paused meanwhile, so that it cannot reach its end on a busy machine.)
  kill(b.pid, SIGSTOP);
  for (const std::string& other : {"run " + c + " --out " + split.string() + " --overwrite",
                                   "restart " + split.string()}) {
    const Result r = sandflow(other);
    EXPECT_EQ(r.code, 2) << other << "\n" << r.output;
    EXPECT_NE(r.output.find("is in use by another sandflow (host pid: "), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(" " + std::to_string(b.pid) + ")"), std::string::npos) << r.output;
  }
  kill(b.pid, SIGTERM);  // delivered when it goes on
  kill(b.pid, SIGCONT);
  ASSERT_EQ(wait_exit(b), 3) << slurp(b.output);  // exit code of a stop by signal (running.md)
  const std::string out = slurp(b.output);

  // The SIGUSR1 checkpoint and the stop's checkpoint, at the steps the log names.
  std::smatch m;
  const std::string usr1_pattern = "SIGUSR1: checkpoint at step ([0-9]+)";
  ASSERT_TRUE(std::regex_search(out, m, std::regex(usr1_pattern))) << out;
  const long usr1_step = std::stol(m[1]);
  ASSERT_TRUE(std::regex_search(out, m, std::regex("SIGTERM received: stopped at step ([0-9]+)")))
      << out;
  const long stop_step = std::stol(m[1]);
  ASSERT_LT(stop_step, 21000) << "the run ended before the signal:\n" << out;
  auto ckpt = [&](long step) {
    char name[64];
    std::snprintf(name, sizeof name, "checkpoints/checkpoint_%09ld.bin", step);
    return split / name;
  };
  EXPECT_TRUE(fs::exists(ckpt(stop_step))) << out;
  EXPECT_TRUE(fs::exists(ckpt(usr1_step)) || stop_step - usr1_step > 6000) << out;
  EXPECT_NE(slurp(split / "log.txt").find("SIGTERM received"), std::string::npos);

  // The stop's checkpoint gets one flipped byte: restart warns, skips it, and continues from
  // the one before (same run, so the same final state).
  std::string bytes = slurp(ckpt(stop_step));
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0x01);
  std::ofstream(ckpt(stop_step), std::ios::binary) << bytes;
  const Result r = sandflow("restart " + split.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: skipping checkpoint " + ckpt(stop_step).string()),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("damaged"), std::string::npos) << r.output;
  const std::string final_ckpt = "checkpoints/checkpoint_000021000.bin";
  ASSERT_TRUE(fs::exists(whole / final_ckpt));
  EXPECT_TRUE(slurp(whole / final_ckpt) == slurp(split / final_ckpt));
  EXPECT_EQ(slurp(whole / "snapshots/particles.xmf"), slurp(split / "snapshots/particles.xmf"));
}

// SIGTERM while the bed settles: settling is a driver stage like the run, so the stop leaves a
// checkpoint inside it (exit 3), and the restart settles on, releases at the same step and ends
// in the uninterrupted run's state byte for byte.
TEST(Signals, TermDuringSettlingCheckpointsAndRestartContinuesBitForBit) {
  const auto dir = scratch("signals_settle");
  const std::string c = write_case(dir).string();
  // 30,000 settling steps (the grains are still falling: no early end), then 1,000 run steps.
  const std::string longer = " --set bed.settle.t_max=0.03 --set run.t_end=0.001";
  const auto whole = dir / "whole", split = dir / "split";
  ASSERT_EQ(sandflow("run " + c + " --out " + whole.string() + longer).code, 0);
  const Background b = start_sandflow("run " + c + " --out " + split.string() + longer,
                                      dir / "split.out");
  ASSERT_TRUE(wait_for_text(b.output, "stage 1 of 2: settle")) << slurp(b.output);
  kill(b.pid, SIGTERM);
  ASSERT_EQ(wait_exit(b), 3) << slurp(b.output);
  const std::string out = slurp(b.output);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("SIGTERM received: stopped at step ([0-9]+)")))
      << out;
  ASSERT_LT(std::stol(m[1]), 30000) << "the signal came after settling:\n" << out;
  const Result r = sandflow("restart " + split.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string final_ckpt = "checkpoints/checkpoint_000031000.bin";
  ASSERT_TRUE(fs::exists(whole / final_ckpt));
  EXPECT_TRUE(slurp(whole / final_ckpt) == slurp(split / final_ckpt));
  EXPECT_EQ(slurp(whole / "stages.csv"), slurp(split / "stages.csv"));
}
