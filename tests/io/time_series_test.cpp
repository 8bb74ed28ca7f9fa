// The diagnostics CSV: header from the first row, exact values, fixed columns, and truncation
// at restart so that no row appears twice.
#include "io/time_series.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io_test_support.hpp"

using namespace sandflow;
using namespace sandflow::io::test;

namespace {
std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::istringstream in(slurp(p));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

double first_value(const std::string& line) { return std::strtod(line.c_str(), nullptr); }

io::TimeSeries::Row row(double t) { return {{"kinetic_energy", t * t / 3.0}, {"contacts", 7}}; }
}  // namespace

TEST(TimeSeries, HeaderAndExactValues) {
  ScratchDir dir;
  const auto file = dir.path() / "diagnostics.csv";
  io::TimeSeries ts;
  ts.create(file);
  for (int k = 0; k < 4; ++k) ts.append(0.1 * k, row(0.1 * k));
  // Rows are flushed as they are appended: the file is complete before close().
  const auto lines = lines_of(file);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "time,kinetic_energy,contacts");
  for (int k = 0; k < 4; ++k) {
    const std::string& l = lines[static_cast<std::size_t>(k) + 1];
    EXPECT_EQ(first_value(l), 0.1 * k);  // shortest round-trip text: exact
    const auto comma = l.find(',');
    EXPECT_EQ(std::strtod(l.c_str() + comma + 1, nullptr), (0.1 * k) * (0.1 * k) / 3.0);
    EXPECT_EQ(l.substr(l.rfind(',') + 1), "7");
  }
}

TEST(TimeSeries, ColumnSetIsFixedAfterFirstRow) {
  ScratchDir dir;
  io::TimeSeries ts;
  ts.create(dir.path() / "d.csv");
  ts.append(0, row(0));
  EXPECT_THROW(ts.append(1, {{"kinetic_energy", 1}}), RunError);
  EXPECT_THROW(ts.append(1, {{"contacts", 7}, {"kinetic_energy", 1}}), RunError);
  io::TimeSeries bad;
  bad.create(dir.path() / "e.csv");
  EXPECT_THROW(bad.append(0, {{"a,b", 1}}), RunError);
  EXPECT_THROW(bad.append(0, {{"a", 1}, {"a", 2}}), RunError);
}

TEST(TimeSeries, RestartDropsRowsAfterCheckpoint) {
  ScratchDir dir;
  const auto file = dir.path() / "diagnostics.csv";
  {
    io::TimeSeries ts;
    ts.create(file);
    for (int k = 0; k < 6; ++k) ts.append(0.1 * k, row(0.1 * k));
  }
  // The run stopped after t = 0.5; its newest checkpoint is at t = 0.2 (= 0.1 * 2 exactly).
  io::TimeSeries ts;
  ts.open(file, 0.1 * 2);
  EXPECT_EQ(ts.columns(), (std::vector<std::string>{"kinetic_energy", "contacts"}));
  EXPECT_EQ(lines_of(file).size(), 4u);  // header + t = 0, 0.1, 0.2
  for (int k = 3; k < 5; ++k) ts.append(0.1 * k, row(0.1 * k));
  const auto lines = lines_of(file);
  ASSERT_EQ(lines.size(), 6u);
  for (std::size_t k = 1; k < lines.size(); ++k)
    EXPECT_EQ(first_value(lines[k]), 0.1 * static_cast<double>(k - 1)) << lines[k];
  // The restarted run must keep the same columns.
  EXPECT_THROW(ts.append(0.5, {{"other", 1}}), RunError);
}

TEST(TimeSeries, RestartDropsTornLastLine) {
  ScratchDir dir;
  const auto file = dir.path() / "diagnostics.csv";
  std::ofstream(file) << "time,a\n0,1\n0.5,2\n1,3";  // the run died writing the last row
  io::TimeSeries ts;
  ts.open(file, 10.0);
  ts.append(1, {{"a", 4}});
  EXPECT_EQ(slurp(file), "time,a\n0,1\n0.5,2\n1,4\n");
}

TEST(TimeSeries, RestartWithoutFileStartsFresh) {
  ScratchDir dir;
  const auto file = dir.path() / "diagnostics.csv";
  io::TimeSeries ts;
  ts.open(file, 1.0);
  ts.append(1.5, {{"a", 2}});
  EXPECT_EQ(slurp(file), "time,a\n1.5,2\n");
}

TEST(TimeSeries, RestartOfTimeOnlySeries) {
  ScratchDir dir;
  const auto file = dir.path() / "t.csv";
  {
    io::TimeSeries ts;
    ts.create(file);
    for (int k = 0; k < 3; ++k) ts.append(k, {});
  }
  io::TimeSeries ts;
  ts.open(file, 1.0);
  EXPECT_EQ(slurp(file), "time\n0\n1\n");
}
