#pragma once
// Fluid -> grain-centre interpolation: trilinear on the staggered grid, each field from its own
// sample points (field/layout.hpp):
//   cell    (xc(i), yc(j),   zc(k))      face_x (xf(i+1), yc(j),   zc(k))
//   face_y  (xc(i), yf(j+1), zc(k))      face_z (xc(i),   yc(j),   zf(k+1))
// x and z wrap periodically (indices taken modulo nx, nz: x and z ghosts are not read), except
// on a slab of a decomposed run (fields of a distributed decomposition), where z is not wrapped:
// a point reads the slab's planes and its ghost planes, which hold the neighbouring slabs'
// values (filled: fluid::fill_periodic_xz), and a z-face sample below the bottom ghost plane comes
// from the neighbour (Decomposition::plane_below). A point must then lie within half a cell of
// the slab (RunError otherwise), as the grains a rank owns do; it gets the whole domain's value
// bit for bit (the same samples, the same weights). In y a
// point between a wall and the first centre uses the ghost value at the mirrored centre yc(-1)
// or yc(ny): with the mirrored ghosts of fluid/boundary.hpp that puts the wall value on the wall
// (zero tangential velocity at no-slip). y-face fields have their end values on the walls: the
// bottom one in slot j = -1, which fill_velocity_halo sets. In all-periodic boxes the y ghosts
// are the periodic images. A point outside [0, ly] is extrapolated from the wall-adjacent
// interval. Trilinear is exact for fields linear in x, y, z, on the stretched y grid too.
//
// Before interpolating, the pressure gradient is built on the faces and the vorticity at the
// cell centres (pressure_gradient, vorticity), so that each grain reads them like any field.
#include <vector>

#include "coupling/fluid_forces.hpp"
#include "dem/particles.hpp"
#include "field/field.hpp"
#include "grid/grid.hpp"

namespace sandflow::coupling {

/// f at the point (x, y, z), from f's sample points (f.loc()); f's y ghosts filled. Builds the
/// y-face table per call: for many points use interpolate_to_points. On a slab, not for a
/// z-face field below the slab's lowest face (RunError: it needs the neighbour's plane).
real interpolate(const grid::Grid& g, const field::Field& f, real x, real y, real z);

/// out[n] = f at (x[n], y[n], z[n]) for every point (out resized); OpenMP over points.
/// Collective on a slab.
void interpolate_to_points(const grid::Grid& g, const field::Field& f, const std::vector<real>& x,
                           const std::vector<real>& y, const std::vector<real>& z,
                           std::vector<real>& out);

/// The fluid fields the grains need (face velocities, fluid fraction at centres, the gradient on
/// faces and the vorticity at centres, y ghosts filled), interpolated to the centre of every grain
/// of p (a decomposed run: the grains the rank owns; at resized). All ten fields of the whole
/// domain, or all of one slab (collective then).
struct FluidFields {
  const field::Field &u, &v, &w, &eps_f, &gpx, &gpy, &gpz, &ox, &oy, &oz;
};
void interpolate_to_grains(const grid::Grid& g, const FluidFields& f, const dem::Particles& p,
                           FluidAtGrains& at);

/// grad p on the faces: gpx on x faces, gpy on y faces, gpz on z faces, plus a uniform `mean`
/// (the imposed driving gradient, which is not part of the periodic p). p's ghosts must be
/// filled (fill_scalar_halo: zero normal gradient at walls, so gpy = mean.y on the walls; the x
/// and z ghosts for the last faces); gpx and gpz are also computed on the ghost rows j = -1, ny (mirroring p's ghosts) so that
/// interpolation near walls has them. On a slab the outputs' z ghost planes are exchanged
/// (collective), for grains near the slab's ends.
void pressure_gradient(const grid::Grid& g, const field::Field& p, Vec3 mean, field::Field& gpx,
                       field::Field& gpy, field::Field& gpz);

/// Vorticity curl(U) at cell centres: each component's central differences on the cell edges
/// (where the MAC grid has them, stretched y metrics dyci), averaged over the cell's four edges
/// of that direction. Velocity ghosts must be filled (fill_velocity_halo). The y ghost rows are
/// set so that interpolation puts the wall vorticity on the wall: x and z components
/// 2 w_wall - w(first centre), w_wall the mean of the wall edges; the y component from the
/// velocity ghosts (zero on a no-slip wall). Velocity x and z ghosts are read (the edges beyond
/// the first and last planes); on a slab they are the neighbours' planes, and the outputs' z
/// ghost planes are exchanged (collective).
void vorticity(const grid::Grid& g, const field::Field& u, const field::Field& v,
               const field::Field& w, field::Field& ox, field::Field& oy, field::Field& oz);

}  // namespace sandflow::coupling
