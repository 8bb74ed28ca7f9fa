#pragma once
// Bedform height, wavelength and migration velocity from the space-time diagram eta(x, t) of a
// periodic bed (docs/analysis.md):
//   U_d  the least-squares slope of the bed's displacement against time, each row's
//        displacement the lag that maximises its periodic cross-correlation with the window's
//        first row (evaluated as a Fourier series, so the lag is not limited to whole cells);
//   L_d  L_x / m for the mode m of largest time-averaged power (a periodic domain holds whole
//        wavelengths only);
//   H_d  crest minus trough of the moving-frame averaged profile (X = x - U_d (t - t_0)),
//        averaged over its m windows of one wavelength.
#include <complex>
#include <cstddef>
#include <vector>

#include "analysis/bed_surface.hpp"
#include "core/types.hpp"

namespace sandflow::analysis {

using cplx = std::complex<real>;

/// Coefficients A_m = (1/n) sum_i a_i exp(-2 pi i m i / n), m = 0..n/2 (a direct transform:
/// profiles hold ~100 points and the analyses call it once per row).
std::vector<cplx> fourier_modes(const std::vector<real>& a);

/// The displacement s within [centre - half_width, centre + half_width] for which b(x) is
/// closest to a(x - s) (the maximum of their periodic cross-correlation), for profiles sampled
/// at n equally spaced points of a period `length`.
real periodic_lag(const std::vector<real>& a, const std::vector<real>& b, real length, real centre,
                  real half_width);

/// a(x + s) for a profile sampled at n equally spaced points of a period `length` (a shift of
/// its Fourier series: exact for a band-limited profile).
std::vector<real> periodic_shift(const std::vector<real>& a, real s, real length);

struct BedformGeometry {
  real migration_velocity = 0;     // U_d [m/s]
  real wavelength = 0;             // L_d [m]
  real height = 0;                 // H_d [m]
  int waves = 0;                   // m = L_x / L_d
  double t0 = 0;                   // time origin of the moving frame [s]
  std::vector<double> time;        // the rows used [s]
  std::vector<real> displacement;  // cumulative measured displacement per row [m]
  std::vector<real> mean_profile;  // moving-frame average eta(X) at the x centres [m]
  std::vector<std::vector<real>> frame_profiles;  // each row in the moving frame [m]
  std::vector<real> power;                        // time-averaged power of modes 0..n/2 [m^2]
};

/// Rows [first, last) of `s` (at least two). The displacement between successive rows must
/// stay below half a wavelength (the output interval must resolve the migration), and the
/// bedforms must keep their shape over the window (they are compared with its first row).
BedformGeometry bedform_geometry(const BedSurfaceSeries& s, std::size_t first, std::size_t last);

}  // namespace sandflow::analysis
