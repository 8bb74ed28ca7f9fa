#pragma once
// A numeric CSV table with a header line (the run's diagnostics.csv, bed_surface.csv, the
// accumulators' files), read with an InputError naming the file and line for anything else.
#include <filesystem>
#include <string>
#include <vector>

namespace sandflow::analysis {

struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  /// The index of column `name`; InputError naming the file when it is absent.
  std::size_t column(const std::string& name) const;
  bool has(const std::string& name) const;
  std::vector<double> values(const std::string& name) const;
};

/// A torn last line (no newline: a run that died while writing) is dropped, as
/// io::TimeSeries::open does.
CsvTable read_csv(const std::filesystem::path& file);

/// Writes `names` and `rows` atomically, each value in its shortest exact form.
void write_csv(const std::filesystem::path& file, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& rows);

}  // namespace sandflow::analysis
