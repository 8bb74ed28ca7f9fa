// `sandflow restart` end to end: a run stopped and continued gives the uninterrupted run's
// results bit for bit (the whole state, read back from the checkpoint and the resolved config).
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "cli_support.hpp"

using namespace cli_support;

namespace {

// The rows of diagnostics.csv (header kept) whose step (second column) is a multiple of
// `every`: the scheduled rows, without the row a stop between them adds.
std::string scheduled_rows(const std::string& csv, long every) {
  std::istringstream in(csv);
  std::string line, out;
  for (bool header = true; std::getline(in, line); header = false) {
    const auto a = line.find(',');
    const auto b = line.find(',', a + 1);
    if (header || std::stol(line.substr(a + 1, b - a - 1)) % every == 0) out += line + "\n";
  }
  return out;
}

}  // namespace

TEST(Cli, RestartReproducesTheUninterruptedRunBitForBit) {
  const auto dir = scratch("restart");
  const std::string c = write_case(dir).string();
  const auto whole = dir / "whole", split = dir / "split";
  ASSERT_EQ(sandflow("run " + c + " --out " + whole.string()).code, 0);
  // 1,000 steps of settling, then 4,000 of release. Interrupted at step 1,700 (between
  // checkpoints), then restarted: it resumes from the step-1,700 checkpoint written at the
  // stop (max_steps is lifted at the restart).
  ASSERT_EQ(sandflow("run " + c + " --out " + split.string() + " --set run.max_steps=1700").code, 0);
  const Result r = sandflow("restart " + split.string() + " --set run.max_steps=0");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("resuming at"), std::string::npos) << r.output;
  const std::string final_ckpt = "checkpoints/checkpoint_000005000.bin";
  ASSERT_TRUE(fs::exists(whole / final_ckpt));
  ASSERT_TRUE(fs::exists(split / final_ckpt));
  // The whole state (grains, contact history, counters, snapshot numbering): byte for byte.
  EXPECT_TRUE(slurp(whole / final_ckpt) == slurp(split / final_ckpt));
  // The diagnostics series has each step once. The split run also keeps the row written at the
  // stop (step 1,700, off the every-250 schedule; docs/running.md); the rest is identical.
  const std::string w = slurp(whole / "diagnostics.csv"), s = slurp(split / "diagnostics.csv");
  EXPECT_EQ(scheduled_rows(w, 250), w);
  EXPECT_EQ(w, scheduled_rows(s, 250));
  EXPECT_NE(s.find(",1700,"), std::string::npos) << s;
  // The snapshot written at the stop was replaced by the restarted run's next one: the same
  // ParaView collection (same numbers, same times) as the uninterrupted run.
  EXPECT_EQ(slurp(whole / "snapshots/particles.xmf"), slurp(split / "snapshots/particles.xmf"));
  // What a user opens: config, log, series, ParaView collection.
  for (const char* f : {"config.toml", "log.txt", "snapshots/particles.xmf"})
    EXPECT_TRUE(fs::exists(split / f)) << f;
}

TEST(Cli, RestartInsideTheSettlingStageReproducesTheUninterruptedRun) {
  // The settling stage is run by the driver like any other: a stop inside it (step 600 of its
  // 1,000) leaves a checkpoint with the settling monitor's state, and the restarted run goes
  // on settling, releases at the same step and ends in the same state, byte for byte.
  const auto dir = scratch("restart_settle");
  const std::string c = write_case(dir).string();
  const auto whole = dir / "whole", split = dir / "split";
  ASSERT_EQ(sandflow("run " + c + " --out " + whole.string()).code, 0);
  ASSERT_EQ(sandflow("run " + c + " --out " + split.string() + " --set run.max_steps=600").code, 0);
  const Result r = sandflow("restart " + split.string() + " --set run.max_steps=0");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("stage 1"), std::string::npos) << r.output;
  const std::string final_ckpt = "checkpoints/checkpoint_000005000.bin";
  ASSERT_TRUE(fs::exists(whole / final_ckpt));
  ASSERT_TRUE(fs::exists(split / final_ckpt));
  EXPECT_TRUE(slurp(whole / final_ckpt) == slurp(split / final_ckpt));
  // The stage boundaries are recorded once, at the same time and step.
  EXPECT_EQ(slurp(whole / "stages.csv"), slurp(split / "stages.csv"));
}
