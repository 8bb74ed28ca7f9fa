#pragma once
// The dynamic Vreman model: Vreman's eddy viscosity (fluid/vreman.hpp) with its coefficient
// taken from the resolved flow by the Germano identity (Germano et al. 1991, Phys. Fluids A 3,
// 1760) in Lilly's least squares (Lilly 1992, Phys. Fluids A 4, 633), as Park et al. (2006,
// Phys. Fluids 18, 125109) did for Vreman's model, averaged over each x-z plane as Germano et al.
// did for the channel:
//   nu_t = c(y) Phi,  Phi = sqrt(B / alpha:alpha) with the grid widths (dx, dy, dz),
//   L_ij = F(U_i U_j) - F(U_i) F(U_j),
//   M_ij = 2 (F(Phi S^d_ij) - Phi^ S^^d_ij),   Phi^ from F(alpha) with widths (2 dx, dy, 2 dz),
//   c = <L_ij M_ij> / <M_ij M_ij>, clipped at zero (no backscatter),
// S^d the deviatoric strain (the interstitial velocity of the volume-filtered equations is not
// solenoidal where eps_f varies), U the velocity at cell centres. F is the test filter
// (1/4, 1/2, 1/4) in x and in z, width ratio 2, and none in y: the channel's homogeneous
// directions, as Germano et al. (the stretched y and its walls need no filter rule). F commutes
// with the centre differences, so F(alpha) is the gradient of the filtered velocity. <> sums
// a row's cells weighted by eps_f (a fluid-volume average: rows inside a grain bed count their
// pores). A laminar parallel flow has L = 0 and Phi = 0 (pure shear), so c = 0 and nu_t = 0;
// a free-slip top or a grain bed needs nothing special (no wall distance, as Vreman's model).
// Why this model (docs/fluid.md): Vreman's model keeps the energy-conserving scheme's drag
// within a few per cent on coarse channel grids, but its best constant moves with the grid's
// wall units (0.025 at Re_tau 180, dx+ 35; higher at 392, dx+ 28); the dynamic coefficient
// follows the resolved flow instead, and its plane average keeps it smooth without clipping
// in time.
#include <array>
#include <vector>

#include "field/field.hpp"
#include "fluid/sgs.hpp"
#include "grid/grid.hpp"

namespace sandflow::fluid {

/// The per-cell inputs of the dynamic procedure: centre velocities, centre gradients
/// a[3 m + n] = d u_n / d x_m and Phi (Vreman's nu_t with c = 1).
struct DynamicInputs {
  field::Field uc, vc, wc, phi;
  std::array<field::Field, 9> a;
  explicit DynamicInputs(const field::Field& like);
  /// Fields held: what the model adds to a run's memory.
  static constexpr int fields = 13;
};

/// Cell fields a subgrid model adds to a run's memory: the dynamic model's inputs.
inline int sgs_model_fields(SgsModel m) {
  return m == SgsModel::dynamic_vreman ? DynamicInputs::fields : 0;
}

/// Fills the inputs' interior cells from the staggered velocity (ghosts filled), then their
/// periodic x and z ghosts (from the neighbouring slabs on several ranks).
void dynamic_inputs(const grid::Grid& g, const field::Field& u, const field::Field& v,
                    const field::Field& w, DynamicInputs& in);

/// Row sums over this rank's cells of eps_f L_ij M_ij and eps_f M_ij M_ij (off-diagonal pairs
/// counted twice), from inputs whose x and z ghosts are filled. Each row is summed by one
/// thread in a fixed order: the same bits for any thread count.
void dynamic_row_sums(const grid::Grid& g, const DynamicInputs& in, const field::Field& eps,
                      std::vector<real>& lm, std::vector<real>& mm);

/// c of each row from the summed LM and MM: LM / MM, zero where MM = 0 or LM < 0.
void dynamic_coefficient(const std::vector<real>& lm, const std::vector<real>& mm,
                         std::vector<real>& c);

}  // namespace sandflow::fluid
