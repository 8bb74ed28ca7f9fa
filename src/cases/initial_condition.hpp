#pragma once
// Initial channel flow: a mean streamwise profile of bulk velocity U plus a random,
// divergence-free perturbation that trips turbulence. The perturbation is cell noise from a
// seeded generator (the same seed gives the same field on every machine: std::mt19937_64 and
// our own mapping to [-1, 1)), smoothed by box filters so that it lives on scales of a few
// cells, shaped to vanish at no-slip walls, scaled to rms amplitude * U and finally projected
// onto divergence-free fields.
#include "cases/channel_config.hpp"
#include "fluid/flow_solver.hpp"

namespace sandflow::cases {

/// Mean profile at height y: laminar (parabola, half-parabola with a free-slip top, uniform in
/// a periodic box) or turbulent (1/7 power law in the distance to the nearest no-slip wall).
/// Both have bulk velocity U.
real mean_profile(InitialProfile prof, const Walls& walls, real ly, real y, real U);

/// Sets u, v, w, p (zero) and k (1e-4 U^2, so that the k equation can start) at t = 0.
void set_initial_condition(FlowSolver& s, const InitialSpec& spec);

}  // namespace sandflow::cases
