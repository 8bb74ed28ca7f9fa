#pragma once
// From the moving-frame averages, per X column and averaged over X (paper section 6):
//   iso-surface heights of eps_s (0.5, 0.1 = bed surface, eps_s,cr, 0.01), searched from the
//   top of the column down and interpolated between bin centres;
//   entrainment q_e and deposition q_d: the volume fluxes eps_s u_p,y of grains moving up and
//   down, interpolated onto the iso-surface of each level (q_d reported as a positive rate);
//   total load q_t = integral of eps_s u_p over the depth, bed load q_b below the eps_s,cr
//   iso-surface and suspended load q_s = q_t - q_b above it (van Rijn's split, eqs. 11-13);
//   bed-load layer thickness y(eps_cr) - y(0.5), suspended layer y(0.01) - y(eps_cr);
//   the mean grain velocity of the moving layer (above the 0.5 iso-surface).
#include <vector>

#include "analysis/moving_frame.hpp"
#include "core/types.hpp"

namespace sandflow::analysis {

struct LoadProfiles {
  real eps_cr = 0;
  std::vector<real> levels;                            // the entrainment levels
  std::vector<real> X, y_bed, y_cr, y_half, y_dilute;  // per column [m]
  std::vector<real> q_t, q_b, q_s;                     // [m^2/s]
  std::vector<real> delta_b, delta_s;                  // [m]
  std::vector<real> u_layer;                           // [m/s]
  std::vector<std::vector<real>> q_e, q_d;             // [level][column] [m/s]
};

struct LoadSummary {
  real q_t = 0, q_b = 0, q_s = 0, alpha_s = 0, delta_b = 0, delta_s = 0;
  std::vector<real> q_e, q_d;  // per level, averaged over X
};

/// `levels`: the iso-surfaces for entrainment and deposition (the paper: 0.05 ... 0.5).
LoadProfiles load_profiles(const FrameFields& f, real eps_cr, const std::vector<real>& levels);
LoadSummary summarise(const LoadProfiles& p);

}  // namespace sandflow::analysis
