#include "io/xdmf.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace sandflow::io::xdmf {

namespace {
std::string dims_text(const std::vector<std::size_t>& dims) {
  std::string s;
  for (std::size_t k = 0; k < dims.size(); ++k) {
    if (k) s += ' ';
    s += std::to_string(dims[k]);
  }
  return s;
}

// XDMF's NumberType and Precision (bytes) of each element type.
const char* number_type(Number t) {
  switch (t) {
    case Number::float64: return R"(NumberType="Float" Precision="8")";
    case Number::int64: return R"(NumberType="Int" Precision="8")";
    case Number::int32: return R"(NumberType="Int" Precision="4")";
    case Number::uint8: return R"(NumberType="UChar" Precision="1")";
  }
  return "";
}

std::string indent(const std::string& text, int spaces) {
  std::istringstream in(text);
  std::string line, out;
  const std::string pad(static_cast<std::size_t>(spaces), ' ');
  while (std::getline(in, line)) out += pad + line + "\n";
  return out;
}

std::string document(const std::string& grids, const std::string& namespaces = "") {
  return "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\"" + namespaces + ">\n  <Domain>\n" +
         grids + "  </Domain>\n</Xdmf>\n";
}

// A snapshot file's time, as written by TemporalSeries::add; false if the file is malformed
// (no complete grid, or no time).
bool parse_snapshot(const std::string& text, SeriesEntry& e) {
  const auto begin = text.find("<Grid ");
  const auto end = text.rfind("</Grid>");
  const auto time = text.find("<Time Value=\"");
  if (begin == std::string::npos || end == std::string::npos || time == std::string::npos ||
      end < time || time < begin)
    return false;
  const char* start = text.c_str() + time + 13;
  char* stop = nullptr;
  e.time = std::strtod(start, &stop);
  return stop != start && *stop == '"';
}

// The index N of "name_N.xmf", or -1 when `file` is not a snapshot of this series.
int snapshot_index(const std::string& file, const std::string& name) {
  const std::string prefix = name + "_", suffix = ".xmf";
  if (file.size() <= prefix.size() + suffix.size() || file.rfind(prefix, 0) != 0 ||
      file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
    return -1;
  const std::string digits =
      file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
    return -1;
  return std::stoi(digits);
}
}  // namespace

std::string numbered_name(const std::string& name, int index, const std::string& ext) {
  return fmt::format("{}_{:06d}{}", name, index, ext);
}

std::string data_item(const std::string& h5_file, const std::string& dataset,
                      const std::vector<std::size_t>& dims, Number type) {
  return fmt::format("<DataItem Dimensions=\"{}\" {} Format=\"HDF\">{}:/{}</DataItem>\n",
                     dims_text(dims), number_type(type), h5_file, dataset);
}

std::string attribute(const std::string& name, const std::string& center, int components,
                      const std::string& h5_file, const std::vector<std::size_t>& dims,
                      Number type) {
  if (components != 1 && components != 3)
    throw RunError(fmt::format("attribute '{}': {} components (1 or 3 allowed)", name,
                               components));
  return fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n", name,
                     components == 1 ? "Scalar" : "Vector", center) +
         indent(data_item(h5_file, name, dims, type), 2) + "</Attribute>\n";
}

void check_name(const std::string& name, const std::string& what) {
  const bool ok =
      !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0])) &&
      std::all_of(name.begin(), name.end(),
                  [](unsigned char c) { return std::isalnum(c) || c == '_'; });
  if (!ok)
    throw RunError(fmt::format("{} name '{}': use letters, digits and '_' (not first)", what,
                               name));
}

TemporalSeries::TemporalSeries(std::filesystem::path dir, std::string name)
    : dir_(std::move(dir)), name_(std::move(name)) {
  check_name(name_, "series");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir_, ec)) return;
  for (const auto& f : std::filesystem::directory_iterator(dir_)) {
    const int index = snapshot_index(f.path().filename().string(), name_);
    if (index < 0) continue;
    SeriesEntry e{index, 0.0};
    if (parse_snapshot(read_file(f.path()), e))
      entries_.push_back(std::move(e));
    else
      log::warn("{} is not a readable snapshot description; left out of {}.xmf",
                f.path().string(), name_);
  }
  std::sort(entries_.begin(), entries_.end(),
            [](const SeriesEntry& a, const SeriesEntry& b) { return a.index < b.index; });
}

void TemporalSeries::add(int index, double time, const std::string& grid_body) {
  if (index < 0) throw RunError(fmt::format("snapshot index {} < 0", index));
  // {} prints the shortest text that reads back as the same double.
  const std::string grid =
      fmt::format("<Grid Name=\"{}\" GridType=\"Uniform\">\n  <Time Value=\"{}\"/>\n",
                  numbered_name(name_, index, ""), time) +
      indent(grid_body, 2) + "</Grid>\n";
  write_file_atomic(dir_ / numbered_name(name_, index, ".xmf"), document(indent(grid, 4)));
  std::erase_if(entries_, [&](const SeriesEntry& s) { return s.index >= index; });
  entries_.push_back({index, time});

  std::string includes;
  for (const auto& s : entries_)
    includes += fmt::format(
        "<xi:include href=\"{}\" xpointer=\"xpointer(//Xdmf/Domain/Grid)\"/>\n",
        numbered_name(name_, s.index, ".xmf"));
  const std::string collection =
      fmt::format("<Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                  name_) +
      indent(includes, 2) + "</Grid>\n";
  write_file_atomic(dir_ / (name_ + ".xmf"),
                    document(indent(collection, 4),
                             " xmlns:xi=\"http://www.w3.org/2001/XInclude\""));
}

}  // namespace sandflow::io::xdmf
