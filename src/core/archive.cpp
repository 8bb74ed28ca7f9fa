#include "core/archive.hpp"

namespace sandflow {

void ArchiveWriter::put_bytes(const std::string& name, std::size_t elem, const void* data,
                              std::size_t n) {
  ArchiveEntry e{elem, std::vector<char>(n)};
  if (n) std::memcpy(e.bytes.data(), data, n);
  entries_[name] = std::move(e);
}

const ArchiveEntry& ArchiveReader::entry(const std::string& name, std::size_t elem) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw RunError(bad(name, "is missing"));
  if (it->second.elem_size != elem) throw RunError(bad(name, "has the wrong element type"));
  return it->second;
}

std::string ArchiveReader::bad(const std::string& name, const std::string& what) const {
  return source_ + ": entry '" + name + "' " + what;
}

}  // namespace sandflow
