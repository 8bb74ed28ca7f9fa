#include "cases/bed_preparation.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "cases/fixed_bed.hpp"
#include "cases/insertion.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "io/particle_snapshot.hpp"

namespace sandflow::cases {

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
  const auto snap = io::read_particle_snapshot(file);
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

namespace {

// Reads and checks every key of the [bed] stages and plans the counts; `open_from`: reads the
// initial-condition file for its counts and diameters too.
struct BedPlan {
  std::filesystem::path from;
  std::optional<FixedBedParams> fixed;
  std::optional<Gate> gate;
  SettleParams settle;
  InsertParams insert;
};

BedPlan read_plan(const dem::System& sys, Config& cfg, BedReport& rep, bool open_from) {
  BedPlan plan;
  const Box domain = sys.domain().box();
  Section bed = cfg.section("bed");
  if (bed.has_sub("initial")) plan.from = bed.sub("initial").string("from", "");
  // Every key is read (and so checked) even when the stages do not run.
  if (bed.has_sub("fixed")) plan.fixed = read_fixed_bed(bed.sub("fixed"));
  plan.gate = read_gate(bed, domain);
  plan.settle = read_settle(bed.sub("settle"));
  // The default insertion region: above the fixed bed, inside the gate, up to the domain top.
  const real density = sys.materials()[0].density;
  rep.bed_top = domain.lo.y;
  if (plan.fixed && plan.fixed->graded) {
    // Poured and settled at the run: its count is exact, its top the thickness asked for.
    rep.bed_top = domain.lo.y + plan.fixed->thickness;
    if (plan.from.empty()) rep.fixed = plan.fixed->graded_count(domain.length(0) * domain.length(2));
  } else if (plan.fixed) {
    dem::Particles scratch;  // geometry only: cheap, and the count is exact
    const FixedBedInfo info = build_fixed_bed(scratch, *plan.fixed, domain, density, 0);
    rep.bed_top = info.top;
    if (plan.from.empty()) rep.fixed = info.count;
  }
  Box region = domain;
  region.lo.y = rep.bed_top;
  if (plan.gate) {
    region.lo.x = plan.gate->lo;
    region.hi.x = plan.gate->hi;
  }
  // With an initial-condition file the insertion keys may be left out.
  if (plan.from.empty() || bed.has_sub("mobile"))
    plan.insert = read_insert(bed.sub("mobile"), domain, region);
  rep.mobile_diameter = plan.insert.size.d_max;
  const real fixed_min = !plan.fixed ? 0 : plan.fixed->graded ? plan.fixed->graded->d_min : plan.fixed->diameter;
  rep.min_diameter = plan.fixed ? std::min(plan.insert.size.d_min, fixed_min) : plan.insert.size.d_min;
  rep.from = plan.from;
  if (plan.from.empty()) {
    rep.mobile = plan.insert.count;
  } else if (open_from) {
    // The file is opened here too, so that `check` fails on a missing one and its counts and
    // diameters (time step, memory) are those of the grains the run will start from.
    const auto snap = io::read_particle_snapshot(plan.from);
    const auto& q = snap.particles;
    rep.mobile_diameter = rep.min_diameter = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      (q.is_fixed(i) ? rep.fixed : rep.mobile)++;
      const real d = 2 * q.radius[i];
      if (!q.is_fixed(i)) rep.mobile_diameter = std::max(rep.mobile_diameter, d);
      rep.min_diameter = i == 0 ? d : std::min(rep.min_diameter, d);
    }
  }
  return plan;
}

}  // namespace

void BedBuild::save(ArchiveWriter& w, const std::string& pre) const {
  w.put(pre + "gated", static_cast<int>(gated));
  const dem::Domain& d = settle_domain;
  w.put(pre + "settle_lo", std::vector<real>{d.lo.x, d.lo.y, d.lo.z});
  w.put(pre + "settle_hi", std::vector<real>{d.hi.x, d.hi.y, d.hi.z});
  w.put(pre + "settle_periodic", std::vector<int>{d.periodic_x, d.periodic_z, d.wall_bottom, d.wall_top});
  dem::Particles::for_each_array(outside, [&](const char* name, const auto& a) {
    w.put(pre + "outside/" + name, a);
  });
}

void BedBuild::load(const ArchiveReader& r, const std::string& pre) {
  gated = r.get<int>(pre + "gated") != 0;
  const auto lo = r.get_vector<real>(pre + "settle_lo"), hi = r.get_vector<real>(pre + "settle_hi");
  const auto f = r.get_vector<int>(pre + "settle_periodic");
  if (lo.size() != 3 || hi.size() != 3 || f.size() != 4)
    throw RunError(r.source() + ": malformed settling domain");
  settle_domain.lo = {lo[0], lo[1], lo[2]};
  settle_domain.hi = {hi[0], hi[1], hi[2]};
  settle_domain.periodic_x = f[0] != 0;
  settle_domain.periodic_z = f[1] != 0;
  settle_domain.wall_bottom = f[2] != 0;
  settle_domain.wall_top = f[3] != 0;
  dem::Particles::for_each_array(outside, [&](const char* name, auto& a) {
    const std::string key = pre + "outside/" + name;
    if (r.has(key) || !dem::Particles::optional_array(name)) r.get(key, a);
  });
  outside.rest.resize(outside.id.size());
}

