// Particle snapshots: HDF5 datasets read back exactly with the right shapes, XDMF files that
// reference existing datasets, and the temporal collection across a restart.
#include "io/particle_snapshot.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

#include "io_test_support.hpp"

using namespace sandflow;
using namespace sandflow::io::test;

namespace {
// Three grains whose every component differs, so a swapped or misplaced column shows.
dem::Particles three_grains() {
  dem::Particles p;
  p.add(11, dem::Kind::mobile, 0, 1.5e-4, 2650, {0.1, 0.2, 0.3}, {1, 2, 3});
  p.add(-4, dem::Kind::fixed, 0, 2.5e-4, 2650, {0.4, 0.5, 0.6}, {4, 5, 6});
  p.add(1LL << 40, dem::Kind::mobile, 1, 1.0 / 3.0, 2500, {-1e-9, 7.0, 1e300}, {-7, -8, -9});
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double s = static_cast<double>(i + 1);
    p.wx[i] = 10 * s; p.wy[i] = 20 * s; p.wz[i] = 30 * s;
    p.fx[i] = -0.1 * s; p.fy[i] = -0.2 * s; p.fz[i] = -0.3 * s;
    p.fex[i] = 0.4 * s; p.fey[i] = -0.5 * s; p.fez[i] = 0.6 * s;
  }
  return p;
}
}  // namespace

TEST(ParticleSnapshot, DatasetsReadBackExactly) {
  ScratchDir dir;
  const auto p = three_grains();
  io::write_particle_snapshot(dir.path(), 7, 0.125, p);
  const auto h5 = dir.path() / "particles_000007.h5";
  ASSERT_TRUE(std::filesystem::exists(h5));

  EXPECT_EQ(read_time_attribute(h5), 0.125);
  EXPECT_EQ(dataset_dims(h5, "id"), (std::vector<hsize_t>{3}));
  EXPECT_EQ(stored_type(h5, "id"), std::make_pair(H5T_INTEGER, std::size_t{8}));
  EXPECT_EQ(read_dataset<std::int64_t>(h5, "id", H5T_NATIVE_INT64), p.id);
  EXPECT_EQ(stored_type(h5, "kind"), std::make_pair(H5T_INTEGER, std::size_t{1}));
  EXPECT_EQ(read_dataset<std::uint8_t>(h5, "kind", H5T_NATIVE_UINT8), p.kind);
  EXPECT_EQ(read_dataset<double>(h5, "radius", H5T_NATIVE_DOUBLE), p.radius);

  struct V {
    const char* name;
    const std::vector<double>*a, *b, *c;
  };
  for (const V& v : {V{"position", &p.x, &p.y, &p.z}, V{"velocity", &p.vx, &p.vy, &p.vz},
                     V{"angular_velocity", &p.wx, &p.wy, &p.wz},
                     V{"force", &p.fx, &p.fy, &p.fz}, V{"fluid_force", &p.fex, &p.fey, &p.fez}}) {
    EXPECT_EQ(dataset_dims(h5, v.name), (std::vector<hsize_t>{3, 3})) << v.name;
    const auto got = read_dataset<double>(h5, v.name, H5T_NATIVE_DOUBLE);
    for (std::size_t i = 0; i < 3; ++i) {
      // Bit-for-bit: the writer copies doubles, it never converts them.
      EXPECT_EQ(got[3 * i], (*v.a)[i]) << v.name << " grain " << i;
      EXPECT_EQ(got[3 * i + 1], (*v.b)[i]) << v.name << " grain " << i;
      EXPECT_EQ(got[3 * i + 2], (*v.c)[i]) << v.name << " grain " << i;
    }
  }
  // No temporary file is left behind by the atomic writes.
  for (const auto& f : std::filesystem::directory_iterator(dir.path()))
    EXPECT_NE(f.path().filename().string()[0], '.') << f.path();
}

