#include "analysis/fluid_snapshot_reader.hpp"

#include "analysis/hdf5_reader.hpp"

namespace sandflow::analysis {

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

}  // namespace sandflow::analysis
