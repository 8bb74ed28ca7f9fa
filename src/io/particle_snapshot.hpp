#pragma once
// Grain snapshots for ParaView and h5py: dir/particles_NNNNNN.h5 (one dataset per quantity),
// its XDMF description dir/particles_NNNNNN.xmf, and the time series dir/particles.xmf; and
// reading them back (the analyses, a run that starts from a settled bed).
#include <filesystem>

#include "dem/particles.hpp"
#include "io/xdmf.hpp"

namespace sandflow::io {

/// Writes particle snapshots into one folder and keeps its temporal collection up to date.
/// Hold one for the whole run; constructed on a folder that already has snapshots (restart),
/// it lists them again, and rewriting snapshot k drops k and later ones from the list.
class ParticleSnapshotWriter {
 public:
  explicit ParticleSnapshotWriter(const std::filesystem::path& dir);
  /// Writes snapshot `index` at `time` [s]: datasets id, kind, radius, position, velocity,
  /// angular_velocity, force and connectivity, the root attribute "time" (docs/output.md).
  void write(int index, double time, const dem::Particles& p);
  const xdmf::TemporalSeries& series() const { return series_; }

 private:
  xdmf::TemporalSeries series_;
};

/// One-off form: rebuilds the series from the files in `dir`, then writes snapshot `index`.
void write_particle_snapshot(const std::filesystem::path& dir, int index, double time,
                             const dem::Particles& p);

/// A particle snapshot read back (datasets id, kind, radius, position, velocity,
/// angular_velocity; root attribute time).
struct Snapshot {
  dem::Particles particles;  // mass and inertia left zero: the file holds no density
  double time = 0;
};

/// Throws InputError naming the file and dataset when it cannot be read.
Snapshot read_particle_snapshot(const std::filesystem::path& file);

/// The highest-numbered RUN_DIR/snapshots/particles_NNNNNN.h5 (or, when `dir` holds the
/// snapshots itself, dir/particles_NNNNNN.h5); InputError when there is none.
std::filesystem::path last_particle_snapshot(const std::filesystem::path& dir);

}  // namespace sandflow::io
