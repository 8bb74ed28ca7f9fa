#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>

#include "core/atomic_file.hpp"

namespace sandflow::io {

namespace {
constexpr char magic[8] = {'S', 'F', 'C', 'K', 'P', 'T', '0', '1'};

template <class T>
void append(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
}  // namespace

void CheckpointWriter::put_bytes(const std::string& name, std::size_t elem, const void* data,
                                 std::size_t n) {
  Entry e{elem, std::vector<char>(n)};
  if (n) std::memcpy(e.bytes.data(), data, n);
  entries_[name] = std::move(e);
}

void CheckpointWriter::write(const std::filesystem::path& path) const {
  // Layout: magic, entry count, then per entry: name length, name, element size, byte count,
  // bytes; a trailing magic marks a complete file.
  std::string out(magic, sizeof(magic));
  append(out, static_cast<std::uint64_t>(entries_.size()));
  for (const auto& [name, e] : entries_) {
    append(out, static_cast<std::uint64_t>(name.size()));
    out += name;
    append(out, e.elem_size);
    append(out, static_cast<std::uint64_t>(e.bytes.size()));
    out.append(e.bytes.data(), e.bytes.size());
  }
  out.append(magic, sizeof(magic));
  write_file_atomic(path, out);
}

CheckpointReader::CheckpointReader(const std::filesystem::path& path) : path_(path) {
  const std::string data = read_file(path);
  std::size_t pos = 0;
  auto take = [&](void* dst, std::size_t n) {
    if (pos + n > data.size()) throw RunError(fmt::format("checkpoint {} is truncated", path.string()));
    std::memcpy(dst, data.data() + pos, n);
    pos += n;
  };
  char m[8];
  take(m, 8);
  if (std::memcmp(m, magic, 8) != 0)
    throw RunError(fmt::format("{} is not a sandflow checkpoint", path.string()));
  std::uint64_t count = 0;
  take(&count, 8);
  for (std::uint64_t k = 0; k < count; ++k) {
    std::uint64_t len = 0, elem = 0, n = 0;
    take(&len, 8);
    std::string name(len, '\0');
    take(name.data(), len);
    take(&elem, 8);
    take(&n, 8);
    Entry e{elem, std::vector<char>(n)};
    take(e.bytes.data(), n);
    entries_[name] = std::move(e);
  }
  take(m, 8);
  if (std::memcmp(m, magic, 8) != 0)
    throw RunError(fmt::format("checkpoint {} is incomplete", path.string()));
}

const CheckpointReader::Entry& CheckpointReader::entry(const std::string& name,
                                                       std::size_t elem) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw RunError(bad(name, "is missing"));
  if (it->second.elem_size != elem) throw RunError(bad(name, "has the wrong element type"));
  return it->second;
}

std::string CheckpointReader::bad(const std::string& name, const std::string& what) const {
  return fmt::format("checkpoint {}: entry '{}' {}", path_.string(), name, what);
}

}  // namespace sandflow::io
