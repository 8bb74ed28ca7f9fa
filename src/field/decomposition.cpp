#include "field/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "field/field.hpp"

namespace sandflow::field {

Decomposition::Decomposition(const Comm& comm, int nz_global, const std::string& key)
    : comm_(comm), nz_global_(nz_global) {
  const int p = comm.size();
  if (nz_global / p < halo)
    throw InputError(fmt::format(
        "{} = {} cannot be split into {} slabs in z: each rank needs at least {} plane(s) (the "
        "halo); run on at most {} ranks, or give nz >= {}",
        key, nz_global, p, halo, nz_global / halo, p * halo));
  k0_ = k0_of(comm.rank());
  nz_ = nz_of(comm.rank());
  lower_ = (comm.rank() + p - 1) % p;
  upper_ = (comm.rank() + 1) % p;
}

int Decomposition::nz_of(int r) const {
  const int p = comm_.size();
  return nz_global_ / p + (r < nz_global_ % p ? 1 : 0);
}

int Decomposition::k0_of(int r) const {
  const int p = comm_.size(), base = nz_global_ / p, extra = nz_global_ % p;
  return r * base + std::min(r, extra);
}

void Decomposition::exchange_z(Field& f) const {
  const std::size_t plane = static_cast<std::size_t>(f.sz());
  const int n = f.nz();
  // Up: my top plane to the upper neighbour's bottom ghost; down: my bottom plane to the
  // lower neighbour's top ghost.
  comm_.sendrecv(&f(-1, -1, n - 1), plane, upper_, &f(-1, -1, -1), plane, lower_);
  comm_.sendrecv(&f(-1, -1, 0), plane, lower_, &f(-1, -1, n), plane, upper_);
}

void Decomposition::accumulate_z(Field& f) const {
  const std::size_t plane = static_cast<std::size_t>(f.sz());
  const int n = f.nz();
  std::vector<real> in(plane);
  const auto add = [&](int k) {
    real* dst = &f(-1, -1, k);
    for (std::size_t q = 0; q < plane; ++q) dst[q] += in[q];
  };
  // The reverse of exchange_z's two messages: my top ghost up to the upper neighbour's bottom
  // plane, my bottom ghost down to the lower neighbour's top plane.
  comm_.sendrecv(&f(-1, -1, n), plane, upper_, in.data(), plane, lower_);
  add(0);
  comm_.sendrecv(&f(-1, -1, -1), plane, lower_, in.data(), plane, upper_);
  add(n - 1);
}

void Decomposition::plane_below(const Field& f, std::vector<real>& out) const {
  const std::size_t plane = static_cast<std::size_t>(f.sz());
  out.resize(plane);
  comm_.sendrecv(&f(-1, -1, f.nz() - 2), plane, upper_, out.data(), plane, lower_);
}

}  // namespace sandflow::field
