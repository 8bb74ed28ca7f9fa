// Thread-count independence and bit-for-bit restart of the DEM state.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <tuple>

#include "config/config.hpp"
#include "dem_fixtures.hpp"
#include "dem/pair_kernel.hpp"
#include "io/checkpoint.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

// The falling bed's [dem], [material] and [domain], read as the application reads them. k_t is
// left to its default 2/7 k_n, a value that no short decimal holds.
const char* const falling_bed_config = R"([dem]
dt = 1e-6
sort_interval = 50
[material]
k_n = 200.0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.005, 0.015, 0.005]
periodic_x = true
periodic_z = true
)";

// 1200 grains dropped from a jittered lattice onto a fixed layer and a bottom wall, periodic in
// x and z (10 x 30 x 10 grain diameters): collisions, contacts with fixed grains and the wall,
// rebuilds and re-sorts.
void add_falling_bed_grains(Particles& p) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(-0.1, 0.1);
  long id = 0;
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 10; ++k)
      p.add(id++, Kind::fixed, 0, r_p, 2500, {(i + 0.5) * d_p, r_p, (k + 0.5) * d_p});
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 10; ++i)
      for (int k = 0; k < 10; ++k)
        p.add(id++, Kind::mobile, 0, r_p, 2500,
              {(i + 0.5 + u(rng)) * d_p, (1.5 + 1.02 * j + u(rng)) * d_p, (k + 0.5 + u(rng)) * d_p},
              {2 * u(rng), 2 * u(rng), 2 * u(rng)});
}

void falling_bed(System& s, Config& cfg) {
  s.set_from_config(cfg);
  add_falling_bed_grains(s.particles());
}

void falling_bed(System& s) {
  Config cfg = Config::from_string(falling_bed_config, "case.toml");
  falling_bed(s, cfg);
}

}  // namespace

TEST(DemDeterminism, OneAndTwoThreadsGiveIdenticalResults) {
  // Each grain sums its own row in row order, whichever thread runs it, so the result is
  // exactly (bit for bit) independent of the thread count.
  System a, b;
  falling_bed(a);
  falling_bed(b);
  a.set_threads(1);
  b.set_threads(2);
  a.set_skin(0.02);  // a thin skin: several rebuilds and re-sorts within the few steps
  b.set_skin(0.02);
  a.init();
  b.init();
  a.run(150);
  b.run(150);
  EXPECT_GT(a.rebuilds(), 2);
  EXPECT_GT(a.contacts(), 100u);
  EXPECT_EQ(a.contacts(), b.contacts());
  expect_identical(a.particles(), b.particles());
}

TEST(DemDeterminism, RunOfNStepsIsNCallsOfStep) {
  // Inside run() the grains advance in the kernel's records, the closing half kick of one step
  // fused with the opening one of the next, chunk by chunk after the forces; step() is run(1),
  // which kicks, drifts and closes in the structure of arrays. Same operations, same order:
  // the two must agree to the bit, with rebuilds, re-sorts, walls and rolling springs, on one
  // thread and on two (1200 grains: several kernel chunks per step).
  for (const bool rolling : {false, true})
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(::testing::Message() << "rolling " << rolling << ", threads " << threads);
      std::string text = falling_bed_config;
      if (rolling) text.replace(text.find("k_n = 200.0"), 11, "k_n = 200.0\nrolling_friction = 0.2");
      System together, apart;
      for (System* s : {&together, &apart}) {
        Config c = Config::from_string(text, "case.toml");
        falling_bed(*s, c);
        s->set_skin(0.02);
        s->set_threads(threads);
        s->init();
      }
      const long N = 300;
      together.run(N);
      for (long n = 0; n < N; ++n) apart.step();
      EXPECT_GT(together.rebuilds(), 2);
      EXPECT_EQ(together.rebuilds(), apart.rebuilds());
      EXPECT_EQ(together.contacts(), apart.contacts());
      expect_identical(together.particles(), apart.particles());
    }
}

