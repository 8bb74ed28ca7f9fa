// The one staggered layout (field/layout.hpp) read by fluid and coupling alike:
//   - the fluid's own divergence vanishes for a field written at the layout's points, so the
//     layout is the fluid's;
//   - such a field, varying in x, y and z, and its pressure gradient and vorticity reach the
//     grains at second order;
//   - the averaging puts what a grain lattice carries where the grains are: the first moments of
//     the grains and of the grid's cell and face fields agree.
// A layout shifted by one cell in x or z breaks the first, turns the order of the second to one,
// and moves the moments of the third by a cell.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../convergence.hpp"
#include "coupling/averaging.hpp"
#include "coupling/interpolation.hpp"
#include "dem/particles.hpp"
#include "field/layout.hpp"
#include "fluid/boundary.hpp"
#include "fluid/flow_solver.hpp"

using namespace sandflow;
using field::Field;
using field::Loc;

namespace {

constexpr real lx = 0.8, ly = 0.5, lz = 0.6;
constexpr real a = 2 * pi / lx, b = 2 * pi / lz;

// A velocity field without divergence, varying in x, y and z, zero on the no-slip bottom and
// without normal velocity at either wall: u = cos(ax) sin(bz) h(y), w = -(a/b) sin(ax) cos(bz)
// h(y), plus (for `with_v`) the pair v = s(y) cos(ax) cos(bz), u += -s'(y) sin(ax) cos(bz) / a.
real h(real y) { return std::sin(0.5 * pi * y / ly); }
real s(real y) { return std::sin(pi * y / ly); }
real ds(real y) { return pi / ly * std::cos(pi * y / ly); }
real u_exact(Vec3 r, bool with_v) {
  return std::cos(a * r.x) * std::sin(b * r.z) * h(r.y) -
         (with_v ? ds(r.y) * std::sin(a * r.x) * std::cos(b * r.z) / a : 0.0);
}
real v_exact(Vec3 r, bool with_v) {
  return with_v ? s(r.y) * std::cos(a * r.x) * std::cos(b * r.z) : 0.0;
}
real w_exact(Vec3 r) { return -(a / b) * std::sin(a * r.x) * std::cos(b * r.z) * h(r.y); }
real p_exact(Vec3 r) { return std::sin(a * r.x + 0.4) * std::cos(b * r.z) * std::cos(2 * r.y); }

template <class F>
void fill_interior(const grid::Grid& g, Field& f, F value) {
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) f(i, j, k) = value(field::position(g, f.loc(), i, j, k));
}

void fill_velocity(const grid::Grid& g, fluid::FlowSolver& s, bool with_v) {
  fill_interior(g, s.u, [&](Vec3 r) { return u_exact(r, with_v); });
  fill_interior(g, s.v, [&](Vec3 r) { return v_exact(r, with_v); });
  fill_interior(g, s.w, w_exact);
  fluid::fill_velocity_halo(s.u, s.v, s.w, s.params().walls);
}

fluid::FlowParams params() {
  fluid::FlowParams p;
  p.walls = {fluid::Wall::no_slip, fluid::Wall::free_slip};
  p.sgs.model = fluid::SgsModel::none;
  p.forcing = fluid::Forcing::pressure_gradient;
  return p;
}

}  // namespace

// The fluid's divergence (a(i) - a(i-1), FlowSolver::max_divergence) of u and w sampled at the
// layout's points: with nx = nz the difference quotients of cos(ax) and cos(bz) carry the same
// factor sin(a dx / 2) / (a dx / 2), so the sum cancels to round-off (1e-13 of terms a ~ 8).
// Sampled a cell off in x or z it is of the size of the terms, 1 to 10.
TEST(Layout, FluidDivergenceVanishesAtTheLayoutsPoints) {
  const grid::Grid g(16, 12, 16, lx, ly, lz, grid::Stretch::tanh_bottom, 1.5);
  fluid::FlowSolver s(g, params());
  fill_velocity(g, s, false);
  EXPECT_LT(s.max_divergence(), 1e-12);
}

