// The run directory: layout, refusal to overwrite, checkpoint naming, the newest complete
// checkpoint (a truncated newer one is skipped) and pruning.
#include "io/run_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "../input_error.hpp"
#include "io_test_support.hpp"

using namespace sandflow;
using namespace sandflow::io::test;
using sandflow::test::input_error_of;
namespace fs = std::filesystem;

namespace {
void write_checkpoint(const io::RunDir& run, long step) {
  io::CheckpointWriter w;
  w.put("step", step);
  w.put("state", std::vector<double>(1000, static_cast<double>(step)));
  w.write(run.checkpoint_file(step));
}
}  // namespace

TEST(RunDir, CreatesLayout) {
  ScratchDir dir;
  const auto run = io::RunDir::create(dir.path() / "run", false);
  EXPECT_TRUE(fs::is_directory(run.snapshot_dir()));
  EXPECT_TRUE(fs::is_directory(run.checkpoint_dir()));
  run.write_config("[dem]\ndt = 1e-06\n");
  EXPECT_EQ(slurp(dir.path() / "run" / "config.toml"), "[dem]\ndt = 1e-06\n");
  EXPECT_EQ(run.log_file(), dir.path() / "run" / "log.txt");
  EXPECT_EQ(run.diagnostics_file(), dir.path() / "run" / "diagnostics.csv");
  EXPECT_EQ(run.checkpoint_file(42).filename(), "checkpoint_000000042.bin");
  // An existing empty folder is fine.
  fs::create_directories(dir.path() / "empty");
  EXPECT_NO_THROW(io::RunDir::create(dir.path() / "empty", false));
}

TEST(RunDir, RefusesToOverwriteUnlessAsked) {
  ScratchDir dir;
  const auto root = dir.path() / "run";
  const auto run = io::RunDir::create(root, false);
  run.write_config("a = 1\n");
  std::ofstream(root / "notes.txt") << "mine";
  const auto msg = input_error_of([&] { io::RunDir::create(root, false); });
  EXPECT_NE(msg.find("not empty"), std::string::npos) << msg;
  EXPECT_NE(msg.find(root.string()), std::string::npos) << msg;
  EXPECT_TRUE(fs::exists(root / "config.toml"));
  // Overwriting removes the run's own files, not others'.
  io::RunDir::create(root, true);
  EXPECT_FALSE(fs::exists(root / "config.toml"));
  EXPECT_TRUE(fs::exists(root / "notes.txt"));
  EXPECT_TRUE(fs::is_directory(root / "checkpoints"));
  EXPECT_NE(input_error_of([&] { io::RunDir::open(dir.path() / "missing"); }), "");
}

TEST(RunDir, NewestCompleteCheckpointSkipsTruncatedOne) {
  ScratchDir dir;
  const auto run = io::RunDir::create(dir.path() / "run", false);
  EXPECT_FALSE(run.newest_checkpoint().has_value());
  for (long step : {100, 200, 300}) write_checkpoint(run, step);
  // The newest checkpoint loses its second half (a disk filled up, a copy was cut short).
  const auto newest = run.checkpoint_file(300);
  fs::resize_file(newest, fs::file_size(newest) / 2);
  // Files that are not checkpoints of this layout are ignored.
  std::ofstream(run.checkpoint_dir() / ".checkpoint_000000400.bin.tmp.1") << "partial";
  std::ofstream(run.checkpoint_dir() / "notes.txt") << "x";

  const auto all = run.checkpoints();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all.front().first, 100);
  EXPECT_EQ(all.back().first, 300);
  const auto r = run.newest_checkpoint();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->path(), run.checkpoint_file(200));
  EXPECT_EQ(r->get<long>("step"), 200);

  // With every checkpoint unreadable there is none to restart from.
  for (long step : {100, 200}) std::ofstream(run.checkpoint_file(step)) << "garbage";
  EXPECT_FALSE(run.newest_checkpoint().has_value());
}

TEST(RunDir, PruneKeepsNewest) {
  ScratchDir dir;
  const auto run = io::RunDir::create(dir.path() / "run", false);
  for (long step : {5, 50, 500, 5000}) write_checkpoint(run, step);
  run.prune_checkpoints(2);
  const auto all = run.checkpoints();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].first, 500);
  EXPECT_EQ(all[1].first, 5000);
  EXPECT_THROW(run.prune_checkpoints(0), RunError);
}

TEST(RunDir, OpenForRestartRemovesStaleTemporaries) {
  ScratchDir dir;
  const auto root = dir.path() / "run";
  const auto run = io::RunDir::create(root, false);
  write_checkpoint(run, 10);
  // A run killed while writing leaves its temporaries (".NAME.tmp.PID") behind.
  const auto stale_ckpt = run.checkpoint_dir() / ".checkpoint_000000020.bin.tmp.999999";
  const auto stale_h5 = run.snapshot_dir() / ".particles_000003.h5.tmp.12345";
  std::ofstream(stale_ckpt) << "partial";
  std::ofstream(stale_h5) << "partial";
  std::ofstream(run.snapshot_dir() / ".hidden_notes") << "kept";
  const auto again = io::RunDir::open(root);
  EXPECT_FALSE(fs::exists(stale_ckpt));
  EXPECT_FALSE(fs::exists(stale_h5));
  EXPECT_TRUE(fs::exists(run.snapshot_dir() / ".hidden_notes"));
  EXPECT_TRUE(fs::exists(run.checkpoint_file(10)));
  ASSERT_TRUE(again.newest_checkpoint().has_value());
}