TEST(DemDeterminism, RestartIsBitForBit) {
  // 2N steps in one go versus N steps, save, load into a fresh System, N steps: identical. The
  // fresh System is set up as `sandflow restart` sets it up: from the resolved config that the
  // first run wrote to its run directory (config.toml), not from the original text, so every
  // value (defaults such as k_t = 2/7 k_n included) must survive that round trip exactly.
  // Also with rolling resistance (the rolling springs saved and restored with the tangential).
  for (const bool rolling : {false, true}) {
  SCOPED_TRACE(::testing::Message() << "rolling resistance " << rolling);
  std::string text = falling_bed_config;
  if (rolling) text.replace(text.find("k_n = 200.0"), 11, "k_n = 200.0\nrolling_friction = 0.2");
  const long N = 1500;
  System full;
  {
    Config c = Config::from_string(text, "case.toml");
    falling_bed(full, c);
  }
  full.init();
  full.run(2 * N);
  EXPECT_EQ(full.rolling(), rolling);

  System first;
  Config cfg = Config::from_string(text, "case.toml");
  falling_bed(first, cfg);
  first.init();
  first.run(N);
  const auto path = std::filesystem::temp_directory_path() /
                    ("sandflow_dem_restart_" + std::to_string(::getpid()) + ".chk");
  {
    io::CheckpointWriter w;
    first.save(w);
    w.write(path);
  }
  Config resolved = Config::from_string(cfg.resolved_toml(), "config.toml");
  System second;
  second.set_from_config(resolved);
  second.load(io::CheckpointReader(path));
  std::filesystem::remove(path);
  EXPECT_EQ(second.step_count(), N);
  second.run(N);
  EXPECT_GT(full.rebuilds(), 2);
  EXPECT_EQ(second.rebuilds(), full.rebuilds());
  EXPECT_EQ(second.time(), full.time());
  expect_identical(full.particles(), second.particles());
  }
}

namespace {
// The falling bed; `materials` 2: every other mobile grain of a second, softer and rougher
// material (the kernel gathers per-pair coefficients). Masses: `spread`, the mobile grains'
// spread over +-20 %; `lone_heavier`, one more grain of density 2600 alone near the lid (it falls
// 1 um in 400 steps and touches nothing). Either makes the kernel derive eta_n from each pair's
// masses instead of the two values of equal grains.
enum class Masses { equal, spread, lone_heavier };
// model: hertz_mindlin gives the materials Young's moduli (5 and 3 MPa, the contact time of the
// linear springs') and Poisson's ratios. rolling: rolling resistance, mu_r 0.2 and 0.1.
void falling_bed_run(System& s, int threads, int materials, long steps,
                     Masses masses = Masses::equal, ContactModel model = ContactModel::clamped,
                     bool rolling = false) {
  falling_bed(s);
  const bool hertz = model == ContactModel::hertz_mindlin;
  {
    Material m = s.materials()[0];
    if (hertz) m.youngs_modulus = 5e6, m.poisson_ratio = 0.3;
    if (rolling) m.rolling_friction = 0.2;
    s.materials().clear();
    s.materials().add(m);
    DemParams prm = s.params();
    prm.contact_model = model;
    s.set_params(prm);
  }
  if (masses == Masses::spread) {
    Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.is_fixed(i)) {
        p.mass[i] *= 0.8 + 0.4 * static_cast<real>((i * 37) % 101) / 100;
        p.inertia[i] = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
      }
  }
  if (masses == Masses::lone_heavier)
    s.particles().add(100000, Kind::mobile, 0, r_p, 2600, {2.5e-3, 28 * d_p, 2.5e-3});
  if (materials == 2) {
    Material soft = paper_material(0.5, 0.6);
    soft.k_n = 120;
    soft.k_t = 40;
    if (hertz) soft.youngs_modulus = 3e6, soft.poisson_ratio = 0.2;
    if (rolling) soft.rolling_friction = 0.1, soft.rolling_damping = 0.5;
    s.materials().add(soft);
    Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.is_fixed(i) && i % 2 == 1) p.material[i] = 1;
  }
  s.set_skin(0.02);  // rebuilds and re-sorts within the steps
  s.set_threads(threads);
  s.init();
  s.run(steps);
}
}  // namespace

