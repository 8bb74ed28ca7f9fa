#pragma once
// Strict TOML configuration. Every module reads its own section through a Section, which
// records each key it asks for; Config::finish() then rejects whatever nobody asked for, with a
// "did you mean". Every error names the file, the key, the value and what is allowed, and is an
// InputError (exit code 2). The resolved values, defaults included, are kept for the run log
// and the run directory's resolved config.
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace sandflow {

/// An allowed interval for a number; open or closed at either end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;  // "> 0", "in [0, 1]", ...
};
inline Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
inline Range between(double lo, double hi) { return {lo, hi}; }
inline Range at_least(double lo) { return {lo}; }
inline Range any_value() { return {}; }

class Config;

class Section {
 public:
  /// Optional keys: the default is used (and recorded) when the key is absent.
  double real(const std::string& key, double def, Range r = any_value());
  long integer(const std::string& key, long def, Range r = any_value());
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def);
  /// One of `allowed`.
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed);
  std::array<double, 3> vec3(const std::string& key, std::array<double, 3> def,
                             Range r = any_value());
  std::vector<double> reals(const std::string& key, std::vector<double> def,
                            Range r = any_value());

  /// Required keys: absent is an error naming the key.
  double require_real(const std::string& key, Range r = any_value());
  long require_integer(const std::string& key, Range r = any_value());
  std::array<double, 3> require_vec3(const std::string& key, Range r = any_value());

  bool has(const std::string& key) const;
  /// A nested table, e.g. [bed.fixed] is section("bed").sub("fixed").
  Section sub(const std::string& name);
  bool has_sub(const std::string& name) const;
  /// For checks across keys: throws InputError naming this section's key.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  const std::string& path() const { return path_; }

 private:
  friend class Config;
  Section(Config* cfg, std::string path) : cfg_(cfg), path_(std::move(path)) {}
  Config* cfg_;
  std::string path_;  // dotted, e.g. "bed.fixed"
};

class Config {
 public:
  /// Parses `file`, then applies `overrides` of the form "section.key=value" (value in TOML
  /// syntax; a bare word is taken as a string).
  static Config from_file(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides = {});
  static Config from_string(const std::string& text, const std::string& name = "<string>",
                            const std::vector<std::string>& overrides = {});
  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;
  ~Config();

  Section section(const std::string& name);
  bool has_section(const std::string& name) const;
  /// Rejects every key and section that no module asked for (with "did you mean").
  void finish() const;
  /// The resolved configuration (every value read, defaults included) as TOML text.
  std::string resolved_toml() const;
  const std::string& file() const { return file_; }

 private:
  friend class Section;
  Config();
  std::string file_;
  std::unique_ptr<toml::table> input_;
  std::unique_ptr<toml::table> resolved_;
  std::map<std::string, std::set<std::string>> known_;  // section path -> keys asked for
};

/// The closest candidate by edit distance, or "" when none is close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace sandflow
