// [dem] contact_model = "lammps_hooke_history" against LAMMPS pair gran/hooke/history: the
// collision cases of tests/data/lammps_collisions (head-on; 45 degrees onto a mobile grain, a
// frozen grain, a wall; two grains that start overlapped), started in sandflow from LAMMPS's
// own start states, must end where LAMMPS ends, to round-off in every grain's velocity, spin
// and position. The same cases undamped under "hertz_mindlin" against gran/hertz/history. The LAMMPS states come from reference.txt there (written by its regenerate.sh
// from Debian's lmp), so this test needs no LAMMPS; the ctest lammps_collisions_live (label
// peers) regenerates the table from lmp and runs this test on it (SANDFLOW_LAMMPS_REFERENCE
// names the table to read).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "dem/system.hpp"

using namespace sandflow;
using namespace sandflow::dem;

namespace {

const std::string data_dir = std::string(SANDFLOW_SOURCE_DIR) + "/tests/data/lammps_collisions";

// The numeric "variable NAME equal NUMBER" lines of grains.in (the derived ones are LAMMPS's).
std::map<std::string, real> read_parameters() {
  std::ifstream in(data_dir + "/grains.in");
  std::map<std::string, real> v;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string kw, name, eq, value;
    if (!(ls >> kw >> name >> eq >> value) || kw != "variable" || eq != "equal") continue;
    std::size_t used = 0;
    try {
      const real x = std::stod(value, &used);
      if (used == value.size()) v[name] = x;
    } catch (const std::invalid_argument&) {
    }
  }
  return v;
}

struct Grain {
  long id;
  int type;  // 1 mobile, 2 frozen
  real radius, mass;
  Vec3 x, v, w;
};
struct Case {
  std::vector<Grain> start, end;
};

std::map<std::string, Case> read_reference(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::map<std::string, Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, stage;
    Grain g{};
    ls >> name >> stage >> g.id >> g.type >> g.radius >> g.mass >> g.x.x >> g.x.y >> g.x.z >>
        g.v.x >> g.v.y >> g.v.z >> g.w.x >> g.w.y >> g.w.z;
    EXPECT_TRUE(ls && (stage == "start" || stage == "end")) << path << ": " << line;
    (stage == "start" ? cases[name].start : cases[name].end).push_back(g);
  }
  return cases;
}

std::string reference_path() {
  const char* p = std::getenv("SANDFLOW_LAMMPS_REFERENCE");
  return p && *p ? p : data_dir + "/reference.txt";
}

struct Outcome {
  real v = 0, w = 0, x = 0;  // largest relative difference to LAMMPS over the mobile grains
  int sliding = 0, sticking = 0;  // steps in contact at / below the Coulomb limit
};

// One case in sandflow, n_step steps from LAMMPS's start state, against LAMMPS's end state.
Outcome run_case(const std::string& name, const Case& c, std::map<std::string, real> prm,
                 ContactModel model) {
  System s;
  Material m;
  m.density = prm.at("rho_p");
  m.k_n = prm.at("k_n");
  m.k_t = prm.at("k_t");
  m.restitution = prm.at("e_n");
  m.friction = prm.at("mu_c");
  m.tangential_damping = 0.5;  // gamma_t = gamma_n / 2
  if (model == ContactModel::hertz_mindlin) {  // the LAMMPS Hertz cases are undamped
    m.youngs_modulus = prm.at("Y_p");
    m.poisson_ratio = prm.at("nu_p");
    m.restitution = 1;
  }
  s.materials().add(m);
  // The LAMMPS box (common.lmp); the wall case's plane wall is its bottom, y = 0.
  Domain d;
  d.lo = {-0.002, 0, -0.002};
  d.hi = {0.002, 0.004, 0.002};
  d.wall_bottom = name == "wall" || name == "hertz_wall";
  s.set_domain(d);
  s.set_gravity({0, 0, 0});
  s.set_dt(prm.at("dt_run"));
  DemParams p = s.params();
  p.contact_model = model;
  s.set_params(p);
  Particles& q = s.particles();
  for (const Grain& g : c.start) {
    q.add(g.id, g.type == 2 ? Kind::fixed : Kind::mobile, 0, g.radius, m.density, g.x, g.v);
    const std::size_t i = q.size() - 1;
    EXPECT_NEAR(q.mass[i], g.mass, 1e-14 * g.mass) << name << ": mass of grain " << g.id;
    q.wx[i] = g.w.x; q.wy[i] = g.w.y; q.wz[i] = g.w.z;
  }
  s.init();
  Outcome o;
  const real mu = m.friction;
  const long steps = std::lround(prm.at("n_step"));
  for (long n = 0; n < steps; ++n) {
    s.step();
    if (s.contacts() == 0) continue;
    // Grain 1 feels only the contact: compare its tangential force with the limit.
    std::size_t a = 0, b = 0;
    for (std::size_t i = 0; i < q.size(); ++i) (q.id[i] == 1 ? a : b) = i;
    Vec3 nrm{0, 1, 0};
    if (q.size() == 2) {
      nrm = {q.x[a] - q.x[b], q.y[a] - q.y[b], q.z[a] - q.z[b]};
      const real l = norm(nrm);
      nrm = {nrm.x / l, nrm.y / l, nrm.z / l};
    }
    const real fn = q.fx[a] * nrm.x + q.fy[a] * nrm.y + q.fz[a] * nrm.z;
    const Vec3 ft{q.fx[a] - fn * nrm.x, q.fy[a] - fn * nrm.y, q.fz[a] - fn * nrm.z};
    (norm(ft) >= mu * std::abs(fn) * (1 - 1e-9) && norm(ft) > 0 ? o.sliding : o.sticking) += 1;
  }
  const real v0 = prm.at("v_0"), r = 0.5 * prm.at("d_p");
  for (const Grain& g : c.end) {
    if (g.type == 2) continue;
    std::size_t i = 0;
    while (q.id[i] != g.id) ++i;
    const Vec3 dv{q.vx[i] - g.v.x, q.vy[i] - g.v.y, q.vz[i] - g.v.z};
    const Vec3 dw{q.wx[i] - g.w.x, q.wy[i] - g.w.y, q.wz[i] - g.w.z};
    const Vec3 dx{q.x[i] - g.x.x, q.y[i] - g.x.y, q.z[i] - g.x.z};
    const Grain& g0 = *std::find_if(c.start.begin(), c.start.end(),
                                    [&g](const Grain& h) { return h.id == g.id; });
    const Vec3 moved{g.x.x - g0.x.x, g.x.y - g0.x.y, g.x.z - g0.x.z};
    o.v = std::max(o.v, norm(dv) / norm(g.v));
    // A spin that stays zero (head-on) is compared on the scale v_0 / r.
    o.w = std::max(o.w, norm(dw) / (norm(g.w) > 0 ? norm(g.w) : v0 / r));
    o.x = std::max(o.x, norm(dx) / norm(moved));
  }
  return o;
}

