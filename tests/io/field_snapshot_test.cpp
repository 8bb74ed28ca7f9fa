// Field snapshots: cell-centred scalars and vectors on a grid stretched in y, read back in the
// documented layout, with a 3DRectMesh XDMF description whose references exist.
#include "io/field_snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io_test_support.hpp"

using namespace sandflow;
using namespace sandflow::io::test;

namespace {
constexpr std::size_t nx = 3, ny = 4, nz = 2;

struct Sample {
  std::vector<double> xf, yf, zf, scalar, vector;
};

// Values that encode the cell (i, j, k) and the component, so any layout mix-up shows.
Sample sample() {
  Sample s;
  for (std::size_t i = 0; i <= nx; ++i) s.xf.push_back(0.1 * static_cast<double>(i));
  for (std::size_t j = 0; j <= ny; ++j)  // stretched: tanh clustering towards y = 0
    s.yf.push_back(1.0 + std::tanh(2.0 * (static_cast<double>(j) / ny - 1.0)) / std::tanh(2.0));
  for (std::size_t k = 0; k <= nz; ++k) s.zf.push_back(0.05 * static_cast<double>(k));
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double c = static_cast<double>(i + 10 * j + 100 * k);
        s.scalar.push_back(c);
        for (int d = 0; d < 3; ++d) s.vector.push_back(c + 0.25 * d);
      }
  return s;
}

void write(const std::filesystem::path& dir, int index, double time, const Sample& s) {
  io::write_field_snapshot(dir, "fluid", index, time, s.xf, s.yf, s.zf, nx, ny, nz,
                           {{"pressure", 1, s.scalar.data(), "Pa"},
                            {"velocity", 3, s.vector.data(), "m/s"}});
}
}  // namespace

TEST(FieldSnapshot, RoundTripInDocumentedLayout) {
  ScratchDir dir;
  const auto s = sample();
  write(dir.path(), 4, 1.5, s);
  const auto h5 = dir.path() / "fluid_000004.h5";
  EXPECT_EQ(read_time_attribute(h5), 1.5);
  EXPECT_EQ(dataset_dims(h5, "pressure"), (std::vector<hsize_t>{nz, ny, nx}));
  EXPECT_EQ(dataset_dims(h5, "velocity"), (std::vector<hsize_t>{nz, ny, nx, 3}));
  // Exact: the writer stores the caller's doubles unchanged, x fastest, components innermost.
  EXPECT_EQ(read_dataset<double>(h5, "pressure", H5T_NATIVE_DOUBLE), s.scalar);
  EXPECT_EQ(read_dataset<double>(h5, "velocity", H5T_NATIVE_DOUBLE), s.vector);
  EXPECT_EQ(read_dataset<double>(h5, "x_faces", H5T_NATIVE_DOUBLE), s.xf);
  EXPECT_EQ(read_dataset<double>(h5, "y_faces", H5T_NATIVE_DOUBLE), s.yf);
  EXPECT_EQ(read_dataset<double>(h5, "z_faces", H5T_NATIVE_DOUBLE), s.zf);
}

TEST(FieldSnapshot, XdmfIsRectilinearWithCellAttributes) {
  ScratchDir dir;
  const auto s = sample();
  write(dir.path(), 0, 0.0, s);
  write(dir.path(), 1, 0.5, s);
  const auto xmf = dir.path() / "fluid_000001.xmf";
  const std::string text = slurp(xmf);
  // Mesh dimensions count faces (points), slowest (z) first.
  EXPECT_NE(text.find(fmt::format("TopologyType=\"3DRectMesh\" Dimensions=\"{} {} {}\"",
                                  nz + 1, ny + 1, nx + 1)),
            std::string::npos);
  EXPECT_NE(text.find("GeometryType=\"VXVYVZ\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Cell\""),
            std::string::npos);
  EXPECT_NE(text.find("Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\""),
            std::string::npos);
  // Three face arrays and two fields, each naming an existing dataset of the stated shape.
  EXPECT_EQ(check_xdmf_references(xmf), 5);
  const auto files = included_files(dir.path() / "fluid.xmf");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "fluid_000000.xmf");
  EXPECT_EQ(files[1].filename(), "fluid_000001.xmf");
}

TEST(FieldSnapshot, H5pyIndexIsZYX) {
  if (!python_has("h5py")) GTEST_SKIP() << "python3 h5py missing";
  ScratchDir dir;
  write(dir.path(), 2, 3.0, sample());
  // Users index numpy arrays as [k, j, i(, component)]; the sample encodes i + 10 j + 100 k.
  const std::string script = fmt::format(R"py(
import h5py, numpy as np
with h5py.File("{0}/fluid_000002.h5", "r") as f:
    p, v = f["pressure"][...], f["velocity"][...]
    assert p.shape == ({1}, {2}, {3}) and v.shape == ({1}, {2}, {3}, 3)
    k, j, i = np.meshgrid(range({1}), range({2}), range({3}), indexing="ij")
    assert np.array_equal(p, i + 10 * j + 100 * k)
    assert np.array_equal(v[..., 2], p + 0.5)
    assert len(f["y_faces"]) == {2} + 1 and f.attrs["time"] == 3.0
)py",
                                         dir.path().string(), nz, ny, nx);
  EXPECT_TRUE(run_python(dir.path(), script));
}

TEST(FieldSnapshot, RejectsInconsistentInput) {
  ScratchDir dir;
  auto s = sample();
  const std::vector<double> short_faces(nx, 0.0);
  EXPECT_THROW(io::write_field_snapshot(dir.path(), "fluid", 0, 0.0, short_faces, s.yf, s.zf,
                                        nx, ny, nz, {{"p", 1, s.scalar.data()}}),
               RunError);
  EXPECT_THROW(io::write_field_snapshot(dir.path(), "fluid", 0, 0.0, s.xf, s.yf, s.zf, nx, ny,
                                        nz, {{"p", 2, s.scalar.data()}}),
               RunError);
  EXPECT_THROW(io::write_field_snapshot(dir.path(), "fluid", 0, 0.0, s.xf, s.yf, s.zf, nx, ny,
                                        nz, {{"bad name", 1, s.scalar.data()}}),
               RunError);
  EXPECT_THROW(io::write_field_snapshot(dir.path(), "fluid", 0, 0.0, s.xf, s.yf, s.zf, nx, ny,
                                        nz, {{"p", 1, s.scalar.data()}, {"p", 1, s.scalar.data()}}),
               RunError);
  std::swap(s.yf[1], s.yf[2]);  // faces out of order
  EXPECT_THROW(io::write_field_snapshot(dir.path(), "fluid", 0, 0.0, s.xf, s.yf, s.zf, nx, ny,
                                        nz, {{"p", 1, s.scalar.data()}}),
               RunError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "fluid_000000.h5"));
}
