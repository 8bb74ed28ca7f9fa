// LAMMPS data file reader: every value read back exactly, and every malformed file refused
// with its line number.
#include "io/lammps_data.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.hpp"

using namespace sandflow;

namespace {

std::filesystem::path write_data(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / ("lammps_data_" + name + ".data");
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& name, const std::string& text) {
  Vec3 lo, hi;
  try {
    io::read_lammps_data(write_data(name, text), lo, hi);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A write_data file as LAMMPS 29Sep2021 writes it (atom_style sphere, nocoeff), three grains,
// with image flags, and the Velocities section in another order than the Atoms section.
const std::string header =
    "LAMMPS data file via write_data, version 29 Sep 2021, timestep = 34000\n"
    "\n"
    "3 atoms\n"
    "1 atom types\n"
    "\n"
    "0 0.04 xlo xhi\n"
    "-0.001 0.0125 ylo yhi\n"
    "0 0.01 zlo zhi\n"
    "\n";
const std::string atoms =
    "Atoms # sphere\n"
    "\n"
    "7 1 0.0005 2500 0.0123 0.00025 0.0051 0 0 0\n"
    "2 1 0.0006 2650 0.0399 0.0031 1e-05 -1 0 2\n"
    "5 1 0.0005 2500 0 -0.001 0.01 0 0 0\n";
const std::string velocities =
    "\n"
    "Velocities\n"
    "\n"
    "5 0.5 -0.25 0.125 10 -20 30\n"
    "7 -1.5e-3 2e-4 0 0 0 1\n"
    "2 0 0 -3.75 4 5 -6\n";

}  // namespace

TEST(LammpsData, ReadsBoxAtomsAndVelocitiesExactly) {
  Vec3 lo, hi;
  const auto p = io::read_lammps_data(write_data("full", header + atoms + velocities), lo, hi);
  // The numbers are parsed with correct rounding, as the compiler rounds the same literals:
  // every comparison below is exact (==), except mass and inertia (see below).
  EXPECT_EQ(lo.x, 0.0); EXPECT_EQ(hi.x, 0.04);
  EXPECT_EQ(lo.y, -0.001); EXPECT_EQ(hi.y, 0.0125);
  EXPECT_EQ(lo.z, 0.0); EXPECT_EQ(hi.z, 0.01);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.id[0], 7); EXPECT_EQ(p.id[1], 2); EXPECT_EQ(p.id[2], 5);  // file order kept
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.kind[i], static_cast<std::uint8_t>(dem::Kind::mobile));
    EXPECT_EQ(p.material[i], 0);
  }
  EXPECT_EQ(p.radius[0], 0.5 * 0.0005);
  EXPECT_EQ(p.radius[1], 0.5 * 0.0006);
  EXPECT_EQ(p.x[0], 0.0123); EXPECT_EQ(p.y[0], 0.00025); EXPECT_EQ(p.z[0], 0.0051);
  EXPECT_EQ(p.x[1], 0.0399); EXPECT_EQ(p.y[1], 0.0031); EXPECT_EQ(p.z[1], 1e-05);
  EXPECT_EQ(p.x[2], 0.0); EXPECT_EQ(p.y[2], -0.001); EXPECT_EQ(p.z[2], 0.01);  // on the box
  // Velocities matched by id, not by position in the section.
  EXPECT_EQ(p.vx[0], -1.5e-3); EXPECT_EQ(p.vy[0], 2e-4); EXPECT_EQ(p.vz[0], 0.0);
  EXPECT_EQ(p.wx[0], 0.0); EXPECT_EQ(p.wy[0], 0.0); EXPECT_EQ(p.wz[0], 1.0);
  EXPECT_EQ(p.vz[1], -3.75); EXPECT_EQ(p.wx[1], 4.0); EXPECT_EQ(p.wy[1], 5.0);
  EXPECT_EQ(p.wz[1], -6.0);
  EXPECT_EQ(p.vx[2], 0.5); EXPECT_EQ(p.vy[2], -0.25); EXPECT_EQ(p.vz[2], 0.125);
  EXPECT_EQ(p.wx[2], 10.0); EXPECT_EQ(p.wy[2], -20.0); EXPECT_EQ(p.wz[2], 30.0);
  // Mass from the file's density: rho pi d^3 / 6, the same product in another order, so equal
  // to within 4 ulp (EXPECT_DOUBLE_EQ); inertia 2/5 m r^2 likewise.
  const double d = 0.0006, m = 2650 * pi * d * d * d / 6;
  EXPECT_DOUBLE_EQ(p.mass[1], m);
  EXPECT_DOUBLE_EQ(p.inertia[1], 0.4 * m * (d / 2) * (d / 2));
  EXPECT_DOUBLE_EQ(p.mass[0], 2500 * pi * 0.0005 * 0.0005 * 0.0005 / 6);
}

