#pragma once
// The domain decomposition: slabs in z, one per rank, each a contiguous block of whole x-y
// planes. z because the fields are stored with z slowest: a slab is one contiguous block of a
// field, its halo planes are contiguous too (an exchange is one message per side, no packing),
// gathering the slabs in rank order is the global array, and the FFTs in x stay whole on each
// rank. Grains will be decomposed by the same slabs, so the coupling stays local. Splitting x
// instead (more ranks on the paper's 120 x 140 x 40 mesh) can follow in this class, with
// strided halo planes and the roles of x and z in the FFT transposes swapped.
//
// Ranks get nz / size planes, the first nz % size one more. A slab must be at least as thick as
// the halo (one plane: every stencil reaches one neighbour in z).
#include <memory>
#include <string>
#include <vector>

#include "core/comm.hpp"
#include "core/types.hpp"

namespace sandflow::field {

class Field;

class Decomposition {
 public:
  /// The halo width: planes each side that stencils read.
  static constexpr int halo = 1;

  /// Splits nz planes over the ranks of `comm` (kept by reference: it must outlive this).
  /// InputError, naming `key`, when a slab would be thinner than the halo.
  Decomposition(const Comm& comm, int nz_global, const std::string& key = "[grid] nz");

  const Comm& comm() const { return comm_; }
  int k0() const { return k0_; }
  int nz() const { return nz_; }
  /// First plane and plane count of rank r.
  int k0_of(int r) const;
  int nz_of(int r) const;
  /// More than one rank: the halo planes come from neighbours.
  bool distributed() const { return comm_.size() > 1; }

  /// Fills the ghost planes k = -1 and k = nz of `f` (ghost rows and columns included) from the
  /// neighbouring slabs, periodic across the domain's ends.
  void exchange_z(Field& f) const;
  /// The transpose of exchange_z: adds each ghost plane of `f` (ghost rows and columns
  /// included) into the plane of the neighbouring slab that it stands for (k = -1 into the lower
  /// neighbour's top plane, k = nz into the upper neighbour's bottom plane), periodic across the
  /// domain's ends; the ghost planes keep their values. What a deposit spilled into the halo
  /// reaches the rank that holds the cell. Adds the lower neighbour's plane first, then the
  /// upper one's: the same order on every run (on 2 ranks both come from the same rank).
  void accumulate_z(Field& f) const;
  /// The plane k = -2 of this slab, beyond its lower ghost (ghost rows and columns included,
  /// `f.sz()` values into `out`): the lower neighbour's plane nz - 2 (its ghost plane -1 when it
  /// holds one plane: ghosts filled). For interpolating z-face fields, whose values sit on the
  /// faces above their planes (field/layout.hpp), at grains that drifted just below the slab.
  /// Collective.
  void plane_below(const Field& f, std::vector<real>& out) const;

 private:
  const Comm& comm_;
  int nz_global_, k0_, nz_, lower_, upper_;
};

using DecompositionPtr = std::shared_ptr<const Decomposition>;

}  // namespace sandflow::field
