#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>

#include "core/atomic_file.hpp"
#include "core/crc32c.hpp"

namespace sandflow::io {

namespace {
// Version 02 adds the CRC-32C of the payload; version 01 files (no checksum) still load.
constexpr char magic[8] = {'S', 'F', 'C', 'K', 'P', 'T', '0', '2'};
constexpr char magic_v1[8] = {'S', 'F', 'C', 'K', 'P', 'T', '0', '1'};

template <class T>
void append(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
}  // namespace

void CheckpointWriter::write(const std::filesystem::path& path) const {
  // Layout: magic, then the payload: entry count, per entry: name length, name, element size,
  // byte count, bytes; then the CRC-32C of the payload, and a trailing magic that marks a
  // complete file.
  std::string out(magic, sizeof(magic));
  append(out, static_cast<std::uint64_t>(entries().size()));
  for (const auto& [name, e] : entries()) {
    append(out, static_cast<std::uint64_t>(name.size()));
    out += name;
    append(out, e.elem_size);
    append(out, static_cast<std::uint64_t>(e.bytes.size()));
    out.append(e.bytes.data(), e.bytes.size());
  }
  append(out, crc32c(std::string_view(out).substr(sizeof(magic))));
  out.append(magic, sizeof(magic));
  write_file_atomic(path, out);
}

namespace {

// The entries of the checkpoint file at `path`.
ArchiveEntries read_checkpoint(const std::filesystem::path& path) {
  const std::string data = read_file(path);
  const bool v1 = data.size() >= 8 && std::memcmp(data.data(), magic_v1, 8) == 0;
  if (data.size() < 8 || (!v1 && std::memcmp(data.data(), magic, 8) != 0))
    throw RunError(fmt::format("{} is not a sandflow checkpoint", path.string()));
  // The payload ends before the checksum (4 bytes, version 02) and the trailing magic.
  const std::size_t tail = v1 ? 8 : 12;
  if (data.size() < 8 + 8 + tail ||
      std::memcmp(data.data() + data.size() - 8, v1 ? magic_v1 : magic, 8) != 0)
    throw RunError(fmt::format("checkpoint {} is truncated or incomplete", path.string()));
  const std::size_t end = data.size() - tail;
  if (!v1) {
    // Checked before anything is parsed: a damaged length field could ask for any allocation.
    std::uint32_t stored = 0;
    std::memcpy(&stored, data.data() + end, 4);
    const std::uint32_t actual = crc32c(data.data() + 8, end - 8);
    if (stored != actual)
      throw RunError(fmt::format("checkpoint {} is damaged: CRC-32C of its contents is {:08x}, "
                                 "written as {:08x}",
                                 path.string(), actual, stored));
  }
  std::size_t pos = 8;
  auto take = [&](void* dst, std::size_t n) {
    if (n > end - pos) throw RunError(fmt::format("checkpoint {} is truncated", path.string()));
    std::memcpy(dst, data.data() + pos, n);
    pos += n;
  };
  ArchiveEntries entries;
  std::uint64_t count = 0;
  take(&count, 8);
  for (std::uint64_t k = 0; k < count; ++k) {
    std::uint64_t len = 0, elem = 0, n = 0;
    take(&len, 8);
    if (len > end - pos) throw RunError(fmt::format("checkpoint {} is truncated", path.string()));
    std::string name(len, '\0');
    take(name.data(), len);
    take(&elem, 8);
    take(&n, 8);
    if (n > end - pos) throw RunError(fmt::format("checkpoint {} is truncated", path.string()));
    ArchiveEntry e{elem, std::vector<char>(n)};
    take(e.bytes.data(), n);
    entries[name] = std::move(e);
  }
  if (pos != end)
    throw RunError(fmt::format("checkpoint {} has {} bytes after its last entry", path.string(),
                               end - pos));
  return entries;
}

}  // namespace

CheckpointReader::CheckpointReader(const std::filesystem::path& path)
    : ArchiveReader(read_checkpoint(path), "checkpoint " + path.string()), path_(path) {}

}  // namespace sandflow::io
