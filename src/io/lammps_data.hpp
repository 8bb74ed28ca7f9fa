#pragma once
// Reader for LAMMPS data files of atom_style sphere (as written by `write_data`), so that a bed
// settled by LAMMPS can be run by sandflow on exactly the same grains.
//
// Recognised layout (SI units are assumed; the file does not say):
//   title line
//   N atoms / xlo xhi / ylo yhi / zlo zhi   (other header lines are ignored; a tilt line
//                                            "xy xz yz" is refused: only orthogonal boxes)
//   Atoms [# sphere]          id type diameter density x y z [ix iy iz]
//   Velocities                id vx vy vz wx wy wz          (optional)
// Any other section (Masses, Pair Coeffs, ...) is skipped. Positions are taken as written
// (write_data wraps them into the box); image flags are ignored.
#include <filesystem>

#include "core/types.hpp"
#include "dem/particles.hpp"

namespace sandflow::io {

/// Reads the grains of `path`: radius = diameter / 2, the file's density, Kind::mobile,
/// material 0, velocities and angular velocities from the Velocities section if present
/// (zero otherwise). Grains keep the file's order. Sets the box bounds. Throws InputError
/// naming the file and line for anything malformed or inconsistent.
dem::Particles read_lammps_data(const std::filesystem::path& path, Vec3& box_lo, Vec3& box_hi);

}  // namespace sandflow::io
