// A write that fails says why: the reason from the system (errno text), here "File too large"
// from a file-size limit, which fails a write the way a full disk does (ENOSPC) without needing
// a full disk; and the final name never holds a partial file.
#include "core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "../io/io_test_support.hpp"

using sandflow::io::test::ScratchDir;

TEST(AtomicFile, FailedWriteNamesTheReason) {
  ScratchDir dir;
  const auto target = dir.path() / "big.bin";
  const std::string msg = sandflow::io::test::error_under_file_size_limit(
      [&] { sandflow::write_file_atomic(target, std::string(1 << 16, 'x')); });
  EXPECT_NE(msg.find("cannot write"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(target));
  // Nor is its temporary left behind.
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}
