#include "analysis/snapshot_reader.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <regex>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace sandflow::analysis {

namespace {

class File {
 public:
  explicit File(const std::filesystem::path& path) : path_(path.string()) {
    if (!std::filesystem::is_regular_file(path))
      throw InputError(fmt::format("particle snapshot {} does not exist", path_));
    H5E_auto2_t func;
    void* data;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our own messages instead of HDF5's stack
    id_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    H5Eset_auto2(H5E_DEFAULT, func, data);
    if (id_ < 0) throw InputError(fmt::format("{} is not a readable HDF5 file", path_));
  }
  ~File() { H5Fclose(id_); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  template <class T>
  std::vector<T> read(const std::string& name, hid_t type, std::size_t per_grain) const {
    const hid_t ds = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
    if (ds < 0) throw InputError(fmt::format("{}: no dataset \"{}\"", path_, name));
    const hid_t space = H5Dget_space(ds);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    H5Sclose(space);
    std::vector<T> v(n);
    const herr_t rc = n ? H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) : 0;
    H5Dclose(ds);
    if (rc < 0 || n % per_grain != 0)
      throw InputError(fmt::format("{}: dataset \"{}\" cannot be read", path_, name));
    return v;
  }
  double attribute(const std::string& name) const {
    const hid_t a = H5Aopen(id_, name.c_str(), H5P_DEFAULT);
    if (a < 0) throw InputError(fmt::format("{}: no attribute \"{}\"", path_, name));
    double v = 0;
    const herr_t rc = H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
    if (rc < 0) throw InputError(fmt::format("{}: attribute \"{}\" cannot be read", path_, name));
    return v;
  }

 private:
  std::string path_;
  hid_t id_ = -1;
};

}  // namespace

Snapshot read_particle_snapshot(const std::filesystem::path& file) {
  File f(file);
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
