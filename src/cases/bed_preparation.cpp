#include "cases/bed_preparation.hpp"

#include <algorithm>

#include "analysis/snapshot_reader.hpp"
#include "cases/fixed_bed.hpp"
#include "cases/insertion.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace sandflow::cases {

Box box_of(const dem::Domain& d) { return Box{d.lo, d.hi, {d.periodic_x, false, d.periodic_z}}; }

namespace {

void append(dem::Particles& dst, const dem::Particles& src, std::size_t i) {
  dst.add(src.id[i], static_cast<dem::Kind>(src.kind[i]), src.material[i], src.radius[i], 0.0,
          {src.x[i], src.y[i], src.z[i]}, {src.vx[i], src.vy[i], src.vz[i]});
  const std::size_t j = dst.size() - 1;
  dst.mass[j] = src.mass[i];
  dst.inertia[j] = src.inertia[i];
  dst.wx[j] = src.wx[i];
  dst.wy[j] = src.wy[i];
  dst.wz[j] = src.wz[i];
}

struct Gate {
  real lo, hi;
};

std::optional<Gate> read_gate(Section bed, const Box& domain) {
  if (!bed.has_sub("gate")) return std::nullopt;
  Section s = bed.sub("gate");
  Gate g{s.real("lo", domain.lo.x), s.real("hi", domain.hi.x)};
  if (!(g.lo >= domain.lo.x && g.hi <= domain.hi.x && g.hi > g.lo))
    s.fail("hi", "the gate needs domain lo.x <= lo < hi <= domain hi.x");
  if (domain.periodic[0] && (g.lo > domain.lo.x || g.hi < domain.hi.x))
    log::info("[bed.gate] the gate walls close the periodic x axis while the grains settle");
  return g;
}

}  // namespace

void load_initial_state(dem::Particles& p, const std::filesystem::path& file, real density) {
  const auto snap = analysis::read_particle_snapshot(file);
  const auto& q = snap.particles;
  for (std::size_t i = 0; i < q.size(); ++i) {
    p.add(q.id[i], static_cast<dem::Kind>(q.kind[i]), 0, q.radius[i], density,
          {q.x[i], q.y[i], q.z[i]}, {q.vx[i], q.vy[i], q.vz[i]});
    const std::size_t j = p.size() - 1;
    p.wx[j] = q.wx[i];
    p.wy[j] = q.wy[i];
    p.wz[j] = q.wz[i];
  }
}

BedReport prepare_bed(dem::System& sys, Config& cfg, bool run) {
  BedReport rep;
  const Box domain = box_of(sys.domain());
  const real density = sys.materials()[0].density;
  Section bed = cfg.section("bed");
  std::filesystem::path from;
  if (bed.has_sub("initial")) from = bed.sub("initial").string("from", "");
  // Every key is read (and so checked) even when the stages do not run.
  std::optional<FixedBedParams> fixed_prm;
  if (bed.has_sub("fixed")) fixed_prm = read_fixed_bed(bed.sub("fixed"));
  const auto gate = read_gate(bed, domain);
  const SettleParams settle_prm = read_settle(bed.sub("settle"));

  dem::Particles all;
  FixedBedInfo fixed_info;
  if (fixed_prm && run && from.empty())
    fixed_info = build_fixed_bed(all, *fixed_prm, domain, density, 0);
  rep.fixed = fixed_info.count;
  rep.bed_top = fixed_prm && run ? fixed_info.top : domain.lo.y;
  // The default insertion region: above the fixed bed, inside the gate, up to the domain top.
  Box region = domain;
  region.lo.y = rep.bed_top;
  if (gate) {
    region.lo.x = gate->lo;
    region.hi.x = gate->hi;
  }
  // With an initial-condition file the insertion keys may be left out.
  InsertParams ins;
  if (from.empty() || bed.has_sub("mobile")) ins = read_insert(bed.sub("mobile"), domain, region);
  rep.mobile_diameter = ins.d_max;
  rep.min_diameter = fixed_prm ? std::min(ins.d_min, fixed_prm->diameter) : ins.d_min;
  if (!run) {
    rep.from = from;
    if (!from.empty()) {
      // The file is opened here too, so that `check` fails on a missing one and its counts and
      // diameters (time step, memory) are those of the grains the run will start from.
      const auto snap = analysis::read_particle_snapshot(from);
      const auto& q = snap.particles;
      rep.mobile_diameter = rep.min_diameter = 0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        (q.is_fixed(i) ? rep.fixed : rep.mobile)++;
        const real d = 2 * q.radius[i];
        if (!q.is_fixed(i)) rep.mobile_diameter = std::max(rep.mobile_diameter, d);
        rep.min_diameter = i == 0 ? d : std::min(rep.min_diameter, d);
      }
    } else {
      rep.mobile = ins.count;
      if (fixed_prm) {
        dem::Particles scratch;  // geometry only: cheap, and the count is exact
        rep.fixed = build_fixed_bed(scratch, *fixed_prm, domain, density, 0).count;
      }
    }
    return rep;
  }

  if (!from.empty()) {
    load_initial_state(all, from, density);
    rep.from = from;
    for (std::size_t i = 0; i < all.size(); ++i) (all.is_fixed(i) ? rep.fixed : rep.mobile)++;
    log::info("[bed.initial] {} fixed and {} mobile grains from {}; the [bed] stages are skipped",
              rep.fixed, rep.mobile, from.string());
    sys.particles() = all;
    sys.init();
    sys.set_time(0);
    return rep;
  }
  if (fixed_prm)
    log::info("[bed.fixed] {} fixed grains in {} layer(s) of {}, top at y = {:.4g} m "
              "(rows along {}, spacing {:.4g} x {:.4g} m)",
              fixed_info.count, fixed_prm->layers, fixed_info.per_layer, fixed_info.top,
              fixed_info.row_axis == 0 ? "x" : "z", fixed_info.along_spacing,
              fixed_info.row_spacing);
  insert_random(all, ins, domain, density, static_cast<std::int64_t>(all.size()));
  rep.mobile = ins.count;

  // Settle: inside the gate (a narrower box with walls in x) when there is one.
  dem::Domain settle_dom = sys.domain();
  dem::Particles outside;
  dem::Particles& held = sys.particles();
  held.clear();
  if (gate) {
    settle_dom.lo.x = gate->lo;
    settle_dom.hi.x = gate->hi;
    settle_dom.periodic_x = false;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const bool in = all.x[i] >= gate->lo && all.x[i] <= gate->hi;
      append(in ? held : outside, all, i);
    }
    log::info("[bed.gate] walls at x = {:.4g} and {:.4g} m hold the grains while they settle",
              gate->lo, gate->hi);
  } else {
    held = all;
  }
  const dem::Domain full = sys.domain();
  sys.set_domain(settle_dom);
  sys.init();
  rep.settled = settle(sys, settle_prm, "bed.settle");

  if (gate) {
    for (std::size_t i = 0; i < outside.size(); ++i) append(sys.particles(), outside, i);
    sys.set_domain(full);
    sys.init();
    log::info("[bed.gate] gate removed: {} grains released into the whole domain", rep.mobile);
  }
  sys.set_time(0);
  return rep;
}

}  // namespace sandflow::cases