TEST(ParticleSnapshot, XdmfDescribesTheDatasets) {
  ScratchDir dir;
  io::write_particle_snapshot(dir.path(), 3, 2.5, three_grains());
  const auto xmf = dir.path() / "particles_000003.xmf";
  const std::string text = slurp(xmf);
  EXPECT_NE(text.find("<Xdmf Version=\"3.0\">"), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"Polyvertex\" NumberOfElements=\"3\""), std::string::npos);
  EXPECT_NE(text.find("<Geometry GeometryType=\"XYZ\">"), std::string::npos);
  EXPECT_NE(text.find("particles_000003.h5:/position"), std::string::npos);
  EXPECT_NE(text.find("<Time Value=\"2.5\"/>"), std::string::npos);
  for (const char* scalar : {"id", "kind", "radius"})
    EXPECT_NE(text.find(fmt::format("Name=\"{}\" AttributeType=\"Scalar\"", scalar)),
              std::string::npos) << scalar;
  for (const char* vec : {"velocity", "angular_velocity", "force", "fluid_force"})
    EXPECT_NE(text.find(fmt::format("Name=\"{}\" AttributeType=\"Vector\"", vec)),
              std::string::npos) << vec;
  // connectivity, geometry, 8 attributes: every one names a dataset of the stated shape.
  EXPECT_EQ(check_xdmf_references(xmf), 10);
}

TEST(ParticleSnapshot, EmptySetWritesEmptyDatasets) {
  ScratchDir dir;
  io::write_particle_snapshot(dir.path(), 0, 0.0, dem::Particles{});
  const auto h5 = dir.path() / "particles_000000.h5";
  EXPECT_EQ(dataset_dims(h5, "position"), (std::vector<hsize_t>{0, 3}));
  EXPECT_EQ(check_xdmf_references(dir.path() / "particles_000000.xmf"), 10);
}

TEST(ParticleSnapshot, TemporalCollectionListsEverySnapshotAndSurvivesRestart) {
  ScratchDir dir;
  const auto p = three_grains();
  {
    io::ParticleSnapshotWriter w(dir.path());
    for (int k = 0; k < 3; ++k) w.write(k, 0.1 * k, p);
  }
  const auto collection = dir.path() / "particles.xmf";
  const std::string text = slurp(collection);
  EXPECT_NE(text.find("GridType=\"Collection\" CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(text.find("xmlns:xi=\"http://www.w3.org/2001/XInclude\""), std::string::npos);
  const auto files = included_files(collection);
  ASSERT_EQ(files.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(files[k].filename(), fmt::format("particles_{:06d}.xmf", k));
    EXPECT_NE(slurp(files[k]).find(fmt::format("<Time Value=\"{}\"/>", 0.1 * k)),
              std::string::npos);
    EXPECT_EQ(check_xdmf_references(files[k]), 10);
  }

  // A restart from a checkpoint taken after snapshot 1: the list is rebuilt from the files,
  // times exactly as written, and rewriting snapshot 2 replaces the old one.
  io::ParticleSnapshotWriter again(dir.path());
  ASSERT_EQ(again.series().entries().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(again.series().entries()[k].index, k);
    EXPECT_EQ(again.series().entries()[k].time, 0.1 * k);
  }
  again.write(2, 0.25, p);
  EXPECT_EQ(included_files(collection).size(), 3u);
  EXPECT_EQ(again.series().entries().back().time, 0.25);
  EXPECT_NE(slurp(dir.path() / "particles_000002.xmf").find("<Time Value=\"0.25\"/>"),
            std::string::npos);

  // Rewriting snapshot 1 drops 2 from the series: the restarted run writes it again.
  again.write(1, 0.1, p);
  EXPECT_EQ(included_files(collection).size(), 2u);
  EXPECT_EQ(io::ParticleSnapshotWriter(dir.path()).series().entries().size(), 3u)
      << "a new writer lists every snapshot file present";
}

