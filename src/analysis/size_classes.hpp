#pragma once
// Transport by grain size on a graded bed: the mobile grains' streamwise volume flux per
// half-phi size class (edges d_min 2^(k/2)), each class's share of the mobile volume, and its
// relative mobility (q_i / q_t) / f_i, the ratio that hiding and exposure functions describe
// (Parker 1990; Wilcock & Crowe 2003): 1 for a class that moves in proportion to its share,
// above 1 for one that moves more. Sampled at output times, as the loads.
#include <filesystem>
#include <vector>

#include "core/types.hpp"
#include "dem/particles.hpp"

namespace sandflow::analysis {

class SizeClassTransport {
 public:
  /// length, width: the bed's area L_x L_z that the flux is divided by [m].
  SizeClassTransport(real length, real width);
  /// One output time (fixed grains are ignored). The classes come from the first sample's
  /// mobile grains.
  void add(const dem::Particles& p);
  /// More than one class: the mobile grains' diameters differ by more than 1 %.
  bool graded() const { return edges_.size() > 2; }
  std::size_t classes() const { return edges_.empty() ? 0 : edges_.size() - 1; }
  const std::vector<real>& edges() const { return edges_; }
  /// Mean flux of class k over the samples, sum V_p u_p / (L_x L_z) [m^2/s].
  real flux(std::size_t k) const;
  /// Class k's share of the mobile grains' volume, averaged over the samples.
  real volume_share(std::size_t k) const;
  /// (q_k / q_t) / f_k (0 for a class without grains or when nothing moves).
  real relative_mobility(std::size_t k) const;
  /// dir/loads_by_size.csv: d_lo, d_hi [m], grains (first sample), volume share, q_k [m^2/s],
  /// q_k* = q_k / (d sqrt(g R_s d)) with the given scale d sqrt(g R_s d) [m^2/s], q_k / q_t and
  /// the relative mobility.
  void write(const std::filesystem::path& dir, real q_scale) const;

 private:
  std::size_t class_of(real d) const;
  real length_, width_;
  std::vector<real> edges_;
  std::vector<long> grains_;
  std::vector<double> volume_, flux_;
  long samples_ = 0;
};

}  // namespace sandflow::analysis
