// The momentum equation against a manufactured unsteady 3-D solution: every term of the
// volume-filtered equation (paper eq. 2, model B)
//   d(eps_f U)/dt + div(eps_f U U) = -grad p + eps_f div(2 (nu + nu_t) S) + f
// is exercised with a non-gradient convective term, a variable nu_t, a variable eps_f < 1 and
// a body force f that makes U_exact = a(t) U(x) a solution, on the stretched grid with a
// no-slip bottom and a free-slip top. The continuity source div_src = -div(eps_f U_exact)
// closes div(eps_f U) + div_src = 0, and p_exact = 0. The viscous term is the solver's
// (see ForceParts). Second order is checked in space (grid
// halvings at a time step far below the spatial error) and in time (variable steps alternating
// 1.4 dt and 0.6 dt, self-convergence on one grid).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "../convergence.hpp"
#include "fluid/flow_solver.hpp"

using namespace sandflow;
using field::Field;
using fluid::FlowSolver;
using fluid::Wall;

namespace {

constexpr real kw = 2 * pi, qy = pi / 2, nu = 0.01;
const fluid::Walls walls{Wall::no_slip, Wall::free_slip};

// The exact fields, chosen with the symmetries the ghost rules assume: U and nu_t odd about
// the no-slip wall y = 0 (zero there) and even about the free-slip top y = 1 (zero normal
// gradient), v zero on both walls, eps_f even about both (zero normal gradient).
real vel(int c, real x, real y, real z) {
  switch (c) {
    case 0: return std::sin(qy * y) * (1 + 0.3 * std::cos(kw * x) * std::sin(kw * z));
    case 1: return 0.3 * std::sin(pi * y) * std::sin(kw * x) * std::cos(kw * z);
    default: return 0.4 * std::sin(qy * y) * std::sin(kw * (x + z));
  }
}
real eps_exact(real x, real y, real z) {
  return 0.75 + 0.12 * std::cos(pi * y) * std::sin(kw * x) + 0.05 * std::cos(kw * z);
}
real nut_exact(real x, real y, real z) {
  return 0.02 * std::sin(qy * y) * (1 + 0.5 * std::sin(kw * x) * std::cos(kw * z));
}
// Amplitude a(t) and its derivative.
real amp(real t) { return 1 + 0.5 * std::sin(2 * t); }
real amp_dt(real t) { return std::cos(2 * t); }

using Point = std::array<real, 3>;
// d f / d x_dir, fourth-order central difference with h = 1e-3: truncation ~h^4 |f^(5)| / 30
// ~ 1e-10 and round-off ~1e-13 / h for these fields (nested twice: below 1e-8), five orders
// under the smallest discretisation error measured below (~1e-4).
real deriv(const std::function<real(const Point&)>& f, int dir, Point p) {
  constexpr real h = 1e-3;
  auto at = [&](real s) {
    Point q = p;
    q[dir] += s;
    return f(q);
  };
  return (8 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12 * h);
}

// Spatial parts of the body force for U_exact = a(t) U(x): with A = eps_f U_i,
// C = div(eps_f U_i U), D = eps_f div(nu grad U_i + 2 nu_t S(U)_i) the force is
// f_i = a' A + a^2 C - a D (nu_t frozen, not scaled with a: it is a prescribed field). The
// molecular stress is the solver's nu grad U: it differs from 2 nu S by nu grad(div U), which
// is zero in pure fluid but not here (div U = -U . grad eps_f / eps_f); a source built with
// 2 nu S leaves an error that does not converge (measured: order 1.2 in v for eps_f(y)).
struct ForceParts {
  real A, C, D;
};
ForceParts force_parts(int c, const Point& p) {
  auto grad = [](int i, int j, const Point& q) {  // d U_j / d x_i
    return deriv([j](const Point& r) { return vel(j, r[0], r[1], r[2]); }, i, q);
  };
  const real e = eps_exact(p[0], p[1], p[2]);
  real conv = 0, visc = 0;
  for (int j = 0; j < 3; ++j) {
    conv += deriv([c, j](const Point& r) {
      return eps_exact(r[0], r[1], r[2]) * vel(c, r[0], r[1], r[2]) * vel(j, r[0], r[1], r[2]);
    }, j, p);
    visc += deriv([c, j, &grad](const Point& r) {
      return nu * grad(j, c, r) + nut_exact(r[0], r[1], r[2]) * (grad(j, c, r) + grad(c, j, r));
    }, j, p);
  }
  return {e * vel(c, p[0], p[1], p[2]), conv, e * visc};
}

// Face positions of component c at index (i, j, k).
Point face(const grid::Grid& g, int c, int i, int j, int k) {
  return {c == 0 ? g.xf(i + 1) : g.xc(i), c == 1 ? g.yf(j + 1) : g.yc(j),
          c == 2 ? g.zf(k + 1) : g.zc(k)};
}

class Manufactured {
 public:
  explicit Manufactured(const grid::Grid& g) : g_(g), s_(g, params()), div_(g.nx, g.ny, g.nz, field::Loc::cell) {
    for (int c = 0; c < 3; ++c) parts_[c].resize(static_cast<std::size_t>(g.cells()));
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const Point pc{g.xc(i), g.yc(j), g.zc(k)};
          s_.eps_f(i, j, k) = eps_exact(pc[0], pc[1], pc[2]);
          s_.nut(i, j, k) = nut_exact(pc[0], pc[1], pc[2]);
          div_(i, j, k) = 0;
          for (int c = 0; c < 3; ++c)
            div_(i, j, k) += deriv([c](const Point& r) {
              return eps_exact(r[0], r[1], r[2]) * vel(c, r[0], r[1], r[2]);
            }, c, pc);
          for (int c = 0; c < 3; ++c)
            if (c != 1 || j < g.ny - 1) parts_[c][flat(i, j, k)] = force_parts(c, face(g, c, i, j, k));
        }
    fluid::fill_scalar_halo(s_.nut, walls, true);  // the rule the subgrid models' nu_t obeys
    set_exact(s_.u, 0, 0);
    set_exact(s_.v, 1, 0);
    set_exact(s_.w, 2, 0);
    set_sources(0, 0);
    s_.project_initial();
  }

