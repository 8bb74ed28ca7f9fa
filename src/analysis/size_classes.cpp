#include "analysis/size_classes.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/csv_table.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

SizeClassTransport::SizeClassTransport(real length, real width) : length_(length), width_(width) {
  if (!(length > 0) || !(width > 0)) throw InputError("transport by size: needs L_x > 0 and L_z > 0");
}

std::size_t SizeClassTransport::class_of(real d) const {
  const auto it = std::upper_bound(edges_.begin(), edges_.end(), d);
  const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - edges_.begin() - 1, 0));
  return std::min(k, classes() - 1);
}

void SizeClassTransport::add(const dem::Particles& p) {
  if (edges_.empty()) {
    real lo = 0, hi = 0;
    bool any = false;
    for (std::size_t g = 0; g < p.size(); ++g) {
      if (p.is_fixed(g)) continue;
      const real d = 2 * p.radius[g];
      lo = any ? std::min(lo, d) : d;
      hi = any ? std::max(hi, d) : d;
      any = true;
    }
    if (!any) return;
    // Half-phi classes from the finest grain; equal grains (within 1 %) make one class.
    edges_.push_back(lo);
    if (hi > 1.01 * lo)
      while (edges_.back() <= hi) edges_.push_back(edges_.back() * std::sqrt(real(2)));
    else
      edges_.push_back(hi * 1.01);
    const std::size_t n = classes();
    grains_.assign(n, 0);
    volume_.assign(n, 0);
    flux_.assign(n, 0);
    for (std::size_t g = 0; g < p.size(); ++g)
      if (!p.is_fixed(g)) ++grains_[class_of(2 * p.radius[g])];
  }
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.is_fixed(g)) continue;
    const real r = p.radius[g];
    const real v = 4.0 / 3.0 * pi * r * r * r;
    const std::size_t k = class_of(2 * r);
    volume_[k] += v;
    flux_[k] += v * p.vx[g];
  }
  ++samples_;
}

real SizeClassTransport::flux(std::size_t k) const {
  return samples_ ? static_cast<real>(flux_.at(k) / (static_cast<double>(samples_) * length_ * width_)) : 0;
}

real SizeClassTransport::volume_share(std::size_t k) const {
  double total = 0;
  for (double v : volume_) total += v;
  return total > 0 ? static_cast<real>(volume_.at(k) / total) : 0;
}

real SizeClassTransport::relative_mobility(std::size_t k) const {
  double q = 0;
  for (double f : flux_) q += f;
  const real f = volume_share(k);
  return q != 0 && f > 0 ? static_cast<real>(flux_.at(k) / q) / f : 0;
}

void SizeClassTransport::write(const std::filesystem::path& dir, real q_scale) const {
  double q = 0;
  for (double f : flux_) q += f;
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < classes(); ++k)
    rows.push_back({edges_[k], edges_[k + 1], static_cast<double>(grains_[k]), volume_share(k),
                    flux(k), flux(k) / q_scale, q != 0 ? flux_[k] / q : 0, relative_mobility(k)});
  write_csv(dir / "loads_by_size.csv",
            {"d_lo", "d_hi", "grains", "volume_share", "q", "q_star", "q_over_q_t", "relative_mobility"},
            rows);
}

}  // namespace sandflow::analysis
