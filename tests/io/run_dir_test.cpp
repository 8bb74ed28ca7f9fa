// The run directory: layout, refusal to overwrite, checkpoint naming, the newest complete
// checkpoint (a truncated newer one is skipped) and pruning.
#include "io/run_dir.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <functional>

#include "core/error.hpp"
#include "../input_error.hpp"
#include "io/checkpoint.hpp"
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
  {
    const auto run = io::RunDir::create(root, false);
    run.write_config("a = 1\n");
    write_checkpoint(run, 10);
  }
  std::ofstream(root / "notes.txt") << "mine";
  std::ofstream(root / "checkpoints" / "README") << "mine too";
  std::ofstream(root / "snapshots" / "my_plot.png") << "and this";
  std::ofstream(root / "snapshots" / "particles_000000.h5") << "the run's";
  const auto msg = input_error_of([&] { io::RunDir::create(root, false); });
  EXPECT_NE(msg.find("not empty"), std::string::npos) << msg;
  EXPECT_NE(msg.find("restart from it"), std::string::npos) << msg;
  EXPECT_NE(msg.find(root.string()), std::string::npos) << msg;
  EXPECT_TRUE(fs::exists(root / "config.toml"));
  // Overwriting removes the run's own files, not others', in the sub-folders too.
  {
    io::RunDir::create(root, true);
  }
  EXPECT_FALSE(fs::exists(root / "config.toml"));
  EXPECT_FALSE(fs::exists(root / "checkpoints" / "checkpoint_000000010.bin"));
  EXPECT_FALSE(fs::exists(root / "snapshots" / "particles_000000.h5"));
  EXPECT_TRUE(fs::exists(root / "notes.txt"));
  EXPECT_TRUE(fs::exists(root / "checkpoints" / "README"));
  EXPECT_TRUE(fs::exists(root / "snapshots" / "my_plot.png"));
  EXPECT_NE(input_error_of([&] { io::RunDir::open(dir.path() / "missing"); }), "");
}

