#include "config/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <toml++/toml.h>

namespace sandflow {

// ---------------------------------------------------------------------------------------------
// Range

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return "any finite number";
}

// ---------------------------------------------------------------------------------------------
// helpers

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

std::string show(const toml::node& n) {
  std::ostringstream ss;
  if (auto s = n.as_string()) ss << '"' << s->get() << '"';
  else if (auto f = n.as_floating_point()) ss << fmt::format("{}", f->get());
  else if (n.is_table()) ss << "{...}";
  else n.visit([&](auto&& v) { ss << v; });
  return ss.str();
}

std::vector<std::string> split_dots(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

toml::table* find_table(toml::table& root, const std::string& path) {
  toml::table* t = &root;
  for (const auto& p : split_dots(path)) {
    t = t->get_as<toml::table>(p);
    if (!t) return nullptr;
  }
  return t;
}

toml::table& make_table(toml::table& root, const std::string& path) {
  toml::table* t = &root;
  for (const auto& p : split_dots(path)) {
    if (!t->get_as<toml::table>(p)) t->insert_or_assign(p, toml::table{});
    t = t->get_as<toml::table>(p);
  }
  return *t;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Config

Config::Config() : input_(std::make_unique<toml::table>()), resolved_(std::make_unique<toml::table>()) {}
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;
Config::~Config() = default;

Config Config::from_file(const std::filesystem::path& file,
                         const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("cannot open config file '{}'", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), file.string(), overrides);
}

Config Config::from_string(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides) {
  Config c;
  c.file_ = name;
  try {
    *c.input_ = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("config error: {}:{}:{}: {}", name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const std::string lhs = o.substr(0, eq);
    const auto dot = lhs.rfind('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == lhs.size())
      throw InputError(fmt::format(
          "bad --set '{}': expected section.key=value (e.g. --set dem.dt=1e-6)", o));
    const std::string sec = lhs.substr(0, dot), key = lhs.substr(dot + 1);
    const std::string value = o.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      parsed = toml::table{{"v", value}};  // a bare word: a string
    }
    make_table(*c.input_, sec).insert_or_assign(key, *parsed.get("v"));
  }
  return c;
}

bool Config::has_section(const std::string& name) const {
  return find_table(*input_, name) != nullptr;
}

Section Config::section(const std::string& name) {
  known_[name];  // a section asked for is known even when it has no keys
  return Section(this, name);
}

void Config::finish() const {
  // Walk the input; everything not asked for is an error.
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        std::vector<std::string> siblings;
        for (const auto& [path, keys] : known_) {
          const auto parts = split_dots(path);
          const std::string parent = path.size() > parts.back().size()
                                         ? path.substr(0, path.size() - parts.back().size() - 1)
                                         : "";
          if (parent == prefix) siblings.push_back(parts.back());
        }
        const auto it = known_.find(prefix);
        std::vector<std::string> keys;
        if (it != known_.end()) keys.assign(it->second.begin(), it->second.end());
        for (const auto& [k, node] : t) {
          const std::string key(k.str());
          const std::string full = prefix.empty() ? key : prefix + "." + key;
          if (node.is_table()) {
            if (known_.count(full)) {
              walk(*node.as_table(), full);
              continue;
            }
            if (prefix.empty()) {
              const auto m = closest_match(key, siblings);
              throw InputError(fmt::format("config error: {}: unknown section [{}]{}", file_, full,
                                           m.empty() ? "" : fmt::format(" (did you mean [{}]?)", m)));
            }
          }
          if (it != known_.end() && it->second.count(key)) continue;
          std::vector<std::string> cands = keys;
          cands.insert(cands.end(), siblings.begin(), siblings.end());
          const auto m = closest_match(key, cands);
          const std::string where = prefix.empty() ? "at top level" : "in [" + prefix + "]";
          std::string allowed;
          for (const auto& c : keys) allowed += (allowed.empty() ? "" : ", ") + c;
          throw InputError(fmt::format(
              "config error: {}: unknown key '{}' {}{}{}", file_, key, where,
              m.empty() ? "" : fmt::format(" (did you mean '{}'?)", m),
              allowed.empty() ? "" : fmt::format("; allowed keys: {}", allowed)));
        }
      };
  walk(*input_, "");
}

namespace {
// One value as TOML text. Floats in the shortest form that reads back to the same double
// (0.3, 1e-06, 57.142857142857146): `restart` reads the resolved config back, so a rounded
// value would make the continued run differ from the uninterrupted one.
std::string toml_text(const toml::node& v) {
  if (auto f = v.as_floating_point()) {
    std::string t = fmt::format("{}", f->get());
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // 200 -> 200.0 (a float)
    return t;
  }
  if (auto a = v.as_array()) {
    std::string t = "[";
    for (std::size_t i = 0; i < a->size(); ++i) t += (i ? ", " : " ") + toml_text(*a->get(i));
    return t + (a->empty() ? "]" : " ]");
  }
  std::ostringstream ss;
  ss << toml::toml_formatter(v);
  return ss.str();
}

std::string toml_key(std::string_view k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  return bare ? std::string(k) : toml_text(toml::value<std::string>(std::string(k)));
}

// A table's values under its [header], then its sub-tables (keys in order, as toml++ keeps them).
void write_table(std::ostream& os, const toml::table& t, const std::string& path) {
  const bool values = std::any_of(t.begin(), t.end(), [](auto&& kv) { return !kv.second.is_table(); });
  if (values && !path.empty()) os << (os.tellp() > 0 ? "\n[" : "[") << path << "]\n";
  for (auto&& [k, v] : t)
    if (!v.is_table()) os << toml_key(k.str()) << " = " << toml_text(v) << '\n';
  for (auto&& [k, v] : t)
    if (auto sub = v.as_table())
      write_table(os, *sub, path.empty() ? toml_key(k.str()) : path + "." + toml_key(k.str()));
}
}  // namespace

std::string Config::resolved_toml() const {
  std::ostringstream ss;
  write_table(ss, *resolved_, "");
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// Section

namespace {
const toml::node* lookup(toml::table& root, const std::string& path, const std::string& key) {
  auto* t = find_table(root, path);
  return t ? t->get(key) : nullptr;
}
}  // namespace

bool Section::has(const std::string& key) const {
  return lookup(*cfg_->input_, path_, key) != nullptr;
}

bool Section::has_sub(const std::string& name) const {
  return cfg_->has_section(path_ + "." + name);
}

Section Section::sub(const std::string& name) { return cfg_->section(path_ + "." + name); }

void Section::fail(const std::string& key, const std::string& message) const {
  const auto* n = lookup(*cfg_->input_, path_, key);
  std::string at;
  if (n && n->source().begin.line > 0) at = fmt::format(":{}", n->source().begin.line);
  throw InputError(fmt::format("config error: {}{}: [{}] {}{}: {}", cfg_->file_, at, path_, key,
                               n ? " = " + show(*n) : "", message));
}

#define SANDFLOW_SECTION_PROLOGUE(key)                                \
  cfg_->known_[path_].insert(key);                                    \
  const toml::node* n = lookup(*cfg_->input_, path_, key);            \
  toml::table& out = make_table(*cfg_->resolved_, path_);

double Section::real(const std::string& key, double def, Range r) {
  SANDFLOW_SECTION_PROLOGUE(key)
  double v = def;
  if (n) {
    if (auto f = n->as_floating_point()) v = f->get();
    else if (auto i = n->as_integer()) v = static_cast<double>(i->get());
    else fail(key, "expected a number, got " + type_name(*n));
  }
  if (!std::isfinite(v) || !r.contains(v)) fail(key, "must be " + r.describe());
  out.insert_or_assign(key, v);
  return v;
}

long Section::integer(const std::string& key, long def, Range r) {
  SANDFLOW_SECTION_PROLOGUE(key)
  long v = def;
  if (n) {
    if (auto i = n->as_integer()) v = static_cast<long>(i->get());
    else fail(key, "expected an integer, got " + type_name(*n));
  }
  if (!r.contains(static_cast<double>(v))) fail(key, "must be an integer " + r.describe());
  out.insert_or_assign(key, static_cast<int64_t>(v));
  return v;
}

bool Section::boolean(const std::string& key, bool def) {
  SANDFLOW_SECTION_PROLOGUE(key)
  bool v = def;
  if (n) {
    if (auto b = n->as_boolean()) v = b->get();
    else fail(key, "expected true or false, got " + type_name(*n));
  }
  out.insert_or_assign(key, v);
  return v;
}

std::string Section::string(const std::string& key, const std::string& def) {
  SANDFLOW_SECTION_PROLOGUE(key)
  std::string v = def;
  if (n) {
    if (auto s = n->as_string()) v = s->get();
    else fail(key, "expected a string, got " + type_name(*n));
  }
  out.insert_or_assign(key, v);
  return v;
}

std::string Section::choice(const std::string& key, const std::string& def,
                            const std::vector<std::string>& allowed) {
  const std::string v = string(key, def);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
    const auto m = closest_match(v, allowed);
    fail(key, "must be one of " + list + (m.empty() ? "" : " (did you mean \"" + m + "\"?)"));
  }
  return v;
}

std::vector<double> Section::reals(const std::string& key, std::vector<double> def, Range r) {
  SANDFLOW_SECTION_PROLOGUE(key)
  std::vector<double> v = std::move(def);
  if (n) {
    const auto* a = n->as_array();
    if (!a) fail(key, "expected an array of numbers, got " + type_name(*n));
    v.clear();
    for (const auto& e : *a) {
      if (auto f = e.as_floating_point()) v.push_back(f->get());
      else if (auto i = e.as_integer()) v.push_back(static_cast<double>(i->get()));
      else fail(key, "expected an array of numbers, found " + type_name(e) + " in it");
    }
  }
  toml::array arr;
  for (double x : v) {
    if (!std::isfinite(x) || !r.contains(x))
      fail(key, fmt::format("every entry must be {} (found {})", r.describe(), x));
    arr.push_back(x);
  }
  out.insert_or_assign(key, arr);
  return v;
}

std::array<double, 3> Section::vec3(const std::string& key, std::array<double, 3> def, Range r) {
  const auto v = reals(key, {def[0], def[1], def[2]}, r);
  if (v.size() != 3) fail(key, fmt::format("expected 3 numbers [x, y, z], got {}", v.size()));
  return {v[0], v[1], v[2]};
}

double Section::require_real(const std::string& key, Range r) {
  if (!has(key)) fail(key, "is required (" + r.describe() + ")");
  return real(key, 0.0, r);
}

long Section::require_integer(const std::string& key, Range r) {
  if (!has(key)) fail(key, "is required (an integer " + r.describe() + ")");
  return integer(key, 0, r);
}

std::array<double, 3> Section::require_vec3(const std::string& key, Range r) {
  if (!has(key)) fail(key, "is required (3 numbers [x, y, z])");
  return vec3(key, {0, 0, 0}, r);
}

#undef SANDFLOW_SECTION_PROLOGUE

}  // namespace sandflow
