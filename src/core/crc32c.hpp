#pragma once
// CRC-32C (Castagnoli polynomial, reflected 0x82F63B78; RFC 3720 appendix B.4): the checksum of
// a checkpoint's payload, so that a file damaged on disk or in a copy is detected on restart.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace sandflow {

/// The CRC-32C of `n` bytes at `data`, continuing from `crc` (the value of the bytes before,
/// 0 for none): crc32c(b, crc32c(a)) == crc32c(a + b).
std::uint32_t crc32c(const void* data, std::size_t n, std::uint32_t crc = 0);
inline std::uint32_t crc32c(std::string_view s, std::uint32_t crc = 0) {
  return crc32c(s.data(), s.size(), crc);
}

}  // namespace sandflow
