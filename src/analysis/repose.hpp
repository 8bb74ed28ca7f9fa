#pragma once
// The angle of repose of a heap, as the paper measures it (appendix, after Zhao 2014): the
// steepest slope of the laterally averaged surface profile once every grain has stopped.
#include <limits>
#include <vector>

#include "core/types.hpp"
#include "dem/particles.hpp"

namespace sandflow::analysis {

struct ReposeParams {
  real bin_width = 2.0;      // streamwise bin width, in grain diameters
  real lateral_width = 2.0;  // lateral (z) strip width, in grain diameters
  real window = 20.0;        // length of the sliding line fit, in grain diameters
  /// Surface height where a strip holds no mobile grain [m]; NaN: the top of the fixed grains
  /// (the bed the heap rests on), or the lowest mobile grain's bottom when there are none.
  real floor = std::numeric_limits<real>::quiet_NaN();
};

struct SurfaceProfile {
  std::vector<real> x;  // bin centres [m]
  std::vector<real> h;  // laterally averaged surface height [m]
};

struct ReposeResult {
  SurfaceProfile profile;
  real rising_deg = 0;   // steepest slope where the surface rises with x (left flank)
  real falling_deg = 0;  // steepest slope where it falls with x (right flank)
  real steepest_deg = 0;
  real rising_x = 0, falling_x = 0;  // centres of the windows that gave them [m]
  real rising_slope = 0, rising_intercept = 0;    // h = a x + b of those fits
  real falling_slope = 0, falling_intercept = 0;
  real diameter = 0;  // mean mobile grain diameter used for the units above [m]
};

/// Surface height per x bin: in each (x bin, z strip) cell the highest mobile grain top (centre
/// + radius), `floor` where the cell is empty; averaged over the z strips. Bins span
/// [x_lo, x_hi]; strips span [z_lo, z_hi].
SurfaceProfile surface_profile(const dem::Particles& p, real x_lo, real x_hi, real z_lo,
                               real z_hi, real bin, real strip, real floor);

/// Least-squares lines over every window of consecutive bins `window` long; the steepest
/// rising and falling ones, in degrees. Extents from the grains themselves.
ReposeResult repose_angle(const dem::Particles& p, const ReposeParams& prm);

}  // namespace sandflow::analysis
