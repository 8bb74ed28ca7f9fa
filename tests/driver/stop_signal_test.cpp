// The stop handlers: a first SIGINT or SIGTERM only asks the driver to stop after its step (the
// end to end test: tests/app/signal_test.cpp); a second one stops the process at once.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "driver/driver.hpp"

TEST(Signals, SecondSignalStopsAtOnce) {
  // In a child process: the first SIGTERM only asks the driver to stop; the second one ends the
  // process by the signal's default action.
  const pid_t child = fork();
  if (child == 0) {
    sandflow::install_stop_handlers();
    raise(SIGTERM);
    raise(SIGINT);
    _exit(0);  // reached only if the second signal was swallowed
  }
  ASSERT_GT(child, 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
}
