#pragma once
// The coupled LES-DEM case's configuration: [coupling] on top of the DEM's sections ([dem],
// [material], [domain], [bed.*]) and the fluid's ([grid] without lengths, [fluid], [initial],
// [statistics]), read and checked before anything is allocated (docs/coupling.md lists the keys).
#include "cases/channel_config.hpp"
#include "cases/flow_development.hpp"
#include "config/config.hpp"
#include "coupling/fluid_forces.hpp"
#include "dem/params.hpp"

namespace sandflow::cases {

struct CouplingParams {
  coupling::FluidForceSwitches forces;  // drag law and the force terms (model A: see coupled_step)
  real bandwidth_h = 0, bandwidth_v = 0;  // averaging kernel bandwidths b [m]
  int smoothing_steps = 4;                // backward-Euler steps in y of the averaging diffusion
  real eps_s_max = 0.74;                  // cap of the solid fraction the fluid sees
  bool implicit_drag = true;              // drag implicit in the fluid momentum
  long substeps = 1;                      // DEM steps per fluid step, dt_f / dt_p
  real flow_depth = 0;                    // H_b: the depth U_b refers to [m]
  real u_bulk = 0;                        // U_b [m/s]: discharge per unit width U_b H_b
  real frozen_duration = 0;               // the frozen-bed flow stage [s] (0: none): its limit
  bool frozen_until_developed = true;     // end it once the flow has developed (criterion)
  DevelopmentCriterion development;       // the criterion (flow_development.hpp)
};

struct CoupledSpec {
  dem::DemSetup dem;
  ChannelSpec fluid;
  CouplingParams coupling;
  real mobile_diameter = 0;  // [bed.mobile] d_max, for the defaults in grain diameters
};

/// Reads [coupling] and the fluid sections for the domain of `dem` (lo must be the origin:
/// the fluid grid starts there); `d_p` is the mobile grain diameter. Every error names its key.
CoupledSpec read_coupled_spec(Config& cfg, const dem::DemSetup& dem, real d_p);

}  // namespace sandflow::cases
