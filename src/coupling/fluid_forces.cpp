#include "coupling/fluid_forces.hpp"

#include <string>

#include "core/error.hpp"

namespace sandflow::coupling {

void FluidAtGrains::resize(std::size_t n) {
  for (auto* a : {&ux, &uy, &uz, &eps, &gpx, &gpy, &gpz, &ox, &oy, &oz}) a->resize(n);
}

namespace {

template <class Law>
void fluid_forces_kernel(Law law, const FluidForceSwitches& sw, FluidProps fluid, Vec3 gravity,
                         const FluidAtGrains& at, dem::Particles& p, std::vector<real>& kd) {
  const long n = static_cast<long>(p.size());
  const real rho_f = fluid.rho_f, nu = fluid.nu, mu = rho_f * nu;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const real d = 2 * p.radius[i], vp = sphere_volume(d);
    const Vec3 slip{at.ux[i] - p.vx[i], at.uy[i] - p.vy[i], at.uz[i] - p.vz[i]};
    const Vec3 omega{at.ox[i], at.oy[i], at.oz[i]};
    const real kb = sw.drag ? law(at.eps[i], norm(slip), d, rho_f, nu) : 0.0;
    const real k = sw.model_a ? at.eps[i] * kb : kb;
    Vec3 f = slip * k;                                                       // eqs. 3-7
    if (sw.lift) f += saffman_lift(sw.c_lift, rho_f, mu, d, slip, omega);   // eq. 8
    if (sw.pressure_gradient) f += pressure_gradient_force(vp, {at.gpx[i], at.gpy[i], at.gpz[i]});
    if (sw.buoyancy) f += buoyancy(vp, rho_f, gravity);
    const Vec3 t = sw.torque ? rotational_drag_torque(mu, d, omega, {p.wx[i], p.wy[i], p.wz[i]})
                             : Vec3{};
    p.fex[i] = f.x, p.fey[i] = f.y, p.fez[i] = f.z;
    p.tex[i] = t.x, p.tey[i] = t.y, p.tez[i] = t.z;
    kd[i] = k;
  }
}

}  // namespace

void fluid_forces(const FluidForceSwitches& sw, FluidProps fluid, Vec3 gravity,
                  const FluidAtGrains& at, dem::Particles& p, std::vector<real>& k) {
  if (at.size() != p.size())
    throw RunError("fluid_forces: fluid values for " + std::to_string(at.size()) +
                   " grains, but there are " + std::to_string(p.size()));
  k.resize(p.size());
  with_drag_law(sw.law, [&](auto law) { fluid_forces_kernel(law, sw, fluid, gravity, at, p, k); });
}

}  // namespace sandflow::coupling
