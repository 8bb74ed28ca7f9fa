#pragma once
// The DEM settings of a run: [dem], [material] (material 0) and [domain], read and checked
// once into plain structs (docs/dem.md lists every key), as the fluid's FlowParams are.
#include "config/config.hpp"
#include "core/types.hpp"
#include "dem/domain.hpp"
#include "dem/material.hpp"

namespace sandflow::dem {

struct DemParams {
  real dt = 1e-6;             // grain time step dt_p [s]
  real skin = 0.1;  // neighbour-list skin, relative to the largest grain diameter (docs/dem.md)
  long sort_interval = 1000;  // steps between re-sorts by cell (at a list rebuild); 0 = never
  Vec3 gravity{0, -9.81, 0};  // [m/s^2]
  bool allow_large_dt = false;  // let dt exceed t_c / 50
  ContactModel contact_model = ContactModel::clamped;  // the contact law
  real impact_speed = 1.0;  // [m/s] the impact the time-step check resolves (Hertz-Mindlin)
};

struct DemSetup {
  DemParams params;
  Material material;
  Domain domain;
};

/// Reads [dem], [material] and [domain]; every error names the key.
DemSetup read_dem_setup(Config& cfg);

}  // namespace sandflow::dem