TEST(RunDir, RunWithoutCheckpointIsNotOfferedForRestart) {
  // A run that failed before its first checkpoint leaves its config and log: a new run there
  // is told that there is nothing to restart from.
  ScratchDir dir;
  const auto root = dir.path() / "run";
  { io::RunDir::create(root, false).write_config("a = 1\n"); }
  const auto msg = input_error_of([&] { io::RunDir::create(root, false); });
  EXPECT_NE(msg.find("holds no checkpoint"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("restart from it"), std::string::npos) << msg;
}

TEST(RunDir, RestartOfAFolderThatIsNoRunCreatesNothing) {
  ScratchDir dir;
  const auto msg = input_error_of([&] { io::RunDir::open(dir.path()); });
  EXPECT_NE(msg.find("not a sandflow run directory"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(RunDir, OneWriterAtATime) {
  ScratchDir dir;
  const auto root = dir.path() / "run";
  const auto first = io::RunDir::create(root, false);
  first.write_config("a = 1\n");
  // Refused while the first holds the directory: a new run, an overwrite and a restart, each
  // told who holds it.
  const std::string holder = fmt::format("host pid: {} {}", io::host_name(), ::getpid());
  for (const auto& attempt :
       {std::function<void()>([&] { io::RunDir::create(root, true); }),
        std::function<void()>([&] { io::RunDir::open(root); })}) {
    const auto msg = input_error_of(attempt);
    EXPECT_NE(msg.find("in use by another sandflow (" + holder + ")"), std::string::npos) << msg;
  }
  EXPECT_TRUE(fs::exists(root / "config.toml"));  // the overwrite did not get to remove it
  EXPECT_EQ(slurp(io::RunLock::file_of(root)), fmt::format("{} {}\n", io::host_name(), ::getpid()));
}

TEST(RunDir, StaleLockOfADeadProcessIsTakenOver) {
  ScratchDir dir;
  const auto root = dir.path() / "run";
  { io::RunDir::create(root, false).write_config("a = 1\n"); }
  EXPECT_EQ(slurp(io::RunLock::file_of(root)), "");  // a clean end leaves no holder
  // A process of this host that has ended, named in the lock file as a killed run leaves it:
  // first while it is a zombie (ended, not yet reaped: its pid still exists), then reaped.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  const auto state = [&] {  // /proc/PID/stat: "PID (COMMAND) STATE ..."
    std::ifstream in(fmt::format("/proc/{}/stat", child));
    std::string s;
    std::getline(in, s);
    const auto c = s.rfind(')');
    return c == std::string::npos || c + 2 >= s.size() ? '?' : s[c + 2];
  };
  while (state() != 'Z') usleep(1000);
  std::ofstream(io::RunLock::file_of(root)) << io::host_name() << " " << child << "\n";
  { EXPECT_NE(io::RunDir::open(root).lock_note(), ""); }
  waitpid(child, nullptr, 0);
  std::ofstream(io::RunLock::file_of(root)) << io::host_name() << " " << child << "\n";
  const auto again = io::RunDir::open(root);
  EXPECT_NE(again.lock_note().find(fmt::format("stale lock {} of pid {} on host {}",
                                               io::RunLock::file_of(root).string(), child,
                                               io::host_name())),
            std::string::npos)
      << again.lock_note();
  EXPECT_EQ(slurp(io::RunLock::file_of(root)), fmt::format("{} {}\n", io::host_name(), ::getpid()));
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

TEST(RunDir, NewestCheckpointSkipsOneWithAFlippedByte) {
  ScratchDir dir;
  const auto run = io::RunDir::create(dir.path() / "run", false);
  for (long step : {100, 200}) write_checkpoint(run, step);
  // One byte inside the state array of the newest file changes (bad sector, faulty copy):
  // size, header and trailer are intact, only the checksum can tell.
  const auto newest = run.checkpoint_file(200);
  std::string bytes = slurp(newest);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  std::ofstream(newest, std::ios::binary) << bytes;
  testing::internal::CaptureStdout();
  const auto r = run.newest_checkpoint();
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->path(), run.checkpoint_file(100));
  EXPECT_EQ(r->get_vector<double>("state"), std::vector<double>(1000, 100.0));
  EXPECT_NE(out.find("warning: skipping checkpoint " + newest.string()), std::string::npos) << out;
  EXPECT_NE(out.find("damaged"), std::string::npos) << out;
}

TEST(RunDir, ChecksumlessCheckpointsOfVersion01StillLoad) {
  // Written byte by byte as the first format did: magic, entry count, one entry, magic.
  ScratchDir dir;
  const auto run = io::RunDir::create(dir.path() / "run", false);
  std::string b = "SFCKPT01";
  auto put64 = [&](std::uint64_t v) { b.append(reinterpret_cast<const char*>(&v), 8); };
  const long step = 7;
  put64(1);
  put64(4);
  b += "step";
  put64(sizeof(long));
  put64(sizeof(long));
  b.append(reinterpret_cast<const char*>(&step), sizeof(long));
  b += "SFCKPT01";
  std::ofstream(run.checkpoint_file(7), std::ios::binary) << b;
  const auto r = run.newest_checkpoint();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->get<long>("step"), 7);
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
  fs::path stale_ckpt, stale_h5, hidden, ckpt;
  {
    const auto run = io::RunDir::create(root, false);
    write_checkpoint(run, 10);
    run.write_config("a = 1\n");
    // A run killed while writing leaves its temporaries (".NAME.tmp.PID") behind.
    stale_ckpt = run.checkpoint_dir() / ".checkpoint_000000020.bin.tmp.999999";
    stale_h5 = run.snapshot_dir() / ".particles_000003.h5.tmp.12345";
    hidden = run.snapshot_dir() / ".hidden_notes";
    ckpt = run.checkpoint_file(10);
    std::ofstream(stale_ckpt) << "partial";
    std::ofstream(stale_h5) << "partial";
    std::ofstream(hidden) << "kept";
  }
  const auto again = io::RunDir::open(root);
  EXPECT_FALSE(fs::exists(stale_ckpt));
  EXPECT_FALSE(fs::exists(stale_h5));
  EXPECT_TRUE(fs::exists(hidden));
  EXPECT_TRUE(fs::exists(ckpt));
  ASSERT_TRUE(again.newest_checkpoint().has_value());
}
