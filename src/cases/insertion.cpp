#include "cases/insertion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"

namespace sandflow::cases {

InsertParams read_insert(Section s, const Box& domain, const Box& default_region) {
  InsertParams p;
  const Box& r = default_region;
  const auto lo = s.vec3("region_lo", {r.lo.x, r.lo.y, r.lo.z});
  const auto hi = s.vec3("region_hi", {r.hi.x, r.hi.y, r.hi.z});
  p.lo = {lo[0], lo[1], lo[2]};
  p.hi = {hi[0], hi[1], hi[2]};
  for (int a = 0; a < 3; ++a) {
    if (!(p.hi[a] > p.lo[a])) s.fail("region_hi", "must exceed region_lo on every axis");
    if (p.lo[a] < domain.lo[a] - 1e-12 || p.hi[a] > domain.hi[a] + 1e-12)
      s.fail("region_lo", "the region must lie inside the domain");
  }
  p.size = read_size_distribution(s);
  // The count, or the settled bed it makes: thickness x packing over the domain's x-z area, so
  // that a domain stretched with --set keeps its bed and the grain count follows.
  const bool by_count = s.has("count"), by_bed = s.has("thickness");
  if (by_count == by_bed)
    s.fail(by_count ? "thickness" : "count",
           "give exactly one of count and thickness (the settled mobile bed [m], with packing)");
  if (by_count) {
    p.count = s.require_integer("count", between(1, 1e9));
  } else {
    const real h = s.require_real("thickness", positive());
    const real phi = s.real("packing", 0.6, {0.0, 0.74, true, true});
    const real n = phi * h * domain.length(0) * domain.length(2) / (pi / 6 * p.size.mean_cube());
    if (!(n >= 1 && n < 1e9))
      s.fail("thickness", fmt::format("gives {:.3g} grains (1 .. 1e9 allowed)", n));
    p.count = std::lround(n);
  }
  p.seed = static_cast<std::uint64_t>(s.integer("seed", 2, non_negative()));
  p.min_gap = s.real("min_gap", p.min_gap, between(0.0, 2.0));
  p.max_attempts = s.integer("max_attempts", p.max_attempts, between(1, 1e7));
  return p;
}

namespace {

// Linked-cell grid over the domain: head[cell] -> next[grain] chains. Cells are at least as wide
// as the largest centre distance that can still mean overlap, so only 27 cells are searched.
class CellGrid {
 public:
  CellGrid(const Box& box, real cell_min) : box_(box) {
    for (int a = 0; a < 3; ++a) {
      n_[a] = std::max(1L, static_cast<long>(std::floor(box.length(a) / cell_min)));
      inv_[a] = static_cast<real>(n_[a]) / box.length(a);
    }
    head_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), -1);
  }
  long cell_of(int a, real v) const {
    const long c = static_cast<long>(std::floor((v - box_.lo[a]) * inv_[a]));
    return std::clamp(c, 0L, n_[a] - 1);
  }
  void insert(long i, const Vec3& pos) {
    const std::size_t c = index(cell_of(0, pos.x), cell_of(1, pos.y), cell_of(2, pos.z));
    if (next_.size() <= static_cast<std::size_t>(i)) next_.resize(static_cast<std::size_t>(i) + 1, -1);
    next_[static_cast<std::size_t>(i)] = head_[c];
    head_[c] = i;
  }
  /// Calls f(j) for every grain in the cells around `pos`, each cell once.
  template <class F>
  bool any_near(const Vec3& pos, F&& f) const {
    long lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const long c = cell_of(a, pos[a]);
      if (box_.periodic[a] && n_[a] >= 3) {
        lo[a] = c - 1;
        hi[a] = c + 1;
      } else if (box_.periodic[a]) {
        lo[a] = 0;
        hi[a] = n_[a] - 1;
      } else {
        lo[a] = std::max(0L, c - 1);
        hi[a] = std::min(n_[a] - 1, c + 1);
      }
    }
    for (long cx = lo[0]; cx <= hi[0]; ++cx)
      for (long cy = lo[1]; cy <= hi[1]; ++cy)
        for (long cz = lo[2]; cz <= hi[2]; ++cz) {
          const std::size_t c = index(wrap(0, cx), wrap(1, cy), wrap(2, cz));
          for (long j = head_[c]; j >= 0; j = next_[static_cast<std::size_t>(j)])
            if (f(j)) return true;
        }
    return false;
  }

 private:
  long wrap(int a, long c) const { return (c % n_[a] + n_[a]) % n_[a]; }
  std::size_t index(long cx, long cy, long cz) const {
    return static_cast<std::size_t>((cx * n_[1] + cy) * n_[2] + cz);
  }
  Box box_;
  long n_[3];
  real inv_[3];
  std::vector<long> head_, next_;
};