// What a grain reads: U, grad p and the vorticity of the fields above (v included), at 2000
// points away from the walls (whose one-sided vorticity is first order: interpolation_test),
// against the exact values. Trilinear interpolation and the centred differences are second
// order: the rms error's observed order 1.8-2.2 over two halvings. A field read a cell off errs
// by its slope times dx: first order.
TEST(Layout, GrainsReadTheFluidAtSecondOrder) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<real> X(0, lx), Y(0.2 * ly, 0.8 * ly), Z(0, lz);
  dem::Particles grains;
  for (int n = 0; n < 2000; ++n)
    grains.add(n, dem::Kind::mobile, 0, 1e-4, 2500, {X(rng), Y(rng), Z(rng)});
  // Exact values at the grains: velocity, gradient of p, vorticity.
  const auto exact = [&](int q, Vec3 r) {
    const real e = 1e-5;  // central differences of the exact fields: error 1e-10
    const auto d = [&](auto f, Vec3 dr) { return (f(r + dr * e) - f(r - dr * e)) / (2 * e); };
    const auto u = [](Vec3 x) { return u_exact(x, true); };
    const auto v = [](Vec3 x) { return v_exact(x, true); };
    const Vec3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
    switch (q) {
      case 0: return u(r);
      case 1: return v(r);
      case 2: return w_exact(r);
      case 3: return d(p_exact, ex);
      case 4: return d(p_exact, ey);
      case 5: return d(p_exact, ez);
      case 6: return d(w_exact, ey) - d(v, ez);
      case 7: return d(u, ez) - d(w_exact, ex);
      default: return d(v, ex) - d(u, ey);
    }
  };
  std::vector<real> errs[9];
  for (int n : {16, 32, 64}) {
    const grid::Grid g(n, n, n, lx, ly, lz, grid::Stretch::tanh_bottom, 1.5);
    fluid::FlowSolver s(g, params());
    fill_velocity(g, s, true);
    fill_interior(g, s.p, p_exact);
    fluid::fill_scalar_halo(s.p, s.params().walls, false);
    Field gpx(n, n, n, Loc::face_x), gpy(n, n, n, Loc::face_y), gpz(n, n, n, Loc::face_z);
    Field ox(n, n, n, Loc::cell), oy(n, n, n, Loc::cell), oz(n, n, n, Loc::cell);
    coupling::pressure_gradient(g, s.p, {}, gpx, gpy, gpz);
    coupling::vorticity(g, s.u, s.v, s.w, ox, oy, oz);
    coupling::FluidAtGrains at;
    coupling::interpolate_to_grains(g, {s.u, s.v, s.w, s.eps_f, gpx, gpy, gpz, ox, oy, oz},
                                    grains, at);
    const std::vector<real>* got[9] = {&at.ux, &at.uy, &at.uz, &at.gpx, &at.gpy,
                                       &at.gpz, &at.ox, &at.oy, &at.oz};
    for (int q = 0; q < 9; ++q) {
      real sq = 0;
      for (std::size_t m = 0; m < grains.size(); ++m) {
        const real e = (*got[q])[m] - exact(q, {grains.x[m], grains.y[m], grains.z[m]});
        sq += e * e;
      }
      errs[q].push_back(std::sqrt(sq / static_cast<real>(grains.size())));
    }
  }
  for (int q = 0; q < 9; ++q) {
    SCOPED_TRACE("field " + std::to_string(q) + " (u v w, grad p, vorticity)");
    test::expect_order(errs[q], 1.8, 2.2);
  }
}

// A lattice of grains, one at the centre of each cell of a block away from the walls and the
// periodic ends, each carrying q = 1 + 0.5 i' + 0.3 k' - 0.2 j' (varying in x, y and z), averaged
// to the cells and to each kind of face: sum V f = sum q (conservation) and sum V f r = sum q r,
// the first moments, with r the layout's points. Deposit, smoothing and cells -> faces each keep
// the first moment (a grain on its cell centre; a symmetric diffusion stencil; a face the mean
// of the cells either side of it), up to the kernel's tails across the periodic ends and at the
// walls: the kernel of 8 backward-Euler steps falls by about 0.03 a cell (bandwidth one cell),
// so 13 cells away it is below 1e-16 of the block, and 1e-12 of the moment is round-off. A
// field a cell off moves its moment by dx, 1/16 of the mean position here.
TEST(Layout, AveragingKeepsTheGrainsFirstMoments) {
  const grid::Grid g(32, 32, 32, lx, ly, lz, grid::Stretch::tanh_bottom, 1.0);
  std::vector<real> x, y, z, q;
  for (int k = 13; k < 19; ++k)
    for (int j = 13; j < 19; ++j)
      for (int i = 13; i < 19; ++i) {
        const Vec3 r = field::position(g, Loc::cell, i, j, k);
        x.push_back(r.x), y.push_back(r.y), z.push_back(r.z);
        q.push_back(1 + 0.5 * (i - 13) + 0.3 * (k - 13) - 0.2 * (j - 13));
      }
  real m0 = 0;
  Vec3 m1{};
  for (std::size_t n = 0; n < q.size(); ++n) {
    m0 += q[n];
    m1 += Vec3{x[n], y[n], z[n]} * q[n];
  }
  coupling::CellSort sort;
  sort.build(g, x, y, z);
  coupling::Smoother sm(g, {g.dx, g.dyf(16), 8});
  Field scratch(g.nx, g.ny, g.nz, Loc::cell);
  for (Loc loc : {Loc::cell, Loc::face_x, Loc::face_y, Loc::face_z}) {
    SCOPED_TRACE("location " + std::to_string(static_cast<int>(loc)));
    Field f(g.nx, g.ny, g.nz, loc);
    if (loc == Loc::cell)
      coupling::grains_to_cells(g, sort, sm, q, f);
    else
      coupling::grains_to_faces(g, sort, sm, q, scratch, f);
    real f0 = 0;
    Vec3 f1{};
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const real vol = loc == Loc::cell ? g.dx * g.dyf(j) * g.dz
                                            : coupling::face_volume(g, loc, j);
          f0 += vol * f(i, j, k);
          f1 += field::position(g, loc, i, j, k) * (vol * f(i, j, k));
        }
    EXPECT_NEAR(f0, m0, 1e-12 * m0);
    EXPECT_NEAR(f1.x, m1.x, 1e-12 * m1.x);
    EXPECT_NEAR(f1.y, m1.y, 1e-12 * m1.y);
    EXPECT_NEAR(f1.z, m1.z, 1e-12 * m1.z);
  }
}
