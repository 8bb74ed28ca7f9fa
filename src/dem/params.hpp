#pragma once
// The DEM settings of a run: [dem], [material] (material 0) and [domain], read and checked
// once into plain structs (docs/dem.md lists every key), as the fluid's FlowParams are.
#include "config/config.hpp"
#include "core/types.hpp"
#include "dem/domain.hpp"
#include "dem/material.hpp"

namespace sandflow::dem {

/// Sleeping grains (docs/dem.md, "Sleeping grains"): a mobile grain that has been at rest for
/// `steps` DEM steps is frozen (v = w = 0, its position held) and a group of the list whose
/// grains and partners all sleep or are fixed skips the contact law; the grain wakes when the
/// net force on it exceeds `wake_force` or a grain touching it moves faster than `speed`.
/// Thresholds in the grain's own scales.
struct SleepParams {
  bool on = false;
  real speed = 0.01;      // at rest: |v| and r |w| below speed sqrt(|g| d) of the grain
  real force = 0.05;      // and the net force below force m |g|
  real wake_force = 0.1;  // asleep: woken by a net force above wake_force m |g|
  long steps = 200;       // DEM steps at rest before it sleeps
};

struct DemParams {
  real dt = 1e-6;             // grain time step dt_p [s]
  real skin = 0.1;  // neighbour-list skin, relative to the largest grain diameter (docs/dem.md)
  long sort_interval = 1000;  // steps between re-sorts by cell (at a list rebuild); 0 = never
  Vec3 gravity{0, -9.81, 0};  // [m/s^2]
  bool allow_large_dt = false;  // let dt exceed t_c / 50
  ContactModel contact_model = ContactModel::clamped;  // the contact law
  real impact_speed = 1.0;  // [m/s] the impact the time-step check resolves (Hertz-Mindlin)
  SleepParams sleep;
};

struct DemSetup {
  DemParams params;
  Material material;
  Domain domain;
};

/// Reads [dem], [material] and [domain]; every error names the key.
DemSetup read_dem_setup(Config& cfg);

}  // namespace sandflow::dem
