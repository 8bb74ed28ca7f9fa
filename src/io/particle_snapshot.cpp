#include "io/particle_snapshot.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <regex>
#include <string>
#include <type_traits>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/hdf5_reader.hpp"

namespace sandflow::io {

namespace {
// Three component arrays interleaved into N x 3 rows, the layout of XDMF's XYZ and Vector.
std::vector<double> interleave(const std::vector<real>& a, const std::vector<real>& b,
                               const std::vector<real>& c) {
  std::vector<double> v(3 * a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    v[3 * i] = a[i];
    v[3 * i + 1] = b[i];
    v[3 * i + 2] = c[i];
  }
  return v;
}
}  // namespace

ParticleSnapshotWriter::ParticleSnapshotWriter(const std::filesystem::path& dir)
    : series_(dir, "particles") {}

void ParticleSnapshotWriter::write(int index, double time, const dem::Particles& p) {
  const std::size_t n = p.size();
  const std::string h5 = xdmf::numbered_name(series_.name(), index, ".h5");
  std::filesystem::create_directories(series_.dir());

  // Vertex cells 0..N-1. Without an explicit connectivity the Xdmf3 reader makes the points
  // but no cells (checked with ParaView 5.11), and cell-based filters then see nothing.
  if (n > static_cast<std::size_t>(INT32_MAX))
    throw RunError(fmt::format("particle snapshot: {} grains exceed the int32 connectivity", n));
  std::vector<std::int32_t> connectivity(n);
  for (std::size_t i = 0; i < n; ++i) connectivity[i] = static_cast<std::int32_t>(i);

  // The component table says what a snapshot holds: vectors interleaved N x 3 (the layout of
  // XDMF's XYZ and Vector), scalars as they are.
  using xdmf::Number;
  struct Item {
    std::string name;
    int width;
    Number number;
  };
  std::vector<Item> items;
  AtomicPath file(series_.dir() / h5);
  {
    Hdf5Writer w(file.tmp());
    w.attribute("time", time);
    dem::Particles::for_each_component(p, [&](const dem::Component& c, const char* const*,
                                              const auto&... a) {
      if (!c.snapshot) return;
      if constexpr (sizeof...(a) == 3) {
        const auto v = interleave(a...);
        w.write(c.name, v.data(), {n, 3}, c.units);
        items.push_back({c.name, 3, Number::float64});
      } else {
        const auto& arr = (a, ...);
        using T = typename std::decay_t<decltype(arr)>::value_type;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::int64_t> ||
                      std::is_same_v<T, std::uint8_t>) {
          w.write(c.name, arr.data(), {n}, c.units);
          items.push_back({c.name, 1,
                           std::is_same_v<T, double>         ? Number::float64
                           : std::is_same_v<T, std::int64_t> ? Number::int64
                                                             : Number::uint8});
        } else {
          throw RunError(fmt::format("particle snapshot: no HDF5 type for component '{}'", c.name));
        }
      }
    });
    w.write("connectivity", connectivity.data(), {n});
    w.close();
  }
  file.commit();

  std::string body = "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" +
                     std::to_string(n) + "\" NodesPerElement=\"1\">\n  " +
                     xdmf::data_item(h5, "connectivity", {n}, Number::int32) +
                     "</Topology>\n<Geometry GeometryType=\"XYZ\">\n  " +
                     xdmf::data_item(h5, "position", {n, 3}, Number::float64) + "</Geometry>\n";
  for (const auto& it : items) {
    const std::vector<std::size_t> dims =
        it.width == 3 ? std::vector<std::size_t>{n, 3} : std::vector<std::size_t>{n};
    body += xdmf::attribute(it.name, "Node", it.width, h5, dims, it.number);
  }
  series_.add(index, time, body);
}

void write_particle_snapshot(const std::filesystem::path& dir, int index, double time,
                             const dem::Particles& p) {
  ParticleSnapshotWriter(dir).write(index, time, p);
}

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

}  // namespace sandflow::io
