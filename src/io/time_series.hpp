#pragma once
// The diagnostics time series: a CSV file, one row per output time, appended and flushed row
// by row (rewriting the whole file each time would cost O(rows) per row on long runs).
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace sandflow::io {

/// CSV columns "time,<names...>". The header is written with the first row; the column set
/// (names and order) is then fixed: a row with other columns is a RunError. Values are printed
/// in the shortest form that reads back as the same double.
class TimeSeries {
 public:
  using Row = std::vector<std::pair<std::string, double>>;

  TimeSeries() = default;
  ~TimeSeries();
  TimeSeries(const TimeSeries&) = delete;
  TimeSeries& operator=(const TimeSeries&) = delete;

  /// A new run: starts `path` empty (replacing any previous file).
  void create(const std::filesystem::path& path);
  /// A restarted run: keeps the header and the rows with time <= `resume_after_time` (the
  /// checkpoint's time), drops later rows and a torn last line, then appends after them. Rows
  /// written between that checkpoint and the stop are rewritten by the restarted run, so no row
  /// appears twice. A missing file is started empty.
  void open(const std::filesystem::path& path, double resume_after_time);
  /// Appends one row at `time` [s] and flushes it to the operating system.
  void append(double time, const Row& columns);
  void close();
  bool is_open() const { return file_ != nullptr; }
  /// The column names after "time" (empty until the header is known).
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void open_append();
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> columns_;
  bool header_written_ = false;
};

}  // namespace sandflow::io
