#include "analysis/bed_surface.hpp"

#include <fmt/format.h>

#include <cmath>

#include "analysis/column.hpp"
#include "analysis/csv_table.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

std::vector<real> bed_surface(const field::Field& eps_s, const grid::Grid& g, real level,
                              const Comm& comm) {
  std::vector<real> yc(static_cast<std::size_t>(g.ny));
  for (int j = 0; j < g.ny; ++j) yc[static_cast<std::size_t>(j)] = g.yc(j);
  std::vector<real> eta(static_cast<std::size_t>(g.nx), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      eta[static_cast<std::size_t>(i)] +=
          iso_height(&eps_s(i, 0, k), eps_s.sy(), yc.data(), g.ny, level, g.yf(0));
  if (g.nz < g.nz_global) comm.sum(eta);
  for (auto& e : eta) e /= g.nz_global;
  return eta;
}

std::string bed_column_name(real x) { return fmt::format("x={}", x); }

BedSurfaceRecorder::BedSurfaceRecorder(const grid::Grid& g, const Comm& comm, real level)
    : grid_(&g), comm_(&comm), level_(level) {
  for (int i = 0; i < g.nx; ++i) names_.push_back(bed_column_name(g.xc(i)));
}

void BedSurfaceRecorder::create(const std::filesystem::path& run_dir) {
  series_.create(run_dir / "bed_surface.csv");
}

void BedSurfaceRecorder::open(const std::filesystem::path& run_dir, double resume_after_time) {
  series_.open(run_dir / "bed_surface.csv", resume_after_time);
}

void BedSurfaceRecorder::record(double time, const field::Field& eps_s) {
  const auto eta = bed_surface(eps_s, *grid_, level_, *comm_);
  if (!comm_->is_root()) return;
  io::TimeSeries::Row row;
  row.reserve(eta.size());
  for (std::size_t i = 0; i < eta.size(); ++i) row.emplace_back(names_[i], eta[i]);
  series_.append(time, row);
}

real BedSurfaceSeries::length() const {
  const std::size_t n = x.size();
  return n < 2 ? 0 : static_cast<real>(n) * (x[n - 1] - x[0]) / static_cast<real>(n - 1);
}

BedSurfaceSeries read_bed_surface(const std::filesystem::path& file) {
  const auto t = read_csv(file);
  if (t.names.size() < 3 || t.names[0] != "time")
    throw InputError(
        fmt::format("{}: expected columns time,x=...,x=... (at least two x)", file.string()));
  BedSurfaceSeries s;
  for (std::size_t c = 1; c < t.names.size(); ++c) {
    const std::string& n = t.names[c];
    char* end = nullptr;
    const double x = n.rfind("x=", 0) == 0 ? std::strtod(n.c_str() + 2, &end) : NAN;
    if (!end || *end != '\0' || !std::isfinite(x) || (!s.x.empty() && x <= s.x.back()))
      throw InputError(
          fmt::format("{}: column \"{}\" is not an ascending x=<metres> name", file.string(), n));
    s.x.push_back(x);
  }
  if (t.rows.size() < 2)
    throw InputError(
        fmt::format("{}: {} rows, at least two times are needed", file.string(), t.rows.size()));
  for (const auto& r : t.rows) {
    if (!s.time.empty() && r[0] <= s.time.back())
      throw InputError(fmt::format("{}: times not increasing at t = {}", file.string(), r[0]));
    s.time.push_back(r[0]);
    s.eta.emplace_back(r.begin() + 1, r.end());
  }
  return s;
}

}  // namespace sandflow::analysis
