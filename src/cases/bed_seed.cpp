#include "cases/bed_seed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.hpp"
#include "core/log.hpp"

namespace sandflow::cases {

real BedSeed::relief(real s, real length) const {
  real h = 0;
  for (std::size_t k = 0; k < modes.size(); ++k)
    h += amplitude[k] * std::cos(2 * pi * static_cast<real>(modes[k]) * s / length + phase[k]);
  return h;
}

BedSeed read_bed_seed(Section bed) {
  BedSeed seed;
  if (!bed.has_sub("seed")) return seed;
  Section s = bed.sub("seed");
  const auto modes = s.reals("modes", {}, at_least(1));
  seed.amplitude = s.reals("amplitudes", {}, positive());
  const auto phases = s.reals("phases", std::vector<double>(modes.size(), 0.0));
  if (modes.empty()) s.fail("modes", "give at least one mode m (wavelength L_x / m)");
  std::set<long> seen;
  for (double m : modes) {
    if (m != std::floor(m))
      s.fail("modes", fmt::format("{} is not a whole number: the box holds the wavelengths L_x / m "
                                  "of whole m", m));
    if (!seen.insert(static_cast<long>(m)).second)
      s.fail("modes", fmt::format("mode {} is given twice", m));
    seed.modes.push_back(static_cast<long>(m));
  }
  if (seed.amplitude.size() != modes.size())
    s.fail("amplitudes", fmt::format("gives {} values for {} modes (one amplitude [m] per mode)",
                                     seed.amplitude.size(), modes.size()));
  if (phases.size() != modes.size())
    s.fail("phases", fmt::format("gives {} values for {} modes (one phase [deg] per mode)",
                                 phases.size(), modes.size()));
  for (double p : phases) seed.phase.push_back(p * pi / 180);
  // A deeper crest keeps the mean bed where another seed of a higher crest put it (a mode
  // alone against the same mode among others, at the same flow depth).
  if (s.has("crest_depth")) seed.crest_depth = s.real("crest_depth", 0, non_negative());
  return seed;
}

SeedReport seed_bed(dem::System& sys, const BedSeed& seed, const Comm& comm) {
  SeedReport rep;
  dem::Particles& p = sys.particles();
  const dem::Domain& dom = sys.domain();
  const real lx = dom.hi.x - dom.lo.x, lz = dom.hi.z - dom.lo.z;
  // The mobile diameter and the fixed grains' top, over every rank.
  real d = 0, fixed_top = -std::numeric_limits<real>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i))
      fixed_top = std::max(fixed_top, p.y[i] + p.radius[i]);
    else
      d = std::max(d, 2 * p.radius[i]);
  }
  d = comm.max(d);
  fixed_top = comm.max(fixed_top);
  if (!(d > 0))
    throw InputError("[bed.seed] needs a mobile bed to carve: the bed has no mobile grains");
  if (!std::isfinite(fixed_top)) fixed_top = dom.lo.y;
  // The settled top: the highest mobile centre in each cell of about 2 d x 2 d, averaged.
  const int nx = std::max(1, static_cast<int>(lx / (2 * d)));
  const int nz = std::max(1, static_cast<int>(lz / (2 * d)));
  std::vector<real> top(static_cast<std::size_t>(nx) * nz, -std::numeric_limits<real>::infinity());
  auto cell = [&](real v, real lo, real len, int n) {
    return std::clamp(static_cast<int>((v - lo) / len * n), 0, n - 1);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    const auto c = static_cast<std::size_t>(cell(p.x[i], dom.lo.x, lx, nx)) * nz +
                   static_cast<std::size_t>(cell(p.z[i], dom.lo.z, lz, nz));
    real& t = top[c];
    t = std::max(t, p.y[i]);
  }
  comm.max(top);  // a cell may straddle the ranks' slabs
  double sum = 0;
  long cells = 0;
  for (real t : top)
    if (std::isfinite(t)) sum += t, ++cells;
  rep.settled_top = static_cast<real>(sum / static_cast<double>(cells));
  // The relief's extremes, sampled far finer than the shortest wavelength.
  const long m_max = *std::max_element(seed.modes.begin(), seed.modes.end());
  const int samples = static_cast<int>(64 * m_max);
  real hmax = -std::numeric_limits<real>::infinity(), hmin = -hmax;
  for (int s = 0; s < samples; ++s) {
    const real h = seed.relief(lx * s / samples, lx);
    hmax = std::max(hmax, h);
    hmin = std::min(hmin, h);
  }
  rep.level = rep.settled_top - (seed.crest_depth >= 0 ? seed.crest_depth : d) - hmax;
  rep.crest = rep.level + hmax;
  rep.trough = rep.level + hmin;
  const real floor_level = fixed_top + d / 2;
  if (rep.trough < floor_level)
    throw InputError(fmt::format(
        "[bed.seed] amplitudes: the relief spans {:.3g} m ({:.3g} d_p) crest to trough, deeper "
        "than the mobile layer allows: the crest lies {:.3g} m (crest_depth) below the settled "
        "top at y = {:.4g} m and the trough may reach down to y = {:.4g} m (the fixed grains' top "
        "plus half a mobile diameter), {:.3g} m ({:.3g} d_p) of relief at most. Lower the amplitudes, "
        "choose phases that spread the crests, or settle a thicker [bed.mobile]",
        hmax - hmin, (hmax - hmin) / d, rep.settled_top - rep.crest, rep.settled_top, floor_level,
        rep.crest - floor_level, (rep.crest - floor_level) / d));
  std::vector<std::uint32_t> keep;
  keep.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fixed(i) || p.y[i] <= rep.level + seed.relief(p.x[i] - dom.lo.x, lx))
      keep.push_back(static_cast<std::uint32_t>(i));
  rep.removed = comm.sum(static_cast<std::int64_t>(p.size() - keep.size()));
  p.permute(keep);
  sys.init();
  std::string modes;
  for (std::size_t k = 0; k < seed.modes.size(); ++k)
    modes += fmt::format("{}{:.4g} d_p at {:.4g} d_p", k ? ", " : "", seed.amplitude[k] / d,
                         lx / static_cast<real>(seed.modes[k]) / d);
  log::info("[bed.seed] {} mobile grains removed above the seeded surface (amplitude {}); "
            "settled top y = {:.4g} m, mean level {:.4g} m, crest {:.4g}, trough {:.4g} m",
            rep.removed, modes, rep.settled_top, rep.level, rep.crest, rep.trough);
  return rep;
}

}  // namespace sandflow::cases