TEST(DemDeterminism, EveryInstructionSetGivesTheSameBits) {
  // Each lane performs the law's operations in one fixed order without fused multiply-add, and
  // each grain sums its row in row order whatever the vector width (the list's groups are as
  // wide as the vectors): the portable emulation, SSE4, AVX2 and AVX-512 must give identical
  // trajectories, with one material and with two (per-pair coefficients gathered).
  // Also with grains of unequal mass, whose eta_n the kernel derives from each pair's masses,
  // and under Hertz-Mindlin (stiffness and damping from each contact's overlap), with and
  // without rolling resistance.
  const auto targets = pair_pass_targets();
  ASSERT_FALSE(targets.empty());
  constexpr auto linear = ContactModel::clamped, hertz = ContactModel::hertz_mindlin;
  for (const auto& [materials, masses, model, rolling] :
       {std::tuple{1, Masses::equal, linear, false}, {2, Masses::equal, linear, false},
        {1, Masses::spread, linear, false}, {1, Masses::equal, hertz, false},
        {2, Masses::spread, hertz, false}, {1, Masses::equal, linear, true},
        {2, Masses::spread, hertz, true}}) {
    use_pair_pass_target(static_cast<int>(targets.size()) - 1);  // the last: the emulation
    System ref;
    falling_bed_run(ref, 1, materials, 400, masses, model, rolling);
    EXPECT_GT(ref.rebuilds(), 2);
    EXPECT_GT(ref.contacts(), 100u);
    for (std::size_t t = 0; t + 1 < targets.size(); ++t) {
      SCOPED_TRACE(::testing::Message() << materials << " materials, masses " << static_cast<int>(masses)
                                        << ", model " << static_cast<int>(model) << ", rolling " << rolling
                                        << ", " << targets[t] << " against " << targets.back());
      use_pair_pass_target(static_cast<int>(t));
      System vec;
      falling_bed_run(vec, 1, materials, 400, masses, model, rolling);
      EXPECT_EQ(vec.contacts(), ref.contacts());
      expect_identical(vec.particles(), ref.particles());
    }
  }
  use_pair_pass_target(-1);
  EXPECT_GE(targets.size(), 2u) << "only one instruction set compiled in: nothing compared";
}

TEST(DemDeterminism, EqualGrainsGiveTheBitsOfThePerPairMasses) {
  // With equal mobile grains the kernel takes eta_n from two values per material pair, computed
  // in the scalar order of the per-pair formula; one grain of another density anywhere in the box
  // sends every pair through the formula itself. That grain touches nothing, so the others must
  // keep their bits exactly.
  for (int materials : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << materials << " materials");
    System equal, mixed;
    falling_bed_run(equal, 1, materials, 400);
    falling_bed_run(mixed, 1, materials, 400, Masses::lone_heavier);
    const Particles& a = equal.particles();
    const Particles& b = mixed.particles();
    ASSERT_EQ(b.size(), a.size() + 1);
    EXPECT_GT(equal.contacts(), 100u);
    const std::size_t lone = index_of(b, 100000);
    ASSERT_LT(lone, b.size());
    EXPECT_EQ(b.fx[lone], 0) << "the lone grain must touch nothing";
    EXPECT_EQ(b.fz[lone], 0) << "the lone grain must touch nothing";
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t k = index_of(b, a.id[i]);
      ASSERT_LT(k, b.size());
      ASSERT_EQ(a.x[i], b.x[k]) << a.id[i];
      ASSERT_EQ(a.vy[i], b.vy[k]) << a.id[i];
      ASSERT_EQ(a.wz[i], b.wz[k]) << a.id[i];
      ASSERT_EQ(a.fy[i], b.fy[k]) << a.id[i];
      ASSERT_EQ(a.tx[i], b.tx[k]) << a.id[i];
    }
  }
}

