#pragma once
// The channel case's configuration: [grid], [fluid], [initial], [statistics], read and checked
// through the strict config reader before anything is allocated (docs/fluid.md lists every key).
#include <string>

#include "config/config.hpp"
#include "core/box.hpp"
#include "fluid/flow_solver.hpp"
#include "grid/grid.hpp"

namespace sandflow::cases {

// The channel case drives the fluid engine; its types are used here by their short names.
using fluid::FlowParams;
using fluid::FlowSolver;
using fluid::Forcing;
using fluid::SgsModel;
using fluid::Wall;
using fluid::Walls;

struct GridSpec {
  int nx = 0, ny = 0, nz = 0;
  real lx = 0, ly = 0, lz = 0;
  grid::Stretch law = grid::Stretch::tanh_bottom;
  real beta = 2;
  bool periodic_y = false;
  grid::Grid make() const { return grid::Grid(nx, ny, nz, lx, ly, lz, law, beta, periodic_y); }
};

enum class InitialProfile { turbulent, laminar };

struct InitialSpec {
  long seed = 1;
  real amplitude = 0.1;  // rms of the perturbation relative to the velocity scale
  real velocity = 0;     // velocity scale of the profile [m/s] (the bulk velocity)
  InitialProfile profile = InitialProfile::turbulent;
};

struct StatisticsSpec {
  real start = 0;     // [s]
  long interval = 10;  // steps between samples
};

struct ChannelSpec {
  GridSpec grid;
  FlowParams flow;
  real rho = 1000;
  InitialSpec initial;
  StatisticsSpec statistics;
};

/// Reads and validates the four sections; every error is an InputError naming the key. With a
/// `domain` (coupled cases) the grid's lengths are the box's, and [grid] must not give them.
ChannelSpec read_channel_spec(Config& cfg, const Box* domain = nullptr);

}  // namespace sandflow::cases
