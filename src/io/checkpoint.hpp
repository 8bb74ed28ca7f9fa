#pragma once
// Checkpoints: a flat binary archive of named arrays and scalars, written atomically. Each
// module saves exactly the state it needs to continue bit for bit (contact history included).
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace sandflow::io {

class CheckpointWriter {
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
  /// Writes the archive to `path` atomically.
  void write(const std::filesystem::path& path) const;

 private:
  void put_bytes(const std::string& name, std::size_t elem, const void* data, std::size_t n);
  struct Entry {
    std::uint64_t elem_size;
    std::vector<char> bytes;
  };
  std::map<std::string, Entry> entries_;
};

class CheckpointReader {
 public:
  explicit CheckpointReader(const std::filesystem::path& path);
  bool has(const std::string& name) const { return entries_.count(name) > 0; }
  template <class T>
  std::vector<T> get_vector(const std::string& name) const {
    const auto& e = entry(name, sizeof(T));
    std::vector<T> v(e.bytes.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), e.bytes.data(), e.bytes.size());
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
  std::string get_string(const std::string& name) const {
    const auto& e = entry(name, 1);
    return std::string(e.bytes.begin(), e.bytes.end());
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Entry {
    std::uint64_t elem_size;
    std::vector<char> bytes;
  };
  const Entry& entry(const std::string& name, std::size_t elem) const;
  std::string bad(const std::string& name, const std::string& what) const;
  std::filesystem::path path_;
  std::map<std::string, Entry> entries_;
};

}  // namespace sandflow::io
