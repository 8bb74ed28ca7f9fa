#include "analysis/snapshot_reader.hpp"

#include <fmt/format.h>
#include <regex>
#include <string>
#include <vector>

#include "analysis/hdf5_reader.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

Snapshot read_particle_snapshot(const std::filesystem::path& file) {
  Hdf5Reader f(file, "particle snapshot");
  Snapshot s;
  s.time = f.attribute("time");
  auto id = f.read<std::int64_t>("id", H5T_NATIVE_INT64, 1);
  auto kind = f.read<std::uint8_t>("kind", H5T_NATIVE_UINT8, 1);
  auto radius = f.read<double>("radius", H5T_NATIVE_DOUBLE, 1);
  auto pos = f.read<double>("position", H5T_NATIVE_DOUBLE, 3);
  auto vel = f.read<double>("velocity", H5T_NATIVE_DOUBLE, 3);
  auto omega = f.read<double>("angular_velocity", H5T_NATIVE_DOUBLE, 3);
  const std::size_t n = id.size();
  if (kind.size() != n || radius.size() != n || pos.size() != 3 * n || vel.size() != 3 * n ||
      omega.size() != 3 * n)
    throw InputError(fmt::format("{}: datasets of different lengths", file.string()));
  auto& p = s.particles;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = id[i];
    p.kind[i] = kind[i];
    p.radius[i] = radius[i];
    p.x[i] = pos[3 * i];
    p.y[i] = pos[3 * i + 1];
    p.z[i] = pos[3 * i + 2];
    p.vx[i] = vel[3 * i];
    p.vy[i] = vel[3 * i + 1];
    p.vz[i] = vel[3 * i + 2];
    p.wx[i] = omega[3 * i];
    p.wy[i] = omega[3 * i + 1];
    p.wz[i] = omega[3 * i + 2];
  }
  return s;
}

std::filesystem::path last_particle_snapshot(const std::filesystem::path& dir) {
  const std::regex pattern(R"(particles_(\d+)\.h5)");
  std::filesystem::path best;
  long best_index = -1;
  for (const auto& folder : {dir / "snapshots", dir}) {
    if (!std::filesystem::is_directory(folder)) continue;
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
      std::smatch m;
      const std::string name = e.path().filename().string();
      if (!std::regex_match(name, m, pattern)) continue;
      const long k = std::stol(m[1].str());
      if (k > best_index) {
        best_index = k;
        best = e.path();
      }
    }
    if (best_index >= 0) return best;
  }
  throw InputError(fmt::format("no particle snapshot (snapshots/particles_NNNNNN.h5) in {}",
                               dir.string()));
}

}  // namespace sandflow::analysis
