// A write that fails says why: the reason from the system (errno text), here "File too large"
// from a file-size limit, which fails a write the way a full disk does (ENOSPC) without needing
// a full disk; and the final name never holds a partial file.
#include "core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "../io/io_test_support.hpp"

using sandflow::io::test::ScratchDir;

TEST(AtomicFile, FailedWriteNamesTheReason) {
  ScratchDir dir;
  const auto target = dir.path() / "big.bin";
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  // In a child: the limit and the ignored SIGXFSZ stay out of the test process.
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &lim);
    std::string msg = "no error";
    try {
      sandflow::write_file_atomic(target, std::string(1 << 16, 'x'));
    } catch (const sandflow::RunError& e) {
      msg = e.what();
    }
    const ssize_t n = write(fds[1], msg.data(), msg.size());
    _exit(n == static_cast<ssize_t>(msg.size()) ? 0 : 1);
  }
  close(fds[1]);
  std::string msg;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) msg.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_NE(msg.find("cannot write"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(target));
  // Nor is its temporary left behind.
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}