  /// One step of dt from the present time: the force at the midpoint, the continuity source
  /// at the new time level.
  void step(real dt) {
    set_sources(s_.time() + 0.5 * dt, s_.time() + dt);
    s_.set_dt(dt);
    s_.step();
  }
  real time() const { return s_.time(); }
  const FlowSolver& solver() const { return s_; }

  /// RMS of component c's error against U_exact, relative to the RMS of U_exact.
  real error(int c) const {
    const Field& f = c == 0 ? s_.u : c == 1 ? s_.v : s_.w;
    const real a = amp(s_.time());
    real e2 = 0, u2 = 0;
    for (int k = 0; k < g_.nz; ++k)
      for (int j = 0; j < (c == 1 ? g_.ny - 1 : g_.ny); ++j)
        for (int i = 0; i < g_.nx; ++i) {
          const Point p = face(g_, c, i, j, k);
          const real ex = a * vel(c, p[0], p[1], p[2]);
          e2 += (f(i, j, k) - ex) * (f(i, j, k) - ex);
          u2 += ex * ex;
        }
    return std::sqrt(e2 / u2);
  }

 private:
  static fluid::FlowParams params() {
    fluid::FlowParams p;
    p.nu = nu;
    p.walls = walls;
    p.sgs.model = fluid::SgsModel::none;  // nu_t is the prescribed field, left untouched
    p.forcing = fluid::Forcing::pressure_gradient;
    p.f_fixed = 0;
    p.cfl_max = 2;
    return p;
  }
  std::size_t flat(int i, int j, int k) const {
    return static_cast<std::size_t>(i + g_.nx * (j + g_.ny * k));
  }
  void set_exact(Field& f, int c, real t) {
    for (int k = 0; k < g_.nz; ++k)
      for (int j = 0; j < g_.ny; ++j)
        for (int i = 0; i < g_.nx; ++i) {
          const Point p = face(g_, c, i, j, k);
          f(i, j, k) = c == 1 && j == g_.ny - 1 ? 0 : amp(t) * vel(c, p[0], p[1], p[2]);
        }
  }
  void set_sources(real t_force, real t_div) {
    const real a = amp(t_force), da = amp_dt(t_force), ad = amp(t_div);
    Field* f[3] = {&s_.fx, &s_.fy, &s_.fz};
    for (int k = 0; k < g_.nz; ++k)
      for (int j = 0; j < g_.ny; ++j)
        for (int i = 0; i < g_.nx; ++i) {
          for (int c = 0; c < 3; ++c) {
            const ForceParts& q = parts_[c][flat(i, j, k)];
            (*f[c])(i, j, k) = da * q.A + a * a * q.C - a * q.D;
          }
          s_.div_src(i, j, k) = -ad * div_(i, j, k);
        }
  }