BedBuild build_bed(dem::System& sys, Config& cfg) {
  BedBuild b;
  BedPlan plan = read_plan(sys, cfg, b.report, false);
  BedReport& rep = b.report;
  b.settle = plan.settle;
  b.full = sys.domain();
  const Box domain = sys.domain().box();
  const real density = sys.materials()[0].density;
  dem::Particles all;
  if (!plan.from.empty()) {
    load_initial_state(all, plan.from, density);
    rep.fixed = rep.mobile = 0;
    for (std::size_t i = 0; i < all.size(); ++i) (all.is_fixed(i) ? rep.fixed : rep.mobile)++;
    log::info("[bed.initial] {} fixed and {} mobile grains from {}; the [bed] stages are skipped",
              rep.fixed, rep.mobile, plan.from.string());
    sys.particles() = all;
    sys.init();
    sys.set_time(0);
    return b;
  }
  b.needs_settling = true;
  if (plan.fixed && plan.fixed->graded) {
    build_graded_fixed_bed(sys, all, *plan.fixed, plan.settle, density, 0);
  } else if (plan.fixed) {
    const FixedBedInfo info = build_fixed_bed(all, *plan.fixed, domain, density, 0);
    log::info("[bed.fixed] {} fixed grains in {} layer(s) of {}, top at y = {:.4g} m "
              "(rows along {}, spacing {:.4g} x {:.4g} m)",
              info.count, plan.fixed->layers, info.per_layer, info.top,
              info.row_axis == 0 ? "x" : "z", info.along_spacing, info.row_spacing);
  }
  insert_random(all, plan.insert, domain, density, static_cast<std::int64_t>(all.size()));

  // Settle inside the gate (a narrower box with walls in x) when there is one.
  dem::Domain settle_dom = sys.domain();
  dem::Particles& held = sys.particles();
  held.clear();
  if (plan.gate) {
    b.gated = true;
    settle_dom.lo.x = plan.gate->lo;
    settle_dom.hi.x = plan.gate->hi;
    settle_dom.periodic_x = false;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const bool in = all.x[i] >= plan.gate->lo && all.x[i] <= plan.gate->hi;
      append(in ? held : b.outside, all, i);
    }
    log::info("[bed.gate] walls at x = {:.4g} and {:.4g} m hold the grains while they settle",
              plan.gate->lo, plan.gate->hi);
  } else {
    held = all;
  }
  b.settle_domain = settle_dom;
  sys.set_domain(settle_dom);
  sys.init();
  sys.set_time(0);
  return b;
}

void release_bed(dem::System& sys, BedBuild& b) {
  if (!b.gated) return;
  for (std::size_t i = 0; i < b.outside.size(); ++i) append(sys.particles(), b.outside, i);
  b.outside.clear();
  sys.set_domain(b.full);
  sys.init();
  b.gated = false;
  log::info("[bed.gate] gate removed: {} mobile grains released into the whole domain",
            b.report.mobile);
}

void check_bed_time_step(const dem::System& sys, const BedReport& plan, Config& cfg) {
  Section dem = cfg.section("dem");
  if (sys.params().allow_large_dt || plan.min_diameter <= 0) return;
  const dem::Material& m = sys.materials()[0];
  const real d = plan.min_diameter;
  const real tc = dem::model_contact_time(sys.params().contact_model, sys.materials().pair(0, 0),
                                          m.density * pi / 12 * d * d * d, d / 4,
                                          sys.params().impact_speed);
  if (sys.dt() > tc / 50)
    dem.fail("dt", fmt::format("exceeds t_c / 50 = {:.4g} s (contact time t_c = {:.4g} s of two "
                               "grains of {:.4g} m); lower dt or set [dem] allow_large_dt = true",
                               tc / 50, tc, d));
}

BedReport prepare_bed(dem::System& sys, Config& cfg, bool run) {
  if (!run) {
    BedReport rep;
    read_plan(sys, cfg, rep, true);
    return rep;
  }
  BedBuild b = build_bed(sys, cfg);
  if (b.needs_settling) {
    b.report.settled = settle(sys, b.settle, "bed.settle");
    release_bed(sys, b);
  }
  sys.set_time(0);
  return b.report;
}

}  // namespace sandflow::cases