const char* const cases[] = {"head_on", "oblique", "fixed", "wall", "touching"};

// Every case (named prefix + case) under `model` within `tol` of LAMMPS in velocity, spin and
// displacement; the oblique impacts must slide at the Coulomb limit, then stick, so that both
// branches are exercised.
void expect_matches(const std::string& prefix, ContactModel model, real tol) {
  const auto prm = read_parameters();
  const auto ref = read_reference(reference_path());
  for (const char* base : cases) {
    const std::string name = prefix + base;
    ASSERT_EQ(ref.count(name), 1u) << name << " missing from " << reference_path();
    const Outcome o = run_case(name, ref.at(name), prm, model);
    std::cout << "[" << static_cast<int>(model) << "] " << name << ": max relative difference v "
              << o.v << ", w " << o.w << ", x " << o.x << " (in contact " << o.sliding
              << " steps at the Coulomb limit, " << o.sticking << " below)\n";
    EXPECT_LT(o.v, tol) << name;
    EXPECT_LT(o.w, tol) << name;
    EXPECT_LT(o.x, tol) << name;
    if (std::string(base) != "head_on") {
      EXPECT_GT(o.sliding, 5) << name;
      EXPECT_GT(o.sticking, 5) << name;
    }
  }
}

}  // namespace

TEST(DemLammpsCollision, MatchesLammpsHookeHistory) {
  // Asked: 1e-6. The engines agree to round-off (~1e-15); 1e-11 also pins how the spring is
  // projected (restoring its length, as the default law does, is 1e-10 to 2e-9 off here).
  expect_matches("", ContactModel::lammps_hooke_history, 1e-11);
}

TEST(DemLammpsCollision, DefaultLawDiffers) {
  // The comparison discriminates: today's clamped law (same [material]) is far from LAMMPS.
  const auto prm = read_parameters();
  const auto ref = read_reference(reference_path());
  for (const char* name : cases) {
    const Outcome o = run_case(name, ref.at(name), prm, ContactModel::clamped);
    std::cout << "[clamped] " << name << ": max relative difference v " << o.v << ", w " << o.w
              << ", x " << o.x << "\n";
    EXPECT_GT(std::max(o.v, o.w), 1e-3) << name;
  }
}

TEST(DemLammpsCollision, HertzMindlinMatchesLammpsHertzHistory) {
  // Undamped (LAMMPS's gran/hertz/history scales its damping by a, Tsuji's by sqrt(a): only the
  // elastic laws are the same), so the normal force, Mindlin's tangential stiffness 8 G* a and
  // the Coulomb limit are compared. sandflow keeps the spring's length when it rotates it into
  // the tangent plane, LAMMPS projects it: the two differ by the square of the normal's
  // rotation over a step, as the linear law's do (1e-10 to 2e-9, DemLammpsCollision above).
  expect_matches("hertz_", ContactModel::hertz_mindlin, 1e-7);
}
