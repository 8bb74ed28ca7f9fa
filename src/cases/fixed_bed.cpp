#include "cases/fixed_bed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cases/insertion.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "dem/system.hpp"

namespace sandflow::cases {

FixedBedParams read_fixed_bed(Section s) {
  FixedBedParams p;
  p.seed = static_cast<std::uint64_t>(s.integer("seed", 1, non_negative()));
  const SizeDistribution size = read_size_distribution(s);
  if (size.kind != SizeDistribution::Kind::monodisperse) {
    for (const char* key : {"layers", "stacking", "perturb"})
      if (s.has(key))
        s.fail(key, "is a key of the lattice of equal grains: a graded fixed bed is poured and "
                    "settled, and takes its settled thickness (thickness, m)");
    p.graded = size;
    p.thickness = s.require_real("thickness", positive());
    p.diameter = size.d_max;
    return p;
  }
  if (s.has("thickness"))
    s.fail("thickness", "is read only with a graded fixed bed (distribution); equal grains stack in layers");
  p.layers = s.integer("layers", p.layers, between(1, 100));
  p.diameter = size.d_max;
  p.stacking = s.choice("stacking", "fcc", {"fcc", "hcp"}) == "fcc" ? Stacking::fcc : Stacking::hcp;
  p.perturb = s.real("perturb", p.perturb, between(0.0, 1.0));
  return p;
}

long FixedBedParams::graded_count(real area) const {
  return std::lround(thickness * area * graded_packing / (pi / 6 * graded->mean_cube()));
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

namespace sandflow::cases {

FixedBedInfo build_graded_fixed_bed(dem::System& sys, dem::Particles& p, const FixedBedParams& prm,
                                    const SettleParams& settle_prm, real density, std::int64_t first_id) {
  const dem::Domain& dom = sys.domain();
  if (!dom.wall_bottom)
    throw InputError("[bed.fixed] a graded fixed bed is poured onto the bottom wall: set [domain] "
                     "wall_bottom = true");
  const Box box = dom.box();
  const real area = box.length(0) * box.length(2);
  const SizeDistribution& size = *prm.graded;
  const long n = prm.graded_count(area);
  // Poured from a region loose enough to insert at once (solid fraction 0.2 of it).
  InsertParams ins;
  ins.size = size;
  ins.count = n;
  ins.seed = prm.seed;
  ins.material = prm.material;
  ins.lo = box.lo;
  ins.hi = box.hi;
  ins.hi.y = box.lo.y + static_cast<real>(n) * pi / 6 * size.mean_cube() / (0.2 * area) + size.d_max;
  if (ins.hi.y > box.hi.y)
    throw InputError(fmt::format(
        "[bed.fixed] thickness = {:g} m: its {} grains are poured from {:.4g} m up, above the "
        "domain's top at {:.4g} m; lower the thickness or raise [domain] hi",
        prm.thickness, n, ins.hi.y, box.hi.y));
  dem::Particles& q = sys.particles();
  q = p;  // fixed grains already there are obstacles (none today)
  insert_random(q, ins, box, density, first_id, "bed.fixed");
  sys.init();
  const SettleResult r = settle(sys, settle_prm, "bed.fixed");
  FixedBedInfo info;
  info.count = n;
  info.top = box.lo.y;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.is_fixed(i)) continue;  // the obstacles, already in p
    p.add(q.id[i], dem::Kind::fixed, q.material[i], q.radius[i], density, {q.x[i], q.y[i], q.z[i]});
    info.top = std::max(info.top, q.y[i] + q.radius[i]);
  }
  q.clear();
  log::info("[bed.fixed] {} graded grains poured and settled ({}, t = {:.3g} s), held fixed; "
            "top at y = {:.4g} m", n, r.converged ? "at rest" : "stopped at t_max", r.time, info.top);
  return info;
}

}  // namespace sandflow::cases
