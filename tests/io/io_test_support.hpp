#pragma once
// Shared by the output tests: a fresh scratch folder per test, reading HDF5 datasets back with
// the plain C API, and checking that every DataItem of an XDMF file names a dataset that exists
// with the dimensions the XDMF file claims.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace sandflow::io::test {

/// An empty folder named after the running test, removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("sandflow_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The dimensions of `dataset` in `file` (empty if it does not exist).
inline std::vector<hsize_t> dataset_dims(const std::filesystem::path& file,
                                         const std::string& dataset) {
  std::vector<hsize_t> dims;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return dims;
  if (H5Lexists(f, dataset.c_str(), H5P_DEFAULT) > 0) {
    const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
    const hid_t s = H5Dget_space(d);
    dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    H5Sclose(s);
    H5Dclose(d);
  }
  H5Fclose(f);
  return dims;
}

/// Reads a whole dataset converted to T (HDF5 converts from the stored type).
template <class T>
std::vector<T> read_dataset(const std::filesystem::path& file, const std::string& dataset,
                            hid_t memtype) {
  std::size_t n = 1;
  for (auto d : dataset_dims(file, dataset)) n *= d;
  std::vector<T> v(n);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  EXPECT_GE(H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << dataset;
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

/// The class of the stored type and its size in bytes.
inline std::pair<H5T_class_t, std::size_t> stored_type(const std::filesystem::path& file,
                                                       const std::string& dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t t = H5Dget_type(d);
  std::pair<H5T_class_t, std::size_t> r{H5Tget_class(t), H5Tget_size(t)};
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
  return r;
}

inline double read_time_attribute(const std::filesystem::path& file) {
  double t = -1;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t a = H5Aopen(f, "time", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &t);
  H5Aclose(a);
  H5Fclose(f);
  return t;
}

/// Checks every HDF DataItem of `xmf`: the file beside it exists, holds the dataset, and the
/// dataset's dimensions are the DataItem's Dimensions. Returns how many items were checked.
inline int check_xdmf_references(const std::filesystem::path& xmf) {
  const std::string text = slurp(xmf);
  const std::regex item(R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">([^:<]+):/([^<]+)</DataItem>)re");
  int checked = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item);
       it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    std::vector<hsize_t> want;
    std::istringstream dims(m[1].str());
    for (hsize_t d; dims >> d;) want.push_back(d);
    const auto h5 = xmf.parent_path() / m[2].str();
    EXPECT_TRUE(std::filesystem::exists(h5)) << h5;
    EXPECT_EQ(dataset_dims(h5, m[3].str()), want) << xmf << ": " << m[2].str() << ":/" << m[3].str();
    ++checked;
  }
  return checked;
}

/// The files a temporal collection includes (xi:include href), in order; each must exist.
inline std::vector<std::filesystem::path> included_files(const std::filesystem::path& xmf) {
  const std::string text = slurp(xmf);
  const std::regex inc(R"re(<xi:include href="([^"]+)" xpointer="xpointer\(//Xdmf/Domain/Grid\)"/>)re");
  std::vector<std::filesystem::path> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), inc);
       it != std::sregex_iterator(); ++it) {
    out.push_back(xmf.parent_path() / (*it)[1].str());
    EXPECT_TRUE(std::filesystem::exists(out.back())) << out.back();
  }
  return out;
}

/// True when /usr/bin/python3 can import `module`.
inline bool python_has(const std::string& module) {
  const std::string cmd = "/usr/bin/python3 -c 'import " + module + "' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// True when `program` is on the PATH.
/// The message of the RunError that `write` throws in a child process whose files may not
/// grow past 4 KiB (RLIMIT_FSIZE: writes fail with EFBIG as on a full disk, without needing a
/// full disk); "no error" when it throws none. The limit stays out of the test process.
template <class F>
std::string error_under_file_size_limit(F write) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{4096, 4096};
    setrlimit(RLIMIT_FSIZE, &lim);
    std::string msg = "no error";
    try {
      write();
    } catch (const std::exception& e) {
      msg = e.what();
    }
    const ssize_t n = ::write(fds[1], msg.data(), msg.size());
    _exit(n == static_cast<ssize_t>(msg.size()) ? 0 : 1);
  }
  close(fds[1]);
  std::string msg;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    msg.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  waitpid(child, nullptr, 0);
  return msg;
}

inline bool have_program(const std::string& program) {
  const std::string cmd = "command -v " + program + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// Runs a Python script with `interpreter`; true when it exits with status 0 (its output goes
/// to the test log).
inline bool run_python(const std::filesystem::path& dir, const std::string& script,
                       const std::string& interpreter = "/usr/bin/python3") {
  const auto file = dir / "check.py";
  std::ofstream(file) << script;
  const std::string cmd = interpreter + " " + file.string() + " 2>&1";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace sandflow::io::test