real min_image(real dx, real len, bool periodic) {
  if (periodic) dx -= len * std::round(dx / len);
  return dx;
}

}  // namespace

void insert_random(dem::Particles& p, const InsertParams& prm, const Box& domain, real density,
                   std::int64_t first_id, const std::string& section) {
  const real gap = prm.min_gap * prm.size.d_max;
  Box region{prm.lo, prm.hi, {false, false, false}};
  for (int a = 0; a < 3; ++a) {
    if (!(region.length(a) > prm.size.d_max + gap))
      throw InputError(fmt::format("[{}] the region is {:.4g} m thick along axis {}, thinner than "
                                   "one grain (d_max + min_gap = {:.4g} m)",
                                   section, region.length(a), "xyz"[a], prm.size.d_max + gap));
  }
  // Grains on a periodic axis may straddle the seam only when the region spans the whole domain.
  std::array<bool, 3> spans{};
  for (int a = 0; a < 3; ++a)
    spans[a] = domain.periodic[a] && region.length(a) >= domain.length(a) * (1 - 1e-12);

  const real grain_volume = pi / 6 * prm.size.mean_cube();
  const real asked = static_cast<real>(prm.count) * grain_volume / region.volume();
  auto fail = [&](long placed) {
    const real reached = static_cast<real>(placed) * grain_volume / region.volume();
    return InputError(fmt::format(
        "[{}] the region cannot hold {} grains: that is a solid fraction of {:.3f} of the "
        "region, {}; enlarge the region (region_lo, region_hi), lower count or min_gap (random "
        "insertion jams at a fraction of {:.2f}; min_gap and the walls lower that, and below "
        "about 0.25 it is quick)",
        section, prm.count, asked,
        placed < 0 ? fmt::format("above the jamming limit {:.2f}", rsa_jamming_fraction)
                   : fmt::format("but only {} fitted (fraction {:.3f} reached) after {} "
                                 "attempts for the next grain",
                                 placed, reached, prm.max_attempts),
        rsa_jamming_fraction));
  };
  if (asked > rsa_jamming_fraction) throw fail(-1);

  real r_obstacle = 0.5 * prm.size.d_max;
  for (std::size_t i = 0; i < p.size(); ++i) r_obstacle = std::max(r_obstacle, p.radius[i]);
  CellGrid grid(domain, r_obstacle + 0.5 * prm.size.d_max + gap);
  const std::size_t n0 = p.size();
  for (std::size_t i = 0; i < n0; ++i) grid.insert(static_cast<long>(i), {p.x[i], p.y[i], p.z[i]});

  std::mt19937_64 rng(prm.seed);
  std::uniform_real_distribution<real> unit(0.0, 1.0);
  // The diameters first, placed largest first: drawn in random order, a graded sand's last
  // coarse grains find no hole among the fine ones (a lognormal bed of sigma_g 1.3 jammed at a
  // solid fraction of 0.19-0.20). Equal grains draw nothing: their positions are unchanged.
  std::vector<real> radii(static_cast<std::size_t>(prm.count));
  for (real& r : radii) r = 0.5 * prm.size.sample(rng);
  std::sort(radii.begin(), radii.end(), std::greater<>());
  for (long k = 0; k < prm.count; ++k) {
    const real r = radii[static_cast<std::size_t>(k)];
    Vec3 pos;
    long attempt = 0;
    for (;; ++attempt) {
      if (attempt == prm.max_attempts) throw fail(k);
      for (int a = 0; a < 3; ++a) {
        const real margin = spans[a] ? 0.0 : r + 0.5 * gap;
        component(pos, a) = region.lo[a] + margin + (region.length(a) - 2 * margin) * unit(rng);
      }
      const bool overlaps = grid.any_near(pos, [&](long j) {
        const auto jj = static_cast<std::size_t>(j);
        const real dx = min_image(pos.x - p.x[jj], domain.length(0), domain.periodic[0]);
        const real dy = min_image(pos.y - p.y[jj], domain.length(1), domain.periodic[1]);
        const real dz = min_image(pos.z - p.z[jj], domain.length(2), domain.periodic[2]);
        const real reach = r + p.radius[jj] + gap;
        return dx * dx + dy * dy + dz * dz < reach * reach;
      });
      if (!overlaps) break;
    }
    p.add(first_id + k, dem::Kind::mobile, prm.material, r, density, pos);
    grid.insert(static_cast<long>(p.size() - 1), pos);
  }
  log::info("inserted {} grains in [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m "
            "(solid fraction {:.3f} of the region)",
            prm.count, prm.lo.x, prm.hi.x, prm.lo.y, prm.hi.y, prm.lo.z, prm.hi.z, asked);
}

}  // namespace sandflow::cases