  const grid::Grid& g_;
  FlowSolver s_;
  Field div_;
  std::array<std::vector<ForceParts>, 3> parts_;
};

grid::Grid mms_grid(int m) {
  return grid::Grid(8 * m, 12 * m, 8 * m, 1.0, 1.0, 1.0, grid::Stretch::tanh_bottom, 2.0);
}

}  // namespace

// Grids 8 x 12 x 8 to 32 x 48 x 32 (tanh_bottom, beta 2), t = 0 .. 0.1 with dt = 1e-3 on
// every grid (the time error, ~dt^2, is far below the spatial one). Each component's error
// must fall at second order (measured 1.99-2.00; errors 1.2e-2, 3.0e-3, 7.4e-4 in u): the
// band [1.8, 2.3] rejects the first order of a scheme missing
// a term or a factor (such errors do not converge at all) and of a first-order stencil.
TEST(MomentumManufactured, SecondOrderInSpaceOnStretchedGrid) {
  std::array<std::vector<real>, 3> err;
  for (int m : {1, 2, 4}) {
    const grid::Grid g = mms_grid(m);
    Manufactured mms(g);
    for (int n = 0; n < 100; ++n) mms.step(1e-3);
    for (int c = 0; c < 3; ++c) err[c].push_back(mms.error(c));
  }
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE("component " + std::to_string(c));
    test::expect_order(err[c], 1.8, 2.3);
  }
}

// One grid (8 x 12 x 8), steps alternating 1.4 dt0 and 0.6 dt0 (ratios 3/7 and 7/3: the
// variable-step AB2 weights matter at every step), t = 0 .. 0.32 with dt0 = 0.016 .. 0.002.
// The differences between successive halvings of dt0 must fall at second order (measured
// 2.01-2.03; band
// [1.8, 2.3]: backward Euler in y or fixed AB2 weights give first order).
TEST(MomentumManufactured, SecondOrderInTimeWithVariableSteps) {
  const grid::Grid g = mms_grid(1);
  std::vector<std::array<std::vector<real>, 3>> runs;
  for (int halvings = 0; halvings < 4; ++halvings) {
    Manufactured mms(g);
    const real dt0 = 0.016 / (1 << halvings);
    const int pairs = 10 << halvings;
    for (int n = 0; n < pairs; ++n) {
      mms.step(1.4 * dt0);
      mms.step(0.6 * dt0);
    }
    ASSERT_NEAR(mms.time(), 0.32, 1e-12);
    runs.push_back({mms.solver().u.values(), mms.solver().v.values(), mms.solver().w.values()});
  }
  for (int c = 0; c < 3; ++c) {
    std::vector<real> diff;
    for (std::size_t r = 1; r < runs.size(); ++r) {
      real d2 = 0;
      for (std::size_t n = 0; n < runs[r][c].size(); ++n)
        d2 += std::pow(runs[r][c][n] - runs[r - 1][c][n], 2);
      diff.push_back(std::sqrt(d2));
    }
    SCOPED_TRACE("component " + std::to_string(c));
    test::expect_order(diff, 1.8, 2.3);
  }
}
