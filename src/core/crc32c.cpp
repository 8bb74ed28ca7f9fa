#include "core/crc32c.hpp"

#include <array>

namespace sandflow {

namespace {
// Remainder of each byte value, bit-reflected: one table lookup per byte.
constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t r = b;
    for (int k = 0; k < 8; ++k) r = (r >> 1) ^ ((r & 1u) ? 0x82F63B78u : 0u);
    t[b] = r;
  }
  return t;
}
constexpr auto table = make_table();
}  // namespace

std::uint32_t crc32c(const void* data, std::size_t n, std::uint32_t crc) {
  // Initial value and final XOR are all ones; inverting on entry and exit makes calls chain.
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t r = ~crc;
  for (std::size_t i = 0; i < n; ++i) r = (r >> 8) ^ table[(r ^ p[i]) & 0xFFu];
  return ~r;
}

}  // namespace sandflow
