#include "dem/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace sandflow::dem {

Decomposition::Decomposition(const Comm& comm, std::vector<real> cuts)
    : comm_(comm), cuts_(std::move(cuts)) {
  const int p = comm.size();
  if (cuts_.size() != static_cast<std::size_t>(p) + 1)
    throw RunError(fmt::format("dem::Decomposition: {} cuts for {} ranks", cuts_.size(), p));
  for (int r = 0; r < p; ++r)
    if (!(cuts_[r + 1] > cuts_[r]))
      throw RunError(fmt::format("dem::Decomposition: slab {} is empty", r));
  if (p > 1) {
    const int lower = (comm.rank() + p - 1) % p, upper = (comm.rank() + 1) % p;
    neighbours_.push_back(lower);
    if (upper != lower) neighbours_.push_back(upper);
  }
}

std::vector<real> Decomposition::equal_cuts(real lo, real hi, int ranks) {
  std::vector<real> c(ranks + 1);
  for (int r = 0; r <= ranks; ++r) c[r] = lo + (hi - lo) * r / ranks;
  c[ranks] = hi;
  return c;
}

real Decomposition::thinnest() const {
  real t = cuts_[1] - cuts_[0];
  for (std::size_t r = 1; r + 1 < cuts_.size(); ++r) t = std::min(t, cuts_[r + 1] - cuts_[r]);
  return t;
}

int Decomposition::owner(real z) const {
  const real lo = cuts_.front(), len = cuts_.back() - lo;
  z -= len * std::floor((z - lo) / len);
  const auto it = std::upper_bound(cuts_.begin(), cuts_.end(), z);
  const int r = static_cast<int>(it - cuts_.begin()) - 1;
  return std::clamp(r, 0, comm_.size() - 1);
}

void Decomposition::exchange_neighbours(const std::vector<std::vector<double>>& send,
                                        std::vector<std::vector<double>>& recv) const {
  // Two ranks: one partner, one message each way. More: down (send to the lower neighbour,
  // receive from the upper one), then up; every rank's lower neighbour has it as its upper one.
  if (neighbours_.size() == 1) {
    comm_.sendrecv(send[0].data(), send[0].size(), neighbours_[0], recv[0].data(), recv[0].size(),
                   neighbours_[0]);
  } else if (neighbours_.size() == 2) {
    comm_.sendrecv(send[0].data(), send[0].size(), neighbours_[0], recv[1].data(), recv[1].size(),
                   neighbours_[1]);
    comm_.sendrecv(send[1].data(), send[1].size(), neighbours_[1], recv[0].data(), recv[0].size(),
                   neighbours_[0]);
  }
}

void Decomposition::exchange_neighbours_sized(const std::vector<std::vector<double>>& send,
                                              std::vector<std::vector<double>>& recv) const {
  const std::size_t k = neighbours_.size();
  std::vector<std::vector<double>> ns(k), nr(k, std::vector<double>(1));
  for (std::size_t q = 0; q < k; ++q) ns[q] = {static_cast<double>(send[q].size())};
  exchange_neighbours(ns, nr);
  recv.resize(k);
  for (std::size_t q = 0; q < k; ++q) recv[q].assign(static_cast<std::size_t>(nr[q][0]), 0.0);
  exchange_neighbours(send, recv);
}

std::vector<double> Decomposition::exchange_all(const std::vector<std::vector<double>>& send) const {
  const int p = comm_.size();
  std::vector<int> sc(p), so(p), one(p, 1), off(p);
  std::vector<double> counts(p), rcounts(p);
  for (int r = 0; r < p; ++r) {
    counts[r] = static_cast<double>(send[r].size());
    off[r] = r;
  }
  comm_.alltoallv(counts.data(), one, off, rcounts.data(), one, off);
  std::vector<double> flat;
  for (int r = 0; r < p; ++r) {
    sc[r] = static_cast<int>(send[r].size());
    so[r] = static_cast<int>(flat.size());
    flat.insert(flat.end(), send[r].begin(), send[r].end());
  }
  std::vector<int> rc(p), ro(p);
  int total = 0;
  for (int r = 0; r < p; ++r) {
    rc[r] = static_cast<int>(rcounts[r]);
    ro[r] = total;
    total += rc[r];
  }
  std::vector<double> out(static_cast<std::size_t>(total));
  comm_.alltoallv(flat.data(), sc, so, out.data(), rc, ro);
  return out;
}

}  // namespace sandflow::dem
