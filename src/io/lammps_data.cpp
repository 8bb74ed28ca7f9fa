#include "io/lammps_data.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"

namespace sandflow::io {

namespace {

struct Line {
  std::size_t number;               // 1-based line number in the file
  std::vector<std::string_view> tok;  // whitespace-separated tokens before any '#'
  std::string_view comment;           // text after '#', trimmed
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const std::size_t j = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
  return out;
}

/// Section keywords ("Atoms", "Velocities", "Pair Coeffs") start with a letter; data lines
/// and header counts start with a number.
bool is_keyword(const Line& l) {
  return !l.tok.empty() && std::isalpha(static_cast<unsigned char>(l.tok[0][0]));
}

class Parser {
 public:
  explicit Parser(const std::filesystem::path& path) : path_(path.string()) {}

  [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
    throw InputError(fmt::format("{}:{}: {}", path_, line, msg));
  }
  [[noreturn]] void fail(const std::string& msg) const {
    throw InputError(fmt::format("{}: {}", path_, msg));
  }

  real to_real(const Line& l, std::size_t k, const char* what) const {
    const auto s = l.tok[k];
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
      fail(l.number, fmt::format("{} '{}' is not a finite number", what, s));
    return v;
  }
  std::int64_t to_int(const Line& l, std::size_t k, const char* what) const {
    const auto s = l.tok[k];
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size())
      fail(l.number, fmt::format("{} '{}' is not an integer", what, s));
    return v;
  }

 private:
  std::string path_;
};

std::string join(const std::vector<std::string_view>& tok) {
  std::string s;
  for (const auto& t : tok) {
    if (!s.empty()) s += ' ';
    s.append(t);
  }
  return s;
}

}  // namespace

