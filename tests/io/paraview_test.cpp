// What a user sees in ParaView: the particle and field series opened with the Xdmf3 reader in
// pvpython (skipped where ParaView is not installed), and the Glyph recipe of docs/output.md.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "io/field_snapshot.hpp"
#include "io/particle_snapshot.hpp"
#include "io_test_support.hpp"

using namespace sandflow;
using namespace sandflow::io::test;

TEST(ParaView, OpensParticleAndFieldSeries) {
  if (!have_program("pvpython")) GTEST_SKIP() << "pvpython (ParaView) not installed";
  ScratchDir dir;
  dem::Particles p;
  p.add(1, dem::Kind::mobile, 0, 0.1, 2650, {1, 2, 3}, {0.5, 0, 0});
  p.add(2, dem::Kind::fixed, 0, 0.25, 2650, {2, 2, -1});
  io::ParticleSnapshotWriter w(dir.path());
  w.write(0, 0.0, p);
  p.x[0] = 1.05;
  w.write(1, 0.1, p);

  // 3 x 4 x 2 cells, stretched in y; cell (i, j, k) holds i + 10 j + 100 k.
  const std::vector<double> xf{0, 1, 2, 3}, yf{0, 0.1, 0.5, 1.5, 3}, zf{10, 20, 30};
  std::vector<double> s, v;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i) {
        s.push_back(i + 10 * j + 100 * k);
        for (int c = 0; c < 3; ++c) v.push_back(s.back() + 0.25 * c);
      }
  io::write_field_snapshot(dir.path(), "fluid", 0, 0.0, xf, yf, zf, 3, 4, 2,
                           {{"p", 1, s.data()}, {"u", 3, v.data()}});

  // Glyph bounds in z are exact up to float32 output points (relative 1e-7 at |z| ~ 3, so
  // 1e-6 absolute); in x and y the sphere's facets fall inside the true sphere.
  const std::string script = fmt::format(R"py(
from paraview.simple import *
r = Xdmf3ReaderS(FileName=["{0}/particles.xmf"])
r.UpdatePipelineInformation()
assert list(r.TimestepValues) == [0.0, 0.1], r.TimestepValues
r.UpdatePipeline(0.1)
d = r.GetClientSideObject().GetOutputDataObject(0)
assert d.GetNumberOfPoints() == 2 and d.GetNumberOfCells() == 2
assert d.GetPoint(0) == (1.05, 2.0, 3.0), d.GetPoint(0)
pd = d.GetPointData()
assert pd.GetArray("radius").GetTuple1(1) == 0.25
assert pd.GetArray("velocity").GetTuple3(0) == (0.5, 0.0, 0.0)
assert pd.GetArray("kind").GetTuple1(1) == 1 and pd.GetArray("id").GetTuple1(1) == 2
g = Glyph(Input=r, GlyphType="Sphere")
g.OrientationArray = ["POINTS", "No orientation array"]
g.ScaleArray = ["POINTS", "radius"]
g.ScaleFactor = 2.0
g.GlyphMode = "All Points"
g.UpdatePipeline(0.1)
b = g.GetClientSideObject().GetOutputDataObject(0).GetBounds()
assert abs(b[4] - (-1.25)) < 1e-6 and abs(b[5] - 3.1) < 1e-6, b

f = Xdmf3ReaderS(FileName=["{0}/fluid.xmf"])
f.UpdatePipeline(0.0)
m = f.GetClientSideObject().GetOutputDataObject(0)
assert m.GetClassName() == "vtkRectilinearGrid" and m.GetDimensions() == (4, 5, 3)
ys = m.GetYCoordinates()
assert [ys.GetTuple1(j) for j in range(5)] == [0, 0.1, 0.5, 1.5, 3]
c = m.ComputeCellId([2, 1, 1])
assert m.GetCellData().GetArray("p").GetTuple1(c) == 112.0
assert m.GetCellData().GetArray("u").GetTuple3(c) == (112.0, 112.25, 112.5)
print("paraview check passed")
)py",
                                         dir.path().string());
  EXPECT_TRUE(run_python(dir.path(), script, "pvpython"));
}
