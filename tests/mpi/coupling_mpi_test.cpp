// The grain-fluid coupling on the z slabs of the ranks against the same coupling on one rank:
// the averaging chain (deposit with its reverse halo exchange, the distributed smoother, cells
// <-> faces across the slab ends, the adjoint back to the grains), the interpolation to grains
// near the slab ends and across the domain's periodic end, and a few frozen-bed coupled steps.
//
// Every rank builds the same deterministic grain set and keeps the grains its slab owns: those
// whose z lies in it, and grains placed deliberately just outside its ends (up to 0.3 dz, below
// z = 0 on the first rank and above lz on the last), as the DEM leaves its own grains between two
// re-decompositions. The one-rank reference, on Comm::self() inside the
// same program, holds every grain, in the same order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cases/coupled_step.hpp"
#include "core/comm.hpp"
#include "coupling/averaging.hpp"
#include "coupling/interpolation.hpp"
#include "dem/system.hpp"
#include "field/decomposition.hpp"
#include "field/layout.hpp"
#include "fluid/boundary.hpp"
#include "fluid/flow_solver.hpp"
#include "grid/grid.hpp"
#include "mpi_util.hpp"

namespace sandflow {
namespace {

using field::Field;
using field::Loc;
using mpi_test::difference;
using mpi_test::hash_value;

const Comm& world() { return Comm::world(); }

// A grain set: positions, a value, a velocity, and the rank that owns each grain.
struct Grains {
  std::vector<real> x, y, z, q, vx, vy, vz;
  std::vector<int> owner;
  std::size_t size() const { return x.size(); }
  void add(real xi, real yi, real zi, real qi, Vec3 v, int r) {
    x.push_back(xi), y.push_back(yi), z.push_back(zi), q.push_back(qi);
    vx.push_back(v.x), vy.push_back(v.y), vz.push_back(v.z);
    owner.push_back(r);
  }
  /// The grains of rank r, in the set's order, and their indices in the set.
  Grains of(int r, std::vector<std::size_t>& index) const {
    Grains s;
    index.clear();
    for (std::size_t m = 0; m < size(); ++m)
      if (owner[m] == r) {
        s.add(x[m], y[m], z[m], q[m], {vx[m], vy[m], vz[m]}, r);
        index.push_back(m);
      }
    return s;
  }
};

// `n` grains spread over the domain, each owned by the rank whose slab holds it, and `edge`
// grains per slab end within 0.3 dz outside it (owned by that slab's rank), y in [y_lo, y_hi].
Grains grain_set(const grid::Grid& g, const field::Decomposition& dec, int n, int edge,
                 real y_lo, real y_hi, std::uint64_t seed) {
  Grains s;
  std::uint64_t h = 0;
  const auto u = [&] { return 0.5 * (hash_value(seed, h++) + 1); };  // [0, 1)
  const auto value = [&] { return 1 + 0.5 * hash_value(seed, h++); };
  const auto velocity = [&] {
    const real a = hash_value(seed, h++), b = hash_value(seed, h++), c = hash_value(seed, h++);
    return Vec3{0.05 * a, 0.05 * b, 0.05 * c};
  };
  const int p = dec.comm().size();
  const auto rank_of = [&](real z) {
    const int k = static_cast<int>(std::floor(z * g.dzi));
    int r = 0;
    while (r + 1 < p && dec.k0_of(r + 1) <= k) ++r;
    return r;
  };
  for (int m = 0; m < n; ++m) {
    const real x = u() * g.lx, y = y_lo + u() * (y_hi - y_lo), z = u() * g.lz;
    s.add(x, y, z, value(), velocity(), rank_of(z));
  }
  for (int r = 0; r < p; ++r) {
    const real bottom = dec.k0_of(r) * g.dz, top = (dec.k0_of(r) + dec.nz_of(r)) * g.dz;
    for (int m = 0; m < edge; ++m) {
      const real x = u() * g.lx, y = y_lo + u() * (y_hi - y_lo), d = (0.02 + 0.28 * u()) * g.dz;
      s.add(x, y, bottom - d, value(), velocity(), r);
      s.add(u() * g.lx, y_lo + u() * (y_hi - y_lo), top + d, value(), velocity(), r);
    }
  }
  return s;
}

// The same interior on the whole-domain field and on this rank's slab of it.
template <class F>
void fill_both(const grid::Grid& g, Field& whole, Field& slab, int k0, F f) {
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        whole(i, j, k) = f(i, j, k);
        if (k >= k0 && k < k0 + slab.nz()) slab(i, j, k - k0) = whole(i, j, k);
      }
}

// max over a rank's grains of |slab value - whole value of the same grain|, and the largest
// |whole value|, reduced over the ranks.
mpi_test::Difference grain_difference(const std::vector<real>& slab,
                                      const std::vector<std::size_t>& index,
                                      const std::vector<real>& whole) {
  mpi_test::Difference d;
  for (std::size_t m = 0; m < index.size(); ++m)
    d.diff = std::max(d.diff, std::abs(slab[m] - whole[index[m]]));
  for (real v : whole) d.scale = std::max(d.scale, std::abs(v));
  d.diff = world().max(d.diff);
  return d;
}

// A stretched channel grid with walls and an all-periodic box; nz 9 gives slabs of 5 + 4 and
// 3 + 3 + 3 planes.
std::vector<grid::Grid> test_grids() {
  return {grid::Grid(12, 14, 9, 0.012, 0.01, 0.009, grid::Stretch::tanh_bottom, 2.0),
          grid::Grid(10, 8, 9, 0.010, 0.008, 0.009, grid::Stretch::uniform, 0.0, true)};
}

TEST(DecomposedCoupling, AveragingChainEqualsOneRank) {
  // Against one rank the chain differs in the order of additions only: a cell at a slab end
  // sums its own rank's grains, then adds the neighbour's sum (one rank sums them all in one
  // go), a relative 1e-16 per cell; the distributed smoother differs from the serial one by
  // round-off of the FFTs (4e-16 relative, tests/mpi/fluid_mpi_test.cpp); cells <-> faces are
  // pointwise. Measured on 2 and 3 ranks: at most 5e-16 relative to the field's largest value,
  // cells, faces and grains alike.
  // 1e-12 allows for other FFTW builds; a deposit that loses the grains of the halo planes, or
  // a face reading the slab's own plane instead of the halo, errs by 1e-2 and more.
  for (const grid::Grid& g : test_grids()) {
    const std::string name = g.periodic_y ? "periodic box" : "channel";
    auto dec = std::make_shared<field::Decomposition>(world(), g.nz);
    const grid::Grid gs = g.slab(dec->k0(), dec->nz());
    const Grains all = grain_set(g, *dec, 1500, 12, 0, g.ly, 41);
    std::vector<std::size_t> index;
    const Grains mine = all.of(world().rank(), index);
    coupling::CellSort s1, sn;
    s1.build(g, all.x, all.y, all.z);
    sn.build(gs, mine.x, mine.y, mine.z);
    const coupling::SmoothingParams sp{2 * g.dx, 1.5 * g.dx, 4};
    coupling::Smoother sm1(g, sp), smn(gs, sp, dec);

    // D S: the cells, and the integral sum V c, the sum of the grains' values on every split.
    Field c1(g.nx, g.ny, g.nz, Loc::cell), cn(gs.nx, gs.ny, gs.nz, Loc::cell, dec);
    coupling::grains_to_cells(g, s1, sm1, all.q, c1);
    coupling::grains_to_cells(gs, sn, smn, mine.q, cn);
    const auto dc = difference(world(), cn, dec->k0(), c1);
    EXPECT_GT(dc.scale, 0.0);
    EXPECT_LE(dc.relative(), 1e-12) << name << ": cells differ by " << dc.diff;
    real total = 0, integral = 0;
    for (real q : all.q) total += q;
    for (int k = 0; k < gs.nz; ++k)
      for (int j = 0; j < gs.ny; ++j)
        for (int i = 0; i < gs.nx; ++i) integral += gs.dx * gs.dyf(j) * gs.dz * cn(i, j, k);
    integral = world().sum(integral);
    // Round-off of sums over 1,800 grains and 1,500 cells: 1e-13 relative (measured 1.5e-15).
    EXPECT_NEAR(integral, total, 1e-13 * total) << name;

    // P S D: each face direction (z faces read the cells below across the slab end).
    for (Loc loc : {Loc::face_x, Loc::face_y, Loc::face_z}) {
      Field f1(g.nx, g.ny, g.nz, loc), fn(gs.nx, gs.ny, gs.nz, loc, dec);
      Field scratch1(g.nx, g.ny, g.nz, Loc::cell), scratchn(gs.nx, gs.ny, gs.nz, Loc::cell, dec);
      coupling::grains_to_faces(g, s1, sm1, all.q, scratch1, f1);
      coupling::grains_to_faces(gs, sn, smn, mine.q, scratchn, fn);
      const auto df = difference(world(), fn, dec->k0(), f1);
      EXPECT_LE(df.relative(), 1e-12) << name << ", faces " << static_cast<int>(loc) << ": "
                                      << df.diff << " of " << df.scale;
    }

    // D^T S P^T: a random face field back to the grains (z: the faces above, across the slab
    // end; grains of the halo planes read the neighbours' cells).
    for (Loc loc : {Loc::face_x, Loc::face_y, Loc::face_z}) {
      Field q1(g.nx, g.ny, g.nz, loc), qn(gs.nx, gs.ny, gs.nz, loc, dec);
      fill_both(g, q1, qn, dec->k0(), [&](int i, int j, int k) {
        return hash_value(59 + static_cast<int>(loc), (static_cast<std::uint64_t>(k) * g.ny + j) * g.nx + i);
      });
      fluid::fill_periodic_xz(qn);
      Field scratch1(g.nx, g.ny, g.nz, Loc::cell), scratchn(gs.nx, gs.ny, gs.nz, Loc::cell, dec);
      std::vector<real> back1, backn;
      coupling::faces_to_grains(g, s1, sm1, q1, scratch1, back1);
      coupling::faces_to_grains(gs, sn, smn, qn, scratchn, backn);
      ASSERT_EQ(backn.size(), mine.size());
      const auto db = grain_difference(backn, index, back1);
      EXPECT_GT(db.scale, 0.0);
      EXPECT_LE(db.relative(), 1e-12) << name << ", back from faces " << static_cast<int>(loc)
                                      << ": " << db.diff << " of " << db.scale;
    }
  }
}

// Analytic fields, smooth and periodic in z, at each field's own sample points: the same
// values on the whole domain and on the slab.
real analytic(int n, real x, real y, real z, const grid::Grid& g) {
  const real two_pi = 2 * pi;
  return (1 + n) * std::sin(two_pi * z / g.lz + 0.3 * n) * std::cos(two_pi * x / g.lx) +
         y / g.ly * std::cos(two_pi * 2 * z / g.lz) + 0.1 * n;
}

TEST(DecomposedCoupling, InterpolationToGrainsEqualsOneRank) {
  // The slab reads the same samples with the same weights as the whole domain (the z bracket's
  // weight is the same bits: coupling/interpolation.cpp), so each grain's values are the
  // one-rank values exactly, for grains inside the slab, in its halo planes, below its lowest
  // face (z faces: the neighbour's second plane from the top) and across the periodic end (below z = 0 on the
  // first rank, above lz on the last). Any wrong plane errs by the field's variation over a
  // cell, 1e-1 here.
  const grid::Grid g = test_grids()[0];
  auto dec = std::make_shared<field::Decomposition>(world(), g.nz);
  const grid::Grid gs = g.slab(dec->k0(), dec->nz());
  const Loc locs[10] = {Loc::face_x, Loc::face_y, Loc::face_z, Loc::cell, Loc::face_x,
                        Loc::face_y, Loc::face_z, Loc::cell,   Loc::cell,  Loc::cell};
  std::vector<Field> whole, slab;
  for (int n = 0; n < 10; ++n) {
    whole.emplace_back(g.nx, g.ny, g.nz, locs[n]);
    slab.emplace_back(gs.nx, gs.ny, gs.nz, locs[n], dec);
    const auto at = [&](int i, int j, int k) {
      const Vec3 r = field::position(g, locs[n], i, j, k);
      return analytic(n, r.x, r.y, r.z, g);
    };
    // The y ghost rows too (the interpolation reads them near the walls).
    const int j_end = locs[n] == Loc::face_y ? g.ny - 1 : g.ny;
    for (int k = 0; k < g.nz; ++k)
      for (int j = -1; j <= j_end; ++j)
        for (int i = 0; i < g.nx; ++i) {
          whole[n](i, j, k) = at(i, j, k);
          if (k >= dec->k0() && k < dec->k0() + dec->nz()) slab[n](i, j, k - dec->k0()) = whole[n](i, j, k);
        }
    fluid::fill_periodic_xz(whole[n]);
    fluid::fill_periodic_xz(slab[n]);
  }
  const Grains all = grain_set(g, *dec, 400, 20, 0.05 * g.ly, 0.95 * g.ly, 43);
  std::vector<std::size_t> index;
  const Grains mine = all.of(world().rank(), index);
  const auto particles = [](const Grains& s) {
    dem::Particles p;
    for (std::size_t m = 0; m < s.size(); ++m)
      p.add(static_cast<std::int64_t>(m), dem::Kind::mobile, 0, 1e-4, 2500, {s.x[m], s.y[m], s.z[m]});
    return p;
  };
  const dem::Particles p1 = particles(all), pn = particles(mine);
  const auto fields = [](const std::vector<Field>& f) {
    return coupling::FluidFields{f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9]};
  };
  coupling::FluidAtGrains at1, atn;
  coupling::interpolate_to_grains(g, fields(whole), p1, at1);
  coupling::interpolate_to_grains(gs, fields(slab), pn, atn);
  const std::vector<real>* out1[10] = {&at1.ux, &at1.uy, &at1.uz, &at1.eps, &at1.gpx,
                                       &at1.gpy, &at1.gpz, &at1.ox, &at1.oy, &at1.oz};
  const std::vector<real>* outn[10] = {&atn.ux, &atn.uy, &atn.uz, &atn.eps, &atn.gpx,
                                       &atn.gpy, &atn.gpz, &atn.ox, &atn.oy, &atn.oz};
  for (int n = 0; n < 10; ++n) {
    const auto d = grain_difference(*outn[n], index, *out1[n]);
    EXPECT_GT(d.scale, 0.5) << "field " << n;
    EXPECT_EQ(d.diff, 0.0) << "field " << n << " (" << static_cast<int>(locs[n]) << ")";
  }
}