TEST(LammpsData, WithoutVelocitiesGrainsAreAtRestAndOtherSectionsAreSkipped) {
  const std::string text = header +
                           "Masses\n\n1 1.0\n\n"
                           "Atoms # sphere\n\n"
                           "1 1 0.0005 2500 0.001 0.002 0.003\n"
                           "2 1 0.0005 2500 0.004 0.005 0.006\n"
                           "3 1 0.0005 2500 0.007 0.008 0.009\n"
                           "\nPair Coeffs # gran/hooke/history\n\n1\n";
  Vec3 lo, hi;
  const auto p = io::read_lammps_data(write_data("norest", text), lo, hi);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.x[2], 0.007); EXPECT_EQ(p.y[2], 0.008); EXPECT_EQ(p.z[2], 0.009);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.vx[i], 0.0); EXPECT_EQ(p.vy[i], 0.0); EXPECT_EQ(p.vz[i], 0.0);
    EXPECT_EQ(p.wx[i], 0.0); EXPECT_EQ(p.wy[i], 0.0); EXPECT_EQ(p.wz[i], 0.0);
  }
}

TEST(LammpsData, MalformedFilesNameTheLine) {
  // Line numbers count from 1 at the title; the Atoms section header is line 10, its first
  // data line 12.
  const auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string m = error_of("columns", header + "Atoms # sphere\n\n1 1 0.0005 2500 0.01 0.002\n");
  EXPECT_TRUE(has(m, ".data:12: Atoms line has 6 columns")) << m;
  m = error_of("count", header + "Atoms # sphere\n\n1 1 0.0005 2500 0.01 0.002 0.003\n");
  EXPECT_TRUE(has(m, ":10: Atoms section has 1 lines, header says 3")) << m;
  m = error_of("number", header + "Atoms\n\n1 1 0.0005 2500 0.01 0.0x2 0.003\n");
  EXPECT_TRUE(has(m, ":12: y '0.0x2' is not a finite number")) << m;
  m = error_of("style", header + "Atoms # atomic\n\n1 1 0.001 0.002 0.003\n");
  EXPECT_TRUE(has(m, ":10: Atoms section is atom_style 'atomic'")) << m;
  m = error_of("outside", header + "Atoms # sphere\n\n1 1 0.0005 2500 0.05 0.002 0.003\n");
  EXPECT_TRUE(has(m, ":12: atom 1 lies outside the box in x")) << m;
  m = error_of("diameter", header + "Atoms # sphere\n\n1 1 0 2500 0.01 0.002 0.003\n");
  EXPECT_TRUE(has(m, ":12: diameter must be positive")) << m;
  m = error_of("twice", header + atoms.substr(0, atoms.rfind("5 1")) +
                            "7 1 0.0005 2500 0 0 0\n");
  EXPECT_TRUE(has(m, ":14: atom id 7 appears twice")) << m;
  m = error_of("velmissing", header + atoms + "\nVelocities\n\n5 0 0 0 0 0 0\n7 0 0 0 0 0 0\n");
  EXPECT_TRUE(has(m, ":16: Velocities section lacks atom 2")) << m;
  m = error_of("velunknown", header + atoms + "\nVelocities\n\n9 0 0 0 0 0 0\n");
  EXPECT_TRUE(has(m, ":18: velocity of unknown atom 9")) << m;
  m = error_of("tilt", "title\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n0 0 0 xy xz yz\n");
  EXPECT_TRUE(has(m, ":7: triclinic boxes")) << m;
  m = error_of("nobox", "title\n\n1 atoms\n0 1 xlo xhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 1 1 0 0 0\n");
  EXPECT_TRUE(has(m, "header lacks the 'ylo yhi' line")) << m;
  m = error_of("noatoms", header);
  EXPECT_TRUE(has(m, "no Atoms section")) << m;
  Vec3 lo, hi;
  EXPECT_THROW(io::read_lammps_data("/nonexistent/bed.data", lo, hi), InputError);
}
