#pragma once
// Reads back a particle snapshot (the HDF5 file io::ParticleSnapshotWriter writes: datasets id,
// kind, radius, position, velocity, angular_velocity; root attribute time), for the analyses
// and for starting a run from a settled bed.
#include <filesystem>

#include "dem/particles.hpp"

namespace sandflow::analysis {

struct Snapshot {
  dem::Particles particles;  // mass and inertia left zero: the file holds no density
  double time = 0;
};

/// Throws InputError naming the file and dataset when it cannot be read.
Snapshot read_particle_snapshot(const std::filesystem::path& file);

/// The highest-numbered RUN_DIR/snapshots/particles_NNNNNN.h5 (or, when `dir` holds the
/// snapshots itself, dir/particles_NNNNNN.h5); InputError when there is none.
std::filesystem::path last_particle_snapshot(const std::filesystem::path& dir);

}  // namespace sandflow::analysis
