#pragma once
// The fluid's state at the cell centres, flat in the layout of io::FieldOutput (x fastest, then
// y, then z; a vector's components side by side), for the fluid snapshots of the channel and the
// coupled cases.
#include <vector>

#include "field/field.hpp"
#include "fluid/flow_solver.hpp"

namespace sandflow::cases {

struct CellCentredFluid {
  std::vector<real> velocity;  // 3 per cell: the means of the two faces of each direction [m/s]
  std::vector<real> pressure;  // rho p [Pa]
  std::vector<real> nu_t, k;   // [m^2/s], [m^2/s^2]
};

CellCentredFluid cell_centred(const fluid::FlowSolver& s, real rho);

/// A cell-centred field's interior, flat.
std::vector<real> flat(const field::Field& f);

}  // namespace sandflow::cases
