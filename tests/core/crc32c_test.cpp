// CRC-32C against the published check values: the catalogue's "123456789" check and the three
// 32-byte vectors of RFC 3720 appendix B.4 (iSCSI), exact integers, so no tolerance.
#include "core/crc32c.hpp"

#include <gtest/gtest.h>

#include <string>

using sandflow::crc32c;

TEST(Crc32c, PublishedCheckValues) {
  EXPECT_EQ(crc32c(std::string("123456789")), 0xE3069283u);
  EXPECT_EQ(crc32c(std::string(32, '\0')), 0x8A9136AAu);
  EXPECT_EQ(crc32c(std::string(32, '\xFF')), 0x62A8AB43u);
  std::string ascending(32, '\0'), descending(32, '\0');
  for (int i = 0; i < 32; ++i) {
    ascending[i] = static_cast<char>(i);
    descending[i] = static_cast<char>(31 - i);
  }
  EXPECT_EQ(crc32c(ascending), 0x46DD794Eu);
  EXPECT_EQ(crc32c(descending), 0x113FDB5Cu);
  EXPECT_EQ(crc32c(std::string()), 0u);
}

TEST(Crc32c, ChainsAndSeesEveryBitFlip) {
  const std::string a = "sandflow checkpoint ", b = "payload of any length";
  EXPECT_EQ(crc32c(b, crc32c(a)), crc32c(a + b));
  // A CRC detects every single-bit error: flip each bit of a 64-byte message in turn.
  std::string msg(64, '\0');
  for (int i = 0; i < 64; ++i) msg[i] = static_cast<char>(37 * i + 11);
  const auto good = crc32c(msg);
  for (std::size_t i = 0; i < msg.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = msg;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      EXPECT_NE(crc32c(bad), good) << "byte " << i << " bit " << bit;
    }
}
