#include "io/hdf5_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <type_traits>

#include "core/error.hpp"

namespace sandflow::io {

static_assert(std::is_same_v<hid_t, std::int64_t>, "HDF5 >= 1.10 uses 64-bit handles");

namespace {
// HDF5 prints its own error stack on every failure; we report failures as exceptions instead.
void silence_hdf5_errors() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// The system's reason for a failed call (HDF5 keeps the errno of its failed write), "" when
// there is none; errno is cleared before each call whose failure is reported.
std::string reason() {
  return errno != 0 ? std::string(": ") + std::strerror(errno) : std::string();
}

// Closes an HDF5 handle when it goes out of scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, value.size());
  H5Tset_strpad(type.id, H5T_STR_NULLTERM);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, type.id, value.data()) < 0)
    throw RunError(fmt::format("cannot write attribute '{}'", name));
}
}  // namespace

Hdf5Writer::Hdf5Writer(const std::filesystem::path& path) : path_(path.string()) {
  silence_hdf5_errors();
  errno = 0;
  file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw RunError(fmt::format("cannot create HDF5 file {}{}", path_, reason()));
}

Hdf5Writer::~Hdf5Writer() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5Writer::write_raw(const std::string& name, std::int64_t type, const void* data,
                           const std::vector<std::size_t>& dims, const std::string& units) {
  std::vector<hsize_t> d(dims.begin(), dims.end());
  errno = 0;
  Handle space(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr), H5Sclose);
  Handle set(H5Dcreate2(file_, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose);
  if (space.id < 0 || set.id < 0 || H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw RunError(fmt::format("cannot write dataset '{}' to {}{}", name, path_, reason()));
  if (!units.empty()) write_string_attribute(set.id, "units", units);
}

void Hdf5Writer::write(const std::string& name, const double* data,
                       const std::vector<std::size_t>& dims, const std::string& units) {
  write_raw(name, H5T_NATIVE_DOUBLE, data, dims, units);
}
void Hdf5Writer::write(const std::string& name, const std::int64_t* data,
                       const std::vector<std::size_t>& dims, const std::string& units) {
  write_raw(name, H5T_NATIVE_INT64, data, dims, units);
}
void Hdf5Writer::write(const std::string& name, const std::int32_t* data,
                       const std::vector<std::size_t>& dims, const std::string& units) {
  write_raw(name, H5T_NATIVE_INT32, data, dims, units);
}
void Hdf5Writer::write(const std::string& name, const std::uint8_t* data,
                       const std::vector<std::size_t>& dims, const std::string& units) {
  write_raw(name, H5T_NATIVE_UINT8, data, dims, units);
}

void Hdf5Writer::attribute(const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value) < 0)
    throw RunError(fmt::format("cannot write attribute '{}' to {}", name, path_));
}

void Hdf5Writer::close() {
  const hid_t f = file_;
  file_ = -1;
  errno = 0;
  if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0 || H5Fclose(f) < 0)
    throw RunError(fmt::format("cannot close HDF5 file {}{}", path_, reason()));
}

}  // namespace sandflow::io