TEST(ParticleSnapshot, XmlParsesWithPythonElementTree) {
  if (!python_has("xml.etree.ElementTree")) GTEST_SKIP() << "python3 xml.etree missing";
  ScratchDir dir;
  io::ParticleSnapshotWriter w(dir.path());
  for (int k = 0; k < 2; ++k) w.write(k, 0.5 * k, three_grains());
  // The collection must be well-formed XML with the Xdmf > Domain > Grid(Collection) >
  // xi:include structure, each included file's grid (what the XPointer selects) must carry its
  // time and the expected topology, geometry and attributes.
  const std::string script = fmt::format(R"py(
import xml.etree.ElementTree as ET, os
XI = "{{http://www.w3.org/2001/XInclude}}include"
root = ET.parse("{0}/particles.xmf").getroot()
assert root.tag == "Xdmf" and root.get("Version") == "3.0"
coll = root.find("Domain/Grid")
assert coll.get("GridType") == "Collection" and coll.get("CollectionType") == "Temporal"
incs = coll.findall(XI)
assert all(i.get("xpointer") == "xpointer(//Xdmf/Domain/Grid)" for i in incs)
grids = [ET.parse(os.path.join("{0}", i.get("href"))).getroot().find("Domain/Grid") for i in incs]
assert [float(g.find("Time").get("Value")) for g in grids] == [0.0, 0.5], grids
for g in grids:
    assert g.find("Topology").get("TopologyType") == "Polyvertex"
    assert g.find("Geometry/DataItem").text.endswith(":/position")
    names = [a.get("Name") for a in g.findall("Attribute")]
    assert names == ["id", "kind", "radius", "position", "velocity", "angular_velocity", "force", "fluid_force"], names
single = ET.parse("{0}/particles_000001.xmf").getroot()
assert single.find("Domain/Grid/Time").get("Value") == "0.5"
)py",
                                         dir.path().string());
  EXPECT_TRUE(run_python(dir.path(), script));
}

TEST(ParticleSnapshot, H5pyReadsWhatUsersSee) {
  if (!python_has("h5py")) GTEST_SKIP() << "python3 h5py missing";
  ScratchDir dir;
  const auto p = three_grains();
  io::write_particle_snapshot(dir.path(), 1, 0.75, p);
  // Python reads the shortest round-trip text of each double back to the same double, so the
  // comparison is exact.
  std::string expected_pos;
  for (std::size_t i = 0; i < p.size(); ++i)
    expected_pos += fmt::format("[{}, {}, {}],", p.x[i], p.y[i], p.z[i]);
  const std::string script = fmt::format(R"py(
import h5py, numpy as np
with h5py.File("{0}/particles_000001.h5", "r") as f:
    assert f.attrs["time"] == 0.75
    assert f["position"].shape == (3, 3) and f["position"].dtype == np.float64
    assert np.array_equal(f["position"][...], np.array([{1}]))
    assert f["id"].dtype == np.int64 and list(f["id"][...]) == [{2}, {3}, {4}]
    assert f["kind"].dtype == np.uint8 and list(f["kind"][...]) == [0, 1, 0]
    assert f["velocity"][1, 2] == 6.0 and f["force"][2, 0] == {5}
    u = f["radius"].attrs["units"]
    assert (u.decode() if isinstance(u, bytes) else u) == "m"
)py",
                                         dir.path().string(), expected_pos, p.id[0], p.id[1],
                                         p.id[2], p.fx[2]);
  EXPECT_TRUE(run_python(dir.path(), script));
}

TEST(ParticleSnapshot, FailedWriteNamesTheReason) {
  // 2,000 grains are about 200 KB of datasets, past a 4 KiB file-size limit: the message says
  // why ("File too large", as "No space left on device" on a full disk).
  ScratchDir dir;
  dem::Particles p;
  for (int i = 0; i < 2000; ++i)
    p.add(i, dem::Kind::mobile, 0, 0.25e-3, 2500, {1e-3 * i, 0, 0});
  const std::string msg = error_under_file_size_limit(
      [&] { io::write_particle_snapshot(dir.path(), 0, 0.0, p); });
  EXPECT_NE(msg.find("HDF5 file"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
}
