#pragma once
// Reading back the HDF5 files sandflow writes (particle and field snapshots): whole datasets
// and root attributes, every failure an InputError naming the file and the dataset.
#include <fmt/format.h>
#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace sandflow::io {

class Hdf5Reader {
 public:
  Hdf5Reader(const std::filesystem::path& path, const char* what) : path_(path.string()) {
    if (!std::filesystem::is_regular_file(path))
      throw InputError(fmt::format("{} {} does not exist", what, path_));
    H5E_auto2_t func;
    void* data;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our own messages instead of HDF5's stack
    id_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    H5Eset_auto2(H5E_DEFAULT, func, data);
    if (id_ < 0) throw InputError(fmt::format("{} is not a readable HDF5 file", path_));
  }
  ~Hdf5Reader() { H5Fclose(id_); }
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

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

}  // namespace sandflow::io
