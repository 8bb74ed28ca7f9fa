#include "analysis/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const auto comma = line.find(',', pos);
    out.push_back(line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}
}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw InputError(fmt::format("{}: no column \"{}\"", file.string(), name));
  return static_cast<std::size_t>(it - names.begin());
}

bool CsvTable::has(const std::string& name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<double> CsvTable::values(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

CsvTable read_csv(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file))
    throw InputError(fmt::format("{} does not exist", file.string()));
  const std::string text = read_file(file);
  CsvTable t;
  t.file = file;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      t.names = split(line);
      continue;
    }
    const auto cells = split(line);
    if (cells.size() != t.names.size())
      throw InputError(fmt::format("{} line {}: {} values for {} columns", file.string(), line_no,
                                   cells.size(), t.names.size()));
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const char* s = cells[c].c_str();
      char* end = nullptr;
      errno = 0;
      row[c] = std::strtod(s, &end);
      if (cells[c].empty() || *end != '\0' || errno == ERANGE)
        throw InputError(fmt::format("{} line {}: column \"{}\" is not a number: \"{}\"",
                                     file.string(), line_no, t.names[c], cells[c]));
    }
    t.rows.push_back(std::move(row));
  }
  if (t.names.empty() || t.names.front().empty())
    throw InputError(fmt::format("{} is empty (no header line)", file.string()));
  return t;
}

void write_csv(const std::filesystem::path& file, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& rows) {
  std::string out;
  for (std::size_t c = 0; c < names.size(); ++c) out += (c ? "," : "") + names[c];
  out += "\n";
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) out += fmt::format("{}{}", c ? "," : "", r[c]);
    out += "\n";
  }
  write_file_atomic(file, out);
}

}  // namespace sandflow::analysis
