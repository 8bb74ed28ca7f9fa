#pragma once
// `sandflow analyze bedforms RUN_DIR`: from a run directory's bed_surface.csv, diagnostics.csv,
// config.toml and particle snapshots (or, without snapshots, the averages the run accumulated
// in RUN/analysis/accumulated/), the paper's Table 2 and the data of its figures, written into
// RUN/analysis/ only (docs/analysis.md lists every file).
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/trajectories.hpp"
#include "analysis/transport.hpp"
#include "core/types.hpp"

namespace sandflow::analysis {

/// The folder under RUN/analysis/ where a run's in-place accumulators write (never touched by
/// the batch analysis, which reads it when the run kept no snapshots).
inline constexpr const char* accumulated_folder = "accumulated";

struct BedformOptions {
  std::filesystem::path run_dir;
  std::optional<std::pair<real, real>> window;       // t* range of the analysis
  std::optional<std::pair<real, real>> skin_window;  // t* range of the frozen-bed stage
  // Physical inputs: from config.toml unless given here.
  std::optional<real> d_p, rho_s, rho_f, nu, u_bulk, h_b, width, top;
  std::optional<real> w_s;          // default: Dallavalle settling velocity
  std::optional<real> u_star_skin;  // default: from the skin window of diagnostics.csv
  // Bed roughness k_s [d_p], the floor of van Rijn's reference level: Nikuradse's grain
  // roughness 2.5 d, with which the depth-averaged log law gives Table 2's u*' over the frozen
  // bed to 1-8 % (docs/coupling.md). 0 restores eq. 11 as printed (a = H_d / 2).
  real roughness = 2.5;
  real dy_bin = 0.5;                // y bin of the moving-frame averages [d_p]
  real jump_bin = 10;               // jump-length histogram bin [d_p]
  int jump_bins = 60;
  std::vector<real> levels{0.05, 0.1, 0.2, 0.3, 0.4, 0.5};
  TrajectoryRule trajectories;
};

/// The summary table (the paper's Table 2), SI units unless named *_star or *_d.
struct BedformSummary {
  Sediment sediment;
  real u_bulk = 0, h_b = 0, w_s = 0;
  real initial_bed = 0;  // mean eta of the first bed-surface row [m]
  real t_star_lo = 0, t_star_hi = 0, skin_t_star_lo = 0, skin_t_star_hi = 0;
  ShearDecomposition shear;
  real re_p = 0, d_star = 0, theta = 0, theta_cr = 0, ws_over_u = 0, stage = 0, eps_cr = 0;
  real reference_level = 0;  // van Rijn's a of eps_cr [m]
  real wavelength = 0, height = 0, migration = 0;
  int waves = 0;
  real q_t = 0, q_b = 0, q_s = 0, alpha_s = 0, q_bf = 0, delta_b = 0, delta_s = 0;
  std::vector<real> levels, q_e, q_d;
  real e_van_rijn = 0, e_smith_mclean = 0, e_garcia_parker = 0;
  long jumps = 0;
  real mean_jump = 0;
  std::string grain_source;  // "snapshots" or "accumulated"
  long grain_samples = 0;
};

/// Runs the analysis and writes RUN/analysis/; InputError naming the file for anything missing
/// or malformed. Figures are left to scripts/plot_bedforms.py.
BedformSummary analyze_bedforms(const BedformOptions& o);

/// Bedform transport rate, eq. 10: (1 - phi) U_d H_d / 2 with porosity phi.
real bedform_transport(real migration, real height, real porosity = 0.5);

}  // namespace sandflow::analysis