dem::Particles read_lammps_data(const std::filesystem::path& path, Vec3& box_lo, Vec3& box_hi) {
  const Parser P(path);
  std::ifstream in(path);
  if (!in) P.fail("cannot open the LAMMPS data file");

  std::vector<std::string> text;
  for (std::string s; std::getline(in, s);) text.push_back(std::move(s));
  if (text.empty()) P.fail("empty file (expected a LAMMPS data file)");
  std::vector<Line> lines;  // every non-blank line after the title
  for (std::size_t n = 1; n < text.size(); ++n) {
    std::string_view s = text[n];
    const auto hash = s.find('#');
    Line l{n + 1, split(s.substr(0, hash)),
           hash == std::string_view::npos ? std::string_view{} : trim(s.substr(hash + 1))};
    if (!l.tok.empty()) lines.push_back(std::move(l));
  }

  // --- header: counts and box, up to the first section keyword ---
  std::optional<std::int64_t> n_atoms;
  std::optional<real> lo[3], hi[3];
  std::size_t k = 0;
  for (; k < lines.size() && !is_keyword(lines[k]); ++k) {
    const Line& l = lines[k];
    const auto& t = l.tok;
    if (t.size() == 2 && t[1] == "atoms") {
      n_atoms = P.to_int(l, 0, "atom count");
      if (*n_atoms < 0) P.fail(l.number, "negative atom count");
    } else if (t.size() == 4 && t[2].size() == 3 && t[3].size() == 3 && t[2].substr(1) == "lo" &&
               t[3].substr(1) == "hi" && t[2][0] == t[3][0] && t[2][0] >= 'x' && t[2][0] <= 'z') {
      const int d = t[2][0] - 'x';
      lo[d] = P.to_real(l, 0, "box bound");
      hi[d] = P.to_real(l, 1, "box bound");
      if (!(*lo[d] < *hi[d]))
        P.fail(l.number, fmt::format("box {0}lo must be below {0}hi", t[2][0]));
    } else if (t.size() == 6 && t[3] == "xy" && t[4] == "xz" && t[5] == "yz") {
      P.fail(l.number, "triclinic boxes (xy xz yz) are not supported");
    }
    // Other header lines (atom types, bonds, ellipsoids, ...) do not concern spheres.
  }
  if (!n_atoms) P.fail("header lacks the 'N atoms' line");
  for (int d = 0; d < 3; ++d)
    if (!lo[d]) P.fail(fmt::format("header lacks the '{0}lo {0}hi' line", char('x' + d)));
  box_lo = {*lo[0], *lo[1], *lo[2]};
  box_hi = {*hi[0], *hi[1], *hi[2]};

  // --- sections ---
  dem::Particles p;
  std::unordered_map<std::int64_t, std::size_t> index_of;  // id -> array index
  std::vector<bool> has_velocity;
  bool seen_atoms = false, seen_velocities = false;
  std::size_t velocities_line = 0;
  while (k < lines.size()) {
    const Line& head = lines[k++];
    const std::string name = join(head.tok);
    const std::size_t first = k;
    while (k < lines.size() && !is_keyword(lines[k])) ++k;  // data lines of this section
    if (name == "Atoms") {
      if (seen_atoms) P.fail(head.number, "second Atoms section");
      seen_atoms = true;
      // LIGGGHTS calls the same column layout "granular".
      if (!head.comment.empty() && head.comment != "sphere" && head.comment != "granular")
        P.fail(head.number, fmt::format("Atoms section is atom_style '{}', expected sphere",
                                        head.comment));
      for (std::size_t i = first; i < k; ++i) {
        const Line& l = lines[i];
        if (l.tok.size() != 7 && l.tok.size() != 10)
          P.fail(l.number, fmt::format("Atoms line has {} columns, expected 7 (id type diameter "
                                       "density x y z) or 10 (with image flags)",
                                       l.tok.size()));
        const std::int64_t id = P.to_int(l, 0, "atom id");
        P.to_int(l, 1, "atom type");
        const real diameter = P.to_real(l, 2, "diameter");
        const real density = P.to_real(l, 3, "density");
        if (diameter <= 0) P.fail(l.number, "diameter must be positive");
        if (density <= 0) P.fail(l.number, "density must be positive");
        const Vec3 pos{P.to_real(l, 4, "x"), P.to_real(l, 5, "y"), P.to_real(l, 6, "z")};
        for (int d = 0; d < 3; ++d)
          if (pos[d] < box_lo[d] || pos[d] > box_hi[d])
            P.fail(l.number, fmt::format("atom {} lies outside the box in {}", id, char('x' + d)));
        for (std::size_t c = 7; c < l.tok.size(); ++c) P.to_int(l, c, "image flag");
        if (!index_of.emplace(id, p.size()).second)
          P.fail(l.number, fmt::format("atom id {} appears twice", id));
        p.add(id, dem::Kind::mobile, 0, 0.5 * diameter, density, pos);
      }
      if (static_cast<std::int64_t>(p.size()) != *n_atoms)
        P.fail(head.number, fmt::format("Atoms section has {} lines, header says {} atoms",
                                        p.size(), *n_atoms));
      has_velocity.assign(p.size(), false);
    } else if (name == "Velocities") {
      if (!seen_atoms) P.fail(head.number, "Velocities section before the Atoms section");
      if (seen_velocities) P.fail(head.number, "second Velocities section");
      seen_velocities = true;
      velocities_line = head.number;
      for (std::size_t i = first; i < k; ++i) {
        const Line& l = lines[i];
        if (l.tok.size() != 7)
          P.fail(l.number, fmt::format("Velocities line has {} columns, expected 7 "
                                       "(id vx vy vz wx wy wz)",
                                       l.tok.size()));
        const std::int64_t id = P.to_int(l, 0, "atom id");
        const auto it = index_of.find(id);
        if (it == index_of.end()) P.fail(l.number, fmt::format("velocity of unknown atom {}", id));
        const std::size_t j = it->second;
        if (has_velocity[j]) P.fail(l.number, fmt::format("second velocity of atom {}", id));
        has_velocity[j] = true;
        p.vx[j] = P.to_real(l, 1, "vx");
        p.vy[j] = P.to_real(l, 2, "vy");
        p.vz[j] = P.to_real(l, 3, "vz");
        p.wx[j] = P.to_real(l, 4, "wx");
        p.wy[j] = P.to_real(l, 5, "wy");
        p.wz[j] = P.to_real(l, 6, "wz");
      }
    }
    // Other sections (Masses, Pair Coeffs, Bonds, ...) carry nothing a sphere bed needs.
  }
  if (!seen_atoms) P.fail("no Atoms section");
  if (seen_velocities)
    for (std::size_t j = 0; j < p.size(); ++j)
      if (!has_velocity[j])
        P.fail(velocities_line, fmt::format("Velocities section lacks atom {}", p.id[j]));
  return p;
}

}  // namespace sandflow::io
