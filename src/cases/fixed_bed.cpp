#include "cases/fixed_bed.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace sandflow::cases {

FixedBedParams read_fixed_bed(Section s) {
  FixedBedParams p;
  p.layers = s.integer("layers", p.layers, between(1, 100));
  p.diameter = s.require_real("diameter", positive());
  p.stacking = s.choice("stacking", "fcc", {"fcc", "hcp"}) == "fcc" ? Stacking::fcc : Stacking::hcp;
  p.perturb = s.real("perturb", p.perturb, between(0.0, 1.0));
  p.seed = static_cast<std::uint64_t>(s.integer("seed", 1, non_negative()));
  return p;
}

namespace {

// Sites along one axis of the lattice: spacing never below the target, and the sites of a
// shifted row either wrap (periodic axis) or are dropped when they come within a radius of a
// wall.
struct AxisLattice {
  real lo = 0, len = 0, r = 0, spacing = 0;
  long n = 0;
  bool periodic = false;

  AxisLattice(real lo_, real len_, real target, real radius, bool per, bool even)
      : lo(lo_), len(len_), r(radius), periodic(per) {
    if (periodic) {
      n = std::max(1L, static_cast<long>(std::floor(len / target * (1 + 1e-12))));
      if (even && n > 1 && n % 2 == 1) --n;  // the alternating row shift must close on itself
      spacing = len / static_cast<real>(n);
    } else {
      const real span = len - 2 * r;  // centres from lo + r to hi - r
      n = span > 0 ? static_cast<long>(std::floor(span / target * (1 + 1e-12))) + 1 : 1;
      spacing = n > 1 ? span / static_cast<real>(n - 1) : target;
    }
  }
  real stretch(real target) const { return spacing / target - 1; }
  /// Position of site k shifted by `offset`; false when it falls outside a walled axis.
  bool position(long k, real offset, real& out) const {
    if (periodic) {
      real s = (static_cast<real>(k) + 0.5) * spacing + offset;
      s = std::fmod(s, len);
      if (s < 0) s += len;
      out = lo + s;
      return true;
    }
    out = lo + r + static_cast<real>(k) * spacing + offset;
    return out <= lo + len - r + 1e-12 * len;
  }
};

}  // namespace

FixedBedInfo build_fixed_bed(dem::Particles& p, const FixedBedParams& prm, const Box& box,
                             real density, std::int64_t first_id) {
  const real d = prm.diameter, r = 0.5 * d;
  const real row_target = std::sqrt(3.0) / 2 * d;
  // Two orientations: rows along x or along z. Keep the one that needs less stretching.
  auto lattice = [&](int u_axis) {
    const int w_axis = 2 - u_axis;
    return std::pair{AxisLattice(box.lo[u_axis], box.length(u_axis), d, r, box.periodic[u_axis],
                                 false),
                     AxisLattice(box.lo[w_axis], box.length(w_axis), row_target, r,
                                 box.periodic[w_axis], true)};
  };
  auto [ux, wx] = lattice(0);
  auto [uz, wz] = lattice(2);
  const real sx = std::max(ux.stretch(d), wx.stretch(row_target));
  const real sz = std::max(uz.stretch(d), wz.stretch(row_target));
  const int u_axis = sx <= sz ? 0 : 2, w_axis = 2 - u_axis;
  const AxisLattice& U = sx <= sz ? ux : uz;
  const AxisLattice& W = sx <= sz ? wx : wz;

  // A layer above sits in the hollows (triangle centroids) of the one below; its height follows
  // from touching the nearest of the three grains beneath (sqrt(2/3) d when nothing is stretched).
  const real du = U.spacing, dw = W.spacing;
  const real nearest = std::min(std::sqrt(du * du / 4 + dw * dw / 9), 2 * dw / 3);
  const real dy = std::sqrt(std::max(d * d - nearest * nearest, 0.0));

  std::mt19937_64 rng(prm.seed);
  std::uniform_real_distribution<real> lift(0.0, prm.perturb * d);
  FixedBedInfo info;
  info.row_axis = u_axis;
  info.along_spacing = du;
  info.row_spacing = dw;
  info.top = box.lo.y;
  std::int64_t gid = first_id;
  for (long layer = 0; layer < prm.layers; ++layer) {
    const long shift = prm.stacking == Stacking::fcc ? layer % 3 : layer % 2;
    const real su = static_cast<real>(shift) * du / 2, sw = static_cast<real>(shift) * dw / 3;
    const bool top = layer == prm.layers - 1;
    long in_layer = 0;
    for (long j = 0; j < W.n; ++j) {
      real w;
      if (!W.position(j, sw, w)) continue;
      const real row_shift = (j % 2 == 1) ? du / 2 : 0.0;
      for (long i = 0; i < U.n; ++i) {
        real u;
        if (!U.position(i, su + row_shift, u)) continue;
        Vec3 pos;
        component(pos, u_axis) = u;
        component(pos, w_axis) = w;
        pos.y = box.lo.y + r + static_cast<real>(layer) * dy + (top ? lift(rng) : 0.0);
        p.add(gid++, dem::Kind::fixed, prm.material, r, density, pos);
        info.top = std::max(info.top, pos.y + r);
        ++in_layer;
      }
    }
    if (layer == 0) info.per_layer = in_layer;
  }
  info.count = gid - first_id;
  return info;
}

}  // namespace sandflow::cases
