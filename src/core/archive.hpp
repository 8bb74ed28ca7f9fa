#pragma once
// An archive of named arrays and scalars in memory: what each module puts to be continued bit for
// bit (contact history included) and gets back. The engines save into it and load from it;
// io/checkpoint.hpp gives it a file (format, CRC, atomic write), so no engine depends on io.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace sandflow {

/// One named entry: its element size (a check on reading) and its bytes.
struct ArchiveEntry {
  std::uint64_t elem_size = 0;
  std::vector<char> bytes;
};
using ArchiveEntries = std::map<std::string, ArchiveEntry>;

class ArchiveWriter {
 public:
  template <class T>
  void put(const std::string& name, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, sizeof(T), v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void put(const std::string& name, const T& scalar) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, sizeof(T), &scalar, sizeof(T));
  }
  void put_string(const std::string& name, const std::string& s) {
    put_bytes(name, 1, s.data(), s.size());
  }
  const ArchiveEntries& entries() const { return entries_; }

 private:
  void put_bytes(const std::string& name, std::size_t elem, const void* data, std::size_t n);
  ArchiveEntries entries_;
};

class ArchiveReader {
 public:
  /// `source` names the archive in error messages (e.g. "checkpoint PATH").
  ArchiveReader(ArchiveEntries entries, std::string source)
      : entries_(std::move(entries)), source_(std::move(source)) {}
  bool has(const std::string& name) const { return entries_.count(name) > 0; }
  template <class T>
  std::vector<T> get_vector(const std::string& name) const {
    const auto& e = entry(name, sizeof(T));
    std::vector<T> v(e.bytes.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), e.bytes.data(), e.bytes.size());
    return v;
  }
  /// A record of fixed length: a different length means another layout of the record (a
  /// checkpoint written by another sandflow version), named in the error.
  template <class T>
  std::vector<T> get_vector(const std::string& name, std::size_t length) const {
    auto v = get_vector<T>(name);
    if (v.size() != length)
      throw RunError(bad(name, "has " + std::to_string(v.size()) + " values where this sandflow "
                               "expects " + std::to_string(length) +
                               ": it was written by another version of sandflow"));
    return v;
  }
  template <class T>
  void get(const std::string& name, std::vector<T>& v) const { v = get_vector<T>(name); }
  template <class T>
  T get(const std::string& name) const {
    const auto& e = entry(name, sizeof(T));
    if (e.bytes.size() != sizeof(T)) throw RunError(bad(name, "is not a scalar"));
    T t;
    std::memcpy(&t, e.bytes.data(), sizeof(T));
    return t;
  }
  /// What the archive is, for messages: "checkpoint PATH".
  const std::string& source() const { return source_; }
  std::string get_string(const std::string& name) const {
    const auto& e = entry(name, 1);
    return std::string(e.bytes.begin(), e.bytes.end());
  }

 private:
  const ArchiveEntry& entry(const std::string& name, std::size_t elem) const;
  std::string bad(const std::string& name, const std::string& what) const;
  ArchiveEntries entries_;
  std::string source_;
};

}  // namespace sandflow
