#include "dem/particles.hpp"

#include <type_traits>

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
    std::remove_reference_t<decltype(a)> b(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) b[i] = a[order[i]];
    a.swap(b);
  });
}

std::size_t Particles::record_size() {
  static const std::size_t n = [] {
    std::size_t k = 0;
    Particles p;
    for_each_array(p, [&k](const char*, auto&) { ++k; });
    return k;
  }();
  return n;
}

void Particles::pack(std::size_t i, std::vector<double>& out) const {
  for_each_array(*this, [&](const char*, const auto& a) { out.push_back(static_cast<double>(a[i])); });
}

void Particles::unpack(const double* rec) {
  for_each_array(*this, [&rec](const char*, auto& a) {
    a.push_back(static_cast<typename std::remove_reference_t<decltype(a)>::value_type>(*rec++));
  });
}

}  // namespace sandflow::dem