// A frozen bed in a sheared channel: the bed's grains fixed, a loose suspension above, every
// force term on, the drag implicit.
constexpr real d_p = 0.5e-3, rho_s = 2500, rho_f = 1000;

struct Coupled {
  grid::Grid g;
  fluid::FlowSolver flow;
  dem::System dem;
  cases::CouplingParams prm;
  /// `id`: each grain's index in the whole set.
  Coupled(const grid::Grid& whole, const Comm& comm, const Grains& grains,
          const std::vector<std::size_t>& id)
      : g(whole), flow(whole, params(), comm) {
    dem::Material m;
    m.density = rho_s;
    dem.materials().add(m);
    dem::Domain d;
    d.lo = {0, 0, 0};
    d.hi = {whole.lx, whole.ly, whole.lz};
    d.wall_bottom = d.wall_top = true;
    dem.set_domain(d);
    dem.set_dt(1e-6);
    // step(false) does not step the DEM: the grains are set, not initialised (which would wrap
    // the ones outside the domain's ends).
    for (std::size_t m = 0; m < grains.size(); ++m)
      dem.particles().add(static_cast<std::int64_t>(id[m]),
                          grains.y[m] < 0.25 * whole.ly ? dem::Kind::fixed : dem::Kind::mobile, 0,
                          d_p / 2, rho_s, {grains.x[m], grains.y[m], grains.z[m]},
                          {grains.vx[m], grains.vy[m], grains.vz[m]});
    prm.bandwidth_h = 3 * d_p;
    prm.bandwidth_v = 2 * d_p;
    prm.smoothing_steps = 4;
    prm.forces.model_a = true;
  }
  static fluid::FlowParams params() {
    fluid::FlowParams f;
    f.nu = 1.5e-6;
    f.walls = {fluid::Wall::no_slip, fluid::Wall::free_slip};
    f.sgs.model = fluid::SgsModel::none;
    f.forcing = fluid::Forcing::bulk_velocity;
    f.u_bulk = 0.1;
    f.dt = 2e-4;
    return f;
  }
};

