#pragma once
// The summary of `analyze bedforms` (the paper's Table 2, in its scales) as
// RUN/analysis/summary.csv, summary.json and summary.md, from one list of quantities.
#include <filesystem>

#include "analysis/bedform_analysis.hpp"

namespace sandflow::analysis {

void write_summary_tables(const std::filesystem::path& out, const BedformSummary& s);

}  // namespace sandflow::analysis
