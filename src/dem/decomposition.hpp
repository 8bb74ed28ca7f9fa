#pragma once
// The grains' side of the domain decomposition (the fluid's is field/decomposition.hpp): rank r
// owns the grains whose z lies in its slab [cut_r, cut_r+1) of the periodic z axis, in a
// coupled run the fluid's slabs, so that a grain and the cells it exchanges with sit on one rank.
// Between neighbour-list rebuilds an owned grain may drift out of its slab by at most half the
// skin; at a rebuild it goes to its new owner (migration) with its contact history. Each rank
// also holds ghost copies of the neighbouring ranks' grains within the list cut-off of its slab,
// whose positions and velocities are refreshed every step and whose forces are never computed:
// the neighbour list is full, so every owned grain sums its own contacts, and a pair across a
// boundary is evaluated on both ranks, each from its side, with the exact opposite forces of a
// run on one rank (pair_kernel.hpp). No force travels back.
//
// This class holds the slabs and moves values; dem::System decides what a grain's record is.
#include <vector>

#include "core/comm.hpp"
#include "core/types.hpp"

namespace sandflow::dem {

class Decomposition {
 public:
  /// Rank r owns [cuts[r], cuts[r + 1]); cuts has one entry more than comm has ranks, increasing.
  /// `comm` is kept by reference: it must outlive this.
  Decomposition(const Comm& comm, std::vector<real> cuts);
  /// Equal slabs of [lo, hi) for the ranks of comm.
  static std::vector<real> equal_cuts(real lo, real hi, int ranks);

  const Comm& comm() const { return comm_; }
  bool distributed() const { return comm_.size() > 1; }
  const std::vector<real>& cuts() const { return cuts_; }
  real lo() const { return cuts_[comm_.rank()]; }
  real hi() const { return cuts_[comm_.rank() + 1]; }
  /// The thinnest slab [m].
  real thinnest() const;
  /// The rank whose slab holds z, wrapped periodically into [cuts.front(), cuts.back()).
  int owner(real z) const;

  /// The neighbouring ranks, distinct and not this one: the lower, then the upper (a single
  /// one with two ranks, none with one).
  const std::vector<int>& neighbours() const { return neighbours_; }
  /// send[k] to neighbours()[k]; recv[k] from neighbours()[k], whose sizes the caller knows.
  void exchange_neighbours(const std::vector<std::vector<double>>& send,
                           std::vector<std::vector<double>>& recv) const;
  /// The same when the sizes are not known: they are exchanged first.
  void exchange_neighbours_sized(const std::vector<std::vector<double>>& send,
                                 std::vector<std::vector<double>>& recv) const;
  /// send[r] to rank r, for every rank: what arrived, concatenated in rank order.
  std::vector<double> exchange_all(const std::vector<std::vector<double>>& send) const;

 private:
  const Comm& comm_;
  std::vector<real> cuts_;
  std::vector<int> neighbours_;
};

}  // namespace sandflow::dem