TEST(DecomposedCoupling, FrozenBedStepsEqualOneRank) {
  // Four coupled steps (averaging, interpolation, forces, reaction, implicit drag with its PCG
  // projection, the correction back to the grains). Against one rank: the averaging's and the
  // FFTs' round-off (above), the PCG's iterates through reductions in another order, amplified
  // little over four steps of a laminar flow. Measured on 2 and 3 ranks: at most 4.4e-14
  // relative (the pressure; velocities 2e-14, grain forces and torques 1.7e-14, the summed
  // exchanged force 4e-15 of its largest component, Newton's third law 4e-16). 1e-10 as for the fluid's own runs (tests/mpi/fluid_mpi_test.cpp);
  // a grain counted on two ranks, a sum left local or a halo read wrongly errs by 1e-3 and more.
  const grid::Grid g(8, 16, 9, 0.008, 0.008, 0.009, grid::Stretch::tanh_bottom, 1.5);
  auto dec_probe = std::make_shared<field::Decomposition>(world(), g.nz);
  const Grains all = grain_set(g, *dec_probe, 500, 8, d_p, g.ly - d_p, 47);
  std::vector<std::size_t> index;
  const Grains mine = all.of(world().rank(), index);
  std::vector<std::size_t> every(all.size());
  for (std::size_t m = 0; m < all.size(); ++m) every[m] = m;
  Coupled one(g, Comm::self(), all, every), dist(g, world(), mine, index);
  ASSERT_EQ(dist.flow.grid().k0, dec_probe->k0());
  // The same initial shear flow with a spanwise wave (it crosses the slab ends), projected.
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        one.flow.u(i, j, k) = 0.15 * g.yc(j) / g.ly + 0.02 * std::sin(2 * pi * g.zc(k) / g.lz + i);
        one.flow.w(i, j, k) = 0.01 * std::cos(2 * pi * g.xc(i) / g.lx + 3 * k);
      }
  for (auto [a, b] : {std::pair{&one.flow.u, &dist.flow.u}, {&one.flow.w, &dist.flow.w}})
    dist.flow.scatter(a->values(), *b);
  one.flow.project_initial();
  dist.flow.project_initial();
  cases::CoupledStep s1(one.flow.grid(), one.flow, one.dem, one.prm, rho_f);
  cases::CoupledStep sn(dist.flow.grid(), dist.flow, dist.dem, dist.prm, rho_f);
  for (int step = 0; step < 4; ++step) {
    s1.step(false);
    sn.step(false);
  }
  const std::pair<const char*, std::pair<const Field*, const Field*>> fields[] = {
      {"u", {&dist.flow.u, &one.flow.u}},         {"v", {&dist.flow.v, &one.flow.v}},
      {"w", {&dist.flow.w, &one.flow.w}},         {"p", {&dist.flow.p, &one.flow.p}},
      {"eps_s", {&sn.eps_s(), &s1.eps_s()}},      {"div_src", {&dist.flow.div_src, &one.flow.div_src}},
      {"fx", {&dist.flow.fx, &one.flow.fx}},      {"fy", {&dist.flow.fy, &one.flow.fy}},
      {"fz", {&dist.flow.fz, &one.flow.fz}},      {"bz", {&dist.flow.bz, &one.flow.bz}}};
  for (const auto& [name, f] : fields) {
    const auto d = difference(world(), *f.first, dist.flow.grid().k0, *f.second);
    EXPECT_GT(d.scale, 0.0) << name;
    EXPECT_LE(d.relative(), 1e-10) << "field " << name << " differs by " << d.diff
                                   << " (largest value " << d.scale << ")";
  }
  const dem::Particles &p1 = one.dem.particles(), &pn = dist.dem.particles();
  ASSERT_EQ(pn.size(), mine.size());
  for (std::size_t m = 0; m < pn.size(); ++m) ASSERT_EQ(pn.id[m], static_cast<std::int64_t>(index[m]));
  const std::pair<const char*, std::pair<const std::vector<real>*, const std::vector<real>*>>
      forces[] = {{"fex", {&pn.fex, &p1.fex}}, {"fey", {&pn.fey, &p1.fey}},
                  {"fez", {&pn.fez, &p1.fez}}, {"tex", {&pn.tex, &p1.tex}},
                  {"tey", {&pn.tey, &p1.tey}}, {"tez", {&pn.tez, &p1.tez}}};
  for (const auto& [name, f] : forces) {
    const auto d = grain_difference(*f.first, index, *f.second);
    EXPECT_GT(d.scale, 0.0) << name;
    EXPECT_LE(d.relative(), 1e-10) << "grain force " << name << " differs by " << d.diff
                                   << " (largest value " << d.scale << ")";
  }
  // The exchanged force, summed over every rank, and Newton's third law across them.
  const Vec3 a1 = s1.force_on_grains(), an = sn.force_on_grains(), bn = sn.force_on_fluid();
  const real scale = std::max({std::abs(a1.x), std::abs(a1.y), std::abs(a1.z)});
  ASSERT_GT(scale, 0.0);
  for (auto [x1, xn, yn] : {std::tuple{a1.x, an.x, bn.x}, {a1.y, an.y, bn.y}, {a1.z, an.z, bn.z}}) {
    EXPECT_NEAR(xn, x1, 1e-10 * scale);
    EXPECT_NEAR(xn + yn, 0.0, 1e-12 * scale);
  }
}

}  // namespace
}  // namespace sandflow
