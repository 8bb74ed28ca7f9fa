// Particle snapshots read back exactly, the last one is found by number, and `sandflow analyze
// repose RUN_DIR` measures a synthetic heap of known slope from its snapshot.
#include "io/particle_snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.hpp"

using namespace sandflow;

namespace {
constexpr real d = 0.5e-3;

std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("sandflow_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "snapshots");
  return dir;
}

// A heap against the left wall with a 25-degree flank: random grains (overlaps allowed) under
// the surface, tops at most on it, over a fixed floor.
dem::Particles wedge(std::uint64_t seed) {
  dem::Particles p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<real> ux(0, 60e-3), uz(0, 4e-3), u01(0, 1);
  const real t = std::tan(25 * pi / 180);
  std::int64_t id = 0;
  for (real x = 0.5 * d; x < 60e-3; x += d)
    for (real z = 0.5 * d; z < 4e-3; z += d)
      p.add(id++, dem::Kind::fixed, 0, 0.5 * d, 2500, {x, 0.5 * d, z});
  for (int k = 0; k < 100000; ++k) {
    const real x = ux(rng), top = std::max(d, 14e-3 - t * x);
    if (top < 2 * d) continue;
    p.add(id++, dem::Kind::mobile, 0, 0.5 * d, 2500,
          {x, d + (top - 1.5 * d) * u01(rng), uz(rng)}, {1e-7 * u01(rng), 0, 0});
  }
  return p;
}
}  // namespace

TEST(SnapshotReader, RoundTripIsExactAndLastIsFound) {
  const auto dir = fresh_dir("snapshot_reader");
  const auto p = wedge(1);
  io::write_particle_snapshot(dir / "snapshots", 0, 0.0, p);
  io::write_particle_snapshot(dir / "snapshots", 12, 0.25, p);
  const auto last = io::last_particle_snapshot(dir);
  EXPECT_EQ(last.filename(), "particles_000012.h5");
  const auto s = io::read_particle_snapshot(last);
  EXPECT_EQ(s.time, 0.25);
  // HDF5 stores the doubles and integers as they are: equality, not a tolerance.
  EXPECT_EQ(s.particles.id, p.id);
  EXPECT_EQ(s.particles.kind, p.kind);
  EXPECT_EQ(s.particles.radius, p.radius);
  EXPECT_EQ(s.particles.x, p.x);
  EXPECT_EQ(s.particles.y, p.y);
  EXPECT_EQ(s.particles.z, p.z);
  EXPECT_EQ(s.particles.vx, p.vx);
  EXPECT_THROW(io::last_particle_snapshot(dir / "none"), InputError);
  EXPECT_THROW(io::read_particle_snapshot(dir / "missing.h5"), InputError);
  std::filesystem::remove_all(dir);
}

TEST(SnapshotReader, AnalyzeReposeCommandMeasuresTheHeap) {
  const auto dir = fresh_dir("analyze_repose");
  io::write_particle_snapshot(dir / "snapshots", 3, 1.0, wedge(2));
  const std::string cmd = std::string(SANDFLOW_EXE) + " analyze repose " + dir.string() +
                          " > " + (dir / "out.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream f(dir / "repose.json");
  ASSERT_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string json = ss.str();
  const auto k = json.find("\"repose_angle_deg\": ");
  ASSERT_NE(k, std::string::npos) << json;
  const double angle = std::stod(json.substr(k + 20));
  // The surface of 100,000 random grains under a 25-degree plane: within 1 degree (as in
  // repose_test).
  EXPECT_NEAR(angle, 25.0, 1.0);
  // A run directory that does not exist is bad input: exit code 2.
  const std::string bad = std::string(SANDFLOW_EXE) + " analyze repose " +
                          (dir / "nope").string() + " > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
  std::filesystem::remove_all(dir);
}

TEST(SnapshotReader, AnalyzeReposeSaysWhatItCannotMeasure) {
  const auto dir = fresh_dir("analyze_repose_limits");
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string(SANDFLOW_EXE) + " analyze repose " + dir.string() + " " +
                            args + " > " + (dir / "out.txt").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream f(dir / "out.txt");
    std::stringstream ss;
    ss << f.rdbuf();
    return std::pair{WEXITSTATUS(status), ss.str()};
  };
  auto p = wedge(3);
  io::write_particle_snapshot(dir / "snapshots", 0, 1.0, p);
  // The wedge falls away from the wall: it has no rising flank, and says so.
  const auto [code, out] = run("");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("rising flank none (at most 0.00 deg)"), std::string::npos) << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
  const std::string json = [&] {
    std::ifstream f(dir / "repose.json");
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }();
  EXPECT_NE(json.find("\"settled\": true"), std::string::npos) << json;
  // Another fit window: printed, but the run's repose.json stays that of the default fit.
  const auto [code10, out10] = run("--window 10");
  EXPECT_EQ(code10, 0) << out10;
  EXPECT_NE(out10.find("left as it was"), std::string::npos) << out10;
  {
    std::ifstream f(dir / "repose.json");
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str(), json);
  }
  // Grains still moving at 0.24 m/s: a warning that this is no angle of repose.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed(i)) p.vx[i] = 0.24;
  io::write_particle_snapshot(dir / "snapshots", 1, 2.0, p);
  const auto [code_m, out_m] = run("--json " + (dir / "moving.json").string());
  EXPECT_EQ(code_m, 0) << out_m;
  EXPECT_NE(out_m.find("warning: grains still move (max |u| 0.24 m/s"), std::string::npos) << out_m;
  EXPECT_TRUE(std::filesystem::exists(dir / "moving.json"));
  std::filesystem::remove_all(dir);
}
