#include "dem/particles.hpp"

namespace sandflow::dem {

void Particles::resize(std::size_t n) {
  for_each_array(*this, [n](const char*, auto& a) { a.resize(n); });
}

void Particles::add(std::int64_t gid, Kind k, std::uint16_t mat, real r, real density, Vec3 pos,
                    Vec3 vel) {
  const std::size_t i = size();
  resize(i + 1);
  id[i] = gid;
  kind[i] = static_cast<std::uint8_t>(k);
  material[i] = mat;
  radius[i] = r;
  mass[i] = density * 4.0 / 3.0 * pi * r * r * r;
  inertia[i] = 0.4 * mass[i] * r * r;
  x[i] = pos.x; y[i] = pos.y; z[i] = pos.z;
  vx[i] = vel.x; vy[i] = vel.y; vz[i] = vel.z;
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  for_each_array(*this, [&order](const char*, auto& a) {
    auto b = a;
    for (std::size_t i = 0; i < order.size(); ++i) b[i] = a[order[i]];
    a.swap(b);
  });
}

}  // namespace sandflow::dem
