#include "io/field_snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/hdf5_reader.hpp"

namespace sandflow::io {

namespace {
const char* face_names[3] = {"x_faces", "y_faces", "z_faces"};

void check_grid(const RectilinearGrid& g) {
  const std::vector<double>* faces[3] = {&g.xfaces, &g.yfaces, &g.zfaces};
  for (int d = 0; d < 3; ++d) {
    const auto& f = *faces[d];
    if (f.size() < 2)
      throw RunError(fmt::format("field snapshot: {} needs at least 2 entries", face_names[d]));
    if (std::adjacent_find(f.begin(), f.end(), [](double a, double b) { return !(a < b); }) !=
        f.end())
      throw RunError(fmt::format("field snapshot: {} must increase strictly", face_names[d]));
  }
}

void check_fields(const std::vector<FieldOutput>& fields) {
  std::set<std::string> seen(std::begin(face_names), std::end(face_names));
  for (const auto& f : fields) {
    xdmf::check_name(f.name, "field");
    if (!seen.insert(f.name).second)
      throw RunError(fmt::format("field snapshot: dataset name '{}' used twice", f.name));
    if (f.components != 1 && f.components != 3)
      throw RunError(fmt::format("field '{}': {} components (1 or 3 allowed)", f.name,
                                 f.components));
    if (f.data == nullptr) throw RunError(fmt::format("field '{}': no data", f.name));
  }
}
}  // namespace

FieldSnapshotWriter::FieldSnapshotWriter(const std::filesystem::path& dir,
                                         const std::string& name)
    : series_(dir, name) {}

void FieldSnapshotWriter::write(int index, double time, const RectilinearGrid& grid,
                                const std::vector<FieldOutput>& fields) {
  check_grid(grid);
  check_fields(fields);
  const std::size_t nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  const std::string h5 = xdmf::numbered_name(series_.name(), index, ".h5");
  std::filesystem::create_directories(series_.dir());

  auto shape = [&](const FieldOutput& f) {
    std::vector<std::size_t> d{nz, ny, nx};
    if (f.components == 3) d.push_back(3);
    return d;
  };
  AtomicPath file(series_.dir() / h5);
  {
    Hdf5Writer w(file.tmp());
    w.attribute("time", time);
    w.write("x_faces", grid.xfaces.data(), {nx + 1}, "m");
    w.write("y_faces", grid.yfaces.data(), {ny + 1}, "m");
    w.write("z_faces", grid.zfaces.data(), {nz + 1}, "m");
    for (const auto& f : fields) w.write(f.name, f.data, shape(f), f.units);
    w.close();
  }
  file.commit();

  using xdmf::Number;
  // XDMF lists dimensions slowest first (z, y, x); the mesh counts points, i.e. faces.
  std::string body = fmt::format(
      "<Topology TopologyType=\"3DRectMesh\" Dimensions=\"{} {} {}\"/>\n"
      "<Geometry GeometryType=\"VXVYVZ\">\n",
      nz + 1, ny + 1, nx + 1);
  body += "  " + xdmf::data_item(h5, "x_faces", {nx + 1}, Number::float64);
  body += "  " + xdmf::data_item(h5, "y_faces", {ny + 1}, Number::float64);
  body += "  " + xdmf::data_item(h5, "z_faces", {nz + 1}, Number::float64);
  body += "</Geometry>\n";
  for (const auto& f : fields)
    body += xdmf::attribute(f.name, "Cell", f.components, h5, shape(f), Number::float64);
  series_.add(index, time, body);
}

void write_field_snapshot(const std::filesystem::path& dir, const std::string& name, int index,
                          double time, const std::vector<double>& xfaces,
                          const std::vector<double>& yfaces, const std::vector<double>& zfaces,
                          std::size_t nx, std::size_t ny, std::size_t nz,
                          const std::vector<FieldOutput>& fields) {
  if (xfaces.size() != nx + 1 || yfaces.size() != ny + 1 || zfaces.size() != nz + 1)
    throw RunError(fmt::format(
        "field snapshot {}: {}/{}/{} faces for {}x{}x{} cells (need n+1 in each direction)",
        name, xfaces.size(), yfaces.size(), zfaces.size(), nx, ny, nz));
  FieldSnapshotWriter(dir, name).write(index, time, RectilinearGrid{xfaces, yfaces, zfaces},
                                       fields);
}

FluidSnapshot read_fluid_snapshot(const std::filesystem::path& file) {
  Hdf5Reader f(file, "fluid snapshot");
  FluidSnapshot s;
  s.time = f.attribute("time");
  const auto xf = f.read<double>("x_faces", H5T_NATIVE_DOUBLE, 1);
  const auto yf = f.read<double>("y_faces", H5T_NATIVE_DOUBLE, 1);
  const auto zf = f.read<double>("z_faces", H5T_NATIVE_DOUBLE, 1);
  s.velocity = f.read<double>("velocity", H5T_NATIVE_DOUBLE, 3);
  if (xf.size() < 2 || yf.size() < 2 || zf.size() < 2 ||
      s.velocity.size() != 3 * (xf.size() - 1) * (yf.size() - 1) * (zf.size() - 1))
    throw InputError(fmt::format("{}: \"velocity\" does not match the face arrays", file.string()));
  for (std::size_t i = 0; i + 1 < xf.size(); ++i) s.xc.push_back(0.5 * (xf[i] + xf[i + 1]));
  for (std::size_t j = 0; j + 1 < yf.size(); ++j) s.yc.push_back(0.5 * (yf[j] + yf[j + 1]));
  s.nz = static_cast<int>(zf.size() - 1);
  return s;
}

}  // namespace sandflow::io
