#include "io/particle_snapshot.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"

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

  struct Vector {
    const char* name;
    const char* units;
    std::vector<double> data;
  };
  const Vector vectors[] = {
      {"position", "m", interleave(p.x, p.y, p.z)},
      {"velocity", "m/s", interleave(p.vx, p.vy, p.vz)},
      {"angular_velocity", "rad/s", interleave(p.wx, p.wy, p.wz)},
      {"force", "N", interleave(p.fx, p.fy, p.fz)},
  };

  AtomicPath file(series_.dir() / h5);
  {
    Hdf5Writer w(file.tmp());
    w.attribute("time", time);
    w.write("id", p.id.data(), {n});
    w.write("kind", p.kind.data(), {n});
    w.write("radius", p.radius.data(), {n}, "m");
    for (const auto& v : vectors) w.write(v.name, v.data.data(), {n, 3}, v.units);
    w.write("connectivity", connectivity.data(), {n});
    w.close();
  }
  file.commit();

  using xdmf::Number;
  std::string body = "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" +
                     std::to_string(n) + "\" NodesPerElement=\"1\">\n  " +
                     xdmf::data_item(h5, "connectivity", {n}, Number::int32) +
                     "</Topology>\n<Geometry GeometryType=\"XYZ\">\n  " +
                     xdmf::data_item(h5, "position", {n, 3}, Number::float64) + "</Geometry>\n";
  body += xdmf::attribute("id", "Node", 1, h5, {n}, Number::int64);
  body += xdmf::attribute("kind", "Node", 1, h5, {n}, Number::uint8);
  body += xdmf::attribute("radius", "Node", 1, h5, {n}, Number::float64);
  for (const auto& v : vectors)
    body += xdmf::attribute(v.name, "Node", 3, h5, {n, 3}, Number::float64);
  series_.add(index, time, body);
}

void write_particle_snapshot(const std::filesystem::path& dir, int index, double time,
                             const dem::Particles& p) {
  ParticleSnapshotWriter(dir).write(index, time, p);
}

}  // namespace sandflow::io