TEST(DemDeterminism, NewtonsThirdLawHoldsToTheBit) {
  // Each grain of a pair evaluates the law from its own side (full list, no scatter): the two
  // forces must be exact opposites and the two torques equal (equal radii), every step, while
  // springs build up and some contacts slide. 300 isolated pairs at random orientations, overlaps,
  // velocities and spins, in a periodic box without gravity; the sign of a slip, a lost factor or
  // an order of operations that is not odd under i <-> j shows up as a difference of an ulp.
  // Run for equal grains and grains of unequal densities (eta_n from the pair's masses), under
  // the linear law and Hertz-Mindlin. With rolling resistance and no sliding friction the
  // torques are the rolling ones alone, and must be exact opposites.
  for (const auto& [mixed, hertz, rolling] :
       {std::tuple{false, false, false}, {true, false, false}, {false, true, false}, {true, true, false},
        {false, false, true}, {true, true, true}}) {
    SCOPED_TRACE(::testing::Message() << "mixed densities " << mixed << ", Hertz-Mindlin " << hertz
                                      << ", rolling resistance " << rolling);
    System s;
    Material mat = paper_material(0.3, rolling ? 0.0 : 0.4);
    if (hertz) mat.youngs_modulus = 5e6, mat.poisson_ratio = 0.3;
    if (rolling) mat.rolling_friction = 0.3;
    setup(s, mat, {0, 0, 0}, {60 * d_p, 60 * d_p, 60 * d_p}, true, true, false, false);
    if (hertz) {
      DemParams prm = s.params();
      prm.contact_model = ContactModel::hertz_mindlin;
      s.set_params(prm);
    }
    s.set_dt(5e-7);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<real> u(-1, 1);
    Particles& p = s.particles();
    long id = 0;
    for (int a = 0; a < 10; ++a)
      for (int b = 0; b < 10; ++b)
        for (int c = 0; c < 3; ++c) {
          const Vec3 centre{(a + 0.5) * 6 * d_p, (b + 0.5) * 6 * d_p, (c + 0.5) * 20 * d_p};
          Vec3 n{u(rng), u(rng), u(rng)};
          n = n * (1 / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z));
          const real half = 0.5 * d_p * (1 - 0.01 * (1 + u(rng)));  // overlap up to 2 % of d
          const Vec3 v{0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)};
          const real rho_a = mixed ? 2000 + 500 * (1 + u(rng)) : 2500;
          const real rho_b = mixed ? 2000 + 500 * (1 + u(rng)) : 2500;
          p.add(id++, Kind::mobile, 0, r_p, rho_a, centre + n * half, v);
          p.add(id++, Kind::mobile, 0, r_p, rho_b, centre - n * half, v * -1.0);
          p.wx[p.size() - 1] = 300 * u(rng);
          p.wz[p.size() - 2] = 300 * u(rng);
        }
    s.init();
    std::size_t checked = 0;
    for (int step = 0; step < 60; ++step) {
      s.step();
      std::vector<std::size_t> at(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) at[p.id[i]] = i;
      for (std::size_t k = 0; k < p.size(); k += 2) {
        const std::size_t i = at[k], j = at[k + 1];
        ASSERT_EQ(p.fx[i], -p.fx[j]);
        ASSERT_EQ(p.fy[i], -p.fy[j]);
        ASSERT_EQ(p.fz[i], -p.fz[j]);
        const real sign = rolling ? -1 : 1;
        ASSERT_EQ(p.tx[i], sign * p.tx[j]);
        ASSERT_EQ(p.ty[i], sign * p.ty[j]);
        ASSERT_EQ(p.tz[i], sign * p.tz[j]);
        checked += p.fx[i] != 0 && (!rolling || p.tx[i] != 0);
      }
    }
    EXPECT_GT(checked, 60u * 200u) << "most pairs should stay in contact";
  }
}
