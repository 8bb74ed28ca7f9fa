#include "io/time_series.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace sandflow::io {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

void check_column(const std::string& name) {
  if (name.empty() || name == "time" || name.find_first_of(",\"\n\r") != std::string::npos)
    throw RunError(fmt::format("time series column '{}': must be non-empty, not 'time', and "
                               "free of commas, quotes and line breaks",
                               name));
}
}  // namespace

TimeSeries::~TimeSeries() {
  if (file_) std::fclose(file_);
}

void TimeSeries::open_append() {
  file_ = std::fopen(path_.c_str(), "ab");
  if (!file_)
    throw RunError(fmt::format("cannot open {}: {}", path_.string(), std::strerror(errno)));
}

void TimeSeries::create(const std::filesystem::path& path) {
  close();
  path_ = path;
  columns_.clear();
  header_written_ = false;
  write_file_atomic(path_, "");
  open_append();
}

void TimeSeries::open(const std::filesystem::path& path, double resume_after_time) {
  close();
  path_ = path;
  columns_.clear();
  header_written_ = false;
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) {
    create(path_);
    return;
  }
  const std::string text = read_file(path_);
  std::string kept;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line: the run died while writing it
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (!header_written_) {
      const auto names = split(line);
      if (names.empty() || names[0] != "time")
        throw RunError(fmt::format("{} is not a sandflow time series (header '{}')",
                                   path_.string(), line));
      columns_.assign(names.begin() + 1, names.end());
      header_written_ = true;
      kept += line + "\n";
      continue;
    }
    char* end = nullptr;
    const double t = std::strtod(line.c_str(), &end);
    // Not a row we wrote (no number, or junk after it): stop keeping rows.
    if (end == line.c_str() || (*end != ',' && *end != '\0')) break;
    // Rows are in time order, so the first one past the checkpoint ends the kept part.
    if (t > resume_after_time) break;
    kept += line + "\n";
  }
  write_file_atomic(path_, kept);
  open_append();
}

void TimeSeries::append(double time, const Row& columns) {
  if (!file_) throw RunError("time series: append before create() or open()");
  if (!header_written_ && columns_.empty()) {
    for (const auto& [name, value] : columns) {
      check_column(name);
      columns_.push_back(name);
    }
    for (std::size_t a = 0; a < columns_.size(); ++a)
      for (std::size_t b = a + 1; b < columns_.size(); ++b)
        if (columns_[a] == columns_[b])
          throw RunError(fmt::format("time series column '{}' given twice", columns_[a]));
  }
  bool same = columns.size() == columns_.size();
  for (std::size_t k = 0; same && k < columns.size(); ++k) same = columns[k].first == columns_[k];
  if (!same) {
    std::string got;
    for (const auto& c : columns) got += (got.empty() ? "" : ",") + c.first;
    std::string want;
    for (const auto& c : columns_) want += (want.empty() ? "" : ",") + c;
    throw RunError(fmt::format("{}: columns changed from [{}] to [{}]", path_.string(), want,
                               got));
  }
  std::string out;
  if (!header_written_) {
    out = "time";
    for (const auto& c : columns_) out += "," + c;
    out += "\n";
    header_written_ = true;
  }
  out += fmt::format("{}", time);
  for (const auto& c : columns) out += fmt::format(",{}", c.second);
  out += "\n";
  if (std::fwrite(out.data(), 1, out.size(), file_) != out.size() || std::fflush(file_) != 0)
    throw RunError(fmt::format("cannot append to {}: {}", path_.string(), std::strerror(errno)));
}

void TimeSeries::close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace sandflow::io
