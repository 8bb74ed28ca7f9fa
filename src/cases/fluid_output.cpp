#include "cases/fluid_output.hpp"

namespace sandflow::cases {

CellCentredFluid cell_centred(const fluid::FlowSolver& s, real rho) {
  const grid::Grid& g = s.grid();
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  CellCentredFluid c{std::vector<real>(3 * n), std::vector<real>(n), std::vector<real>(n),
                     std::vector<real>(n)};
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t q = (static_cast<std::size_t>(kk) * ny + j) * nx + i;
        c.velocity[3 * q] = 0.5 * (s.u(i, j, kk) + s.u(i - 1, j, kk));
        c.velocity[3 * q + 1] = 0.5 * (s.v(i, j, kk) + s.v(i, j - 1, kk));
        c.velocity[3 * q + 2] = 0.5 * (s.w(i, j, kk) + s.w(i, j, kk - 1));
        c.pressure[q] = rho * s.p(i, j, kk);
        c.nu_t[q] = s.nut(i, j, kk);
        c.k[q] = s.k(i, j, kk);
      }
  return c;
}

std::vector<real> flat(const field::Field& f) {
  const int nx = f.nx(), ny = f.ny(), nz = f.nz();
  std::vector<real> out(static_cast<std::size_t>(nx) * ny * nz);
#pragma omp parallel for schedule(static)
  for (int kk = 0; kk < nz; ++kk)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) out[(static_cast<std::size_t>(kk) * ny + j) * nx + i] = f(i, j, kk);
  return out;
}

}  // namespace sandflow::cases
