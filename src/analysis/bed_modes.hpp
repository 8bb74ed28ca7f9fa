#pragma once
// The bed's Fourier modes in time, and each mode's growth rate and celerity: the bed's linear
// response, as the stability theory of ripples has it (Charru 2006; Fourriere, Claudin &
// Andreotti 2010): a mode h_k(t) = (2/N) sum_x eta(x, t) e^(-2 pi i k x / L_x) of a periodic
// bed evolves as h_k ~ exp((sigma_k - i kappa_k c_k) t), kappa_k = 2 pi k / L_x, so
//   sigma_k  the slope of ln|h_k| against t (grows when > 0),
//   c_k      minus the slope of the unwrapped phase arg h_k over kappa_k (moves downstream > 0).
// For eta = a cos(kappa x + phi), h_k = a e^(i phi): |h_k| is the amplitude, half the crest-to-
// trough height (docs/analysis.md, "analyze modes").
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "analysis/bed_surface.hpp"
#include "analysis/bedforms.hpp"
#include "core/types.hpp"

namespace sandflow::analysis {

/// h_k, k = 0 .. n/2, of a profile sampled at the x centres of a periodic bed of length L_x
/// (the phase is that of x measured from 0, not from the first centre).
std::vector<cplx> bed_modes(const std::vector<real>& x, const std::vector<real>& eta, real length);

/// A least-squares line y = a + b t, with the standard error of b. The samples of a bed
/// series are correlated: the error is widened by sqrt((1 + rho) / (1 - rho)) for the lag-one
/// autocorrelation rho > 0 of the residuals (the effective number of independent samples).
struct LineFit {
  double intercept = 0, slope = 0, slope_se = 0;
  double at(double t) const { return intercept + slope * t; }
};
LineFit fit_line(const std::vector<double>& t, const std::vector<double>& y);

struct ModeFit {
  int mode = 0;                 // k
  real wavelength = 0;          // L_x / k [m]
  double fit_end = 0;           // the last sample fitted [s after the release]
  real amplitude_start = 0;     // |h_k| of the fit at the window's start and at fit_end [m]
  real amplitude_end = 0;
  real growth_rate = 0;         // sigma_k [1/s]
  real growth_rate_se = 0;
  real celerity = 0;            // c_k [m/s]
  real celerity_se = 0;
};

/// The fit of one mode over samples h at times t (at least three), cut at `floor` [m] as
/// ModeOptions::floor says (0: no floor).
ModeFit fit_mode(int k, real length, std::vector<double> t, std::vector<cplx> h, real floor = 0);

struct ModeOptions {
  std::filesystem::path run_dir;
  std::optional<std::pair<real, real>> window;  // [s] after the release (default: all of it)
  /// The noise floor [d_p]: a mode that starts above it is fitted only up to the sample before
  /// it first falls below (a decayed mode's samples measure the transport's noise, not its
  /// decay); a mode that starts below it, over the whole window. Default: no floor.
  std::optional<real> floor;
  std::optional<real> d_p, u_bulk, h_b;         // default: the run's config
};

struct ModeAnalysis {
  double t_release = 0;           // [s]
  double t0 = 0, t1 = 0;          // the window [s after the release]
  std::size_t rows = 0;           // bed rows in the window
  real d_p = 0, u_bulk = 0, h_b = 0, length = 0;
  std::vector<ModeFit> modes;     // k = 1 .. n/2 - 1
};

/// Reads RUN/bed_surface.csv (and RUN/stages.csv for the release, RUN/config.toml for d_p,
/// [fluid] u_bulk and [coupling] flow_depth), fits every mode over the window and writes
/// RUN/analysis/modes.csv (one row per mode) and RUN/analysis/mode_amplitudes.csv (|h_k| per
/// row of the whole run, t in s after the release, for the figure).
ModeAnalysis analyze_modes(const ModeOptions& o);

}  // namespace sandflow::analysis
