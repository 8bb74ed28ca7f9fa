// Reading the DEM sections of the config, and the checkpoint of the complete DEM state.
#include <fmt/format.h>

#include <map>
#include <unordered_set>

#include "core/error.hpp"
#include "dem/system.hpp"
#include "core/archive.hpp"

namespace sandflow::dem {

DemSetup read_dem_setup(Config& cfg) {
  DemSetup out;
  DemParams& prm = out.params;
  Section d = cfg.section("dem");
  prm.dt = d.real("dt", prm.dt, positive());
  prm.skin = d.real("skin", prm.skin, positive());
  prm.sort_interval = d.integer("sort_interval", prm.sort_interval, non_negative());
  const auto g = d.vec3("gravity", {prm.gravity.x, prm.gravity.y, prm.gravity.z});
  prm.gravity = {g[0], g[1], g[2]};
  prm.allow_large_dt = d.boolean("allow_large_dt", false);
  prm.contact_model = d.choice("contact_model", "clamped", {"clamped", "lammps_hooke_history"}) ==
                              "clamped"
                          ? ContactModel::clamped
                          : ContactModel::lammps_hooke_history;

  Section m = cfg.section("material");
  Material& mat = out.material;
  mat.density = m.real("density", 2500.0, positive());
  mat.k_n = m.real("k_n", 200.0, positive());
  mat.k_t = m.real("k_t", 2.0 / 7.0 * mat.k_n, positive());
  mat.restitution = m.real("restitution", 0.3, between(min_restitution, 1.0));
  mat.friction = m.real("friction", 0.4, non_negative());
  mat.tangential_damping = m.real("tangential_damping", 0.5, non_negative());

  Section s = cfg.section("domain");
  const auto lo = s.require_vec3("lo");
  const auto hi = s.require_vec3("hi");
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      s.fail("hi", fmt::format("hi[{}] = {} must exceed lo[{}] = {}", a, hi[a], a, lo[a]));
  Domain& dom = out.domain;
  dom.lo = {lo[0], lo[1], lo[2]};
  dom.hi = {hi[0], hi[1], hi[2]};
  dom.periodic_x = s.boolean("periodic_x", true);
  dom.periodic_z = s.boolean("periodic_z", true);
  dom.wall_bottom = s.boolean("wall_bottom", true);
  dom.wall_top = s.boolean("wall_top", false);
  return out;
}

void System::configure(const DemSetup& setup) {
  set_params(setup.params);
  mat_.clear();
  mat_.add(setup.material);
  dom_ = setup.domain;
}

void System::set_from_config(Config& cfg) { configure(read_dem_setup(cfg)); }

namespace {

// Every rank's values of one per-grain array, on the root in rank order (the order of
// System::gathered()); ids and small integers travel exactly as doubles.
template <class T>
std::vector<T> gather_array(const Comm& c, const std::vector<T>& a) {
  if (c.size() == 1) return a;
  const std::vector<double> all = c.gather(std::vector<double>(a.begin(), a.end()));
  return std::vector<T>(all.begin(), all.end());
}

template <class T>
std::vector<T> select(const std::vector<T>& a, const std::vector<std::uint32_t>& idx, std::size_t per = 1) {
  std::vector<T> out;
  out.reserve(per * idx.size());
  for (const auto i : idx) out.insert(out.end(), a.begin() + per * i, a.begin() + per * (i + 1));
  return out;
}

}  // namespace

void System::save(ArchiveWriter& w) const {
  // Collective. The grains of every rank go to the root in rank order, each rank's in its own:
  // restarted on as many ranks, each rank takes back its grains in their order and continues
  // bit for bit; on another number of ranks each takes the grains of its slab.
  const Comm& c = comm();
  Particles::for_each_array(p_, [&](const char* name, const auto& a) {
    w.put(std::string("dem/p/") + name, gather_array(c, a));
  });
  w.put("dem/time", time_);
  w.put("dem/step", step_);
  w.put("dem/last_sort", last_sort_);
  w.put("dem/rebuilds", rebuilds_);
  w.put("dem/contacts", c.sum(contacts_));
  w.put("dem/max_overlap", c.max(max_overlap_));
  const std::size_t n = p_.size();
  for (auto [name, a] : {std::pair{"dem/ref_x", &rx_}, {"dem/ref_y", &ry_}, {"dem/ref_z", &rz_}})
    w.put(name, gather_array(c, std::vector<real>(a->begin(), a->begin() + n)));
  // The springs by id pair, (smaller id, larger id) with the smaller one's spring, each pair
  // once and sorted: the list rebuilt from the reference positions finds them on any ranks.
  std::vector<std::int64_t> ids;
  std::vector<real> h;
  each_row_spring([&](const PairKey& k, const Vec3& v) {
    ids.insert(ids.end(), {k.a, k.b});
    h.insert(h.end(), {v.x, v.y, v.z});
  });
  ids = gather_array(c, ids);
  h = gather_array(c, h);
  // Pairs listed from both sides (on one rank or across a boundary) come twice: once each.
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> pairs;
  for (std::size_t q = 0; q < ids.size() / 2; ++q)
    pairs[{ids[2 * q], ids[2 * q + 1]}] = {h[3 * q], h[3 * q + 1], h[3 * q + 2]};
  ids.clear();
  h.clear();
  for (const auto& [k, v] : pairs) {
    ids.insert(ids.end(), {k.first, k.second});
    h.insert(h.end(), {v.x, v.y, v.z});
  }
  w.put("dem/spring_pairs", ids);
  w.put("dem/springs", h);
  w.put("dem/entries", c.sum(static_cast<std::int64_t>(nl_.entries())));
  w.put("dem/walls", static_cast<std::uint64_t>(walls_.size()));
  w.put("dem/wall_history", gather_array(c, wall_hist_));
}

void System::load(const ArchiveReader& r) {
  Particles all;
  Particles::for_each_array(all, [&r](const char* name, auto& a) {
    r.get(std::string("dem/p/") + name, a);
  });
  time_ = r.get<real>("dem/time");
  step_ = r.get<long>("dem/step");
  last_sort_ = r.get<long>("dem/last_sort");
  rebuilds_ = r.get<long>("dem/rebuilds");
  max_overlap_ = r.get<real>("dem/max_overlap");
  std::vector<real> rx, ry, rz;
  r.get("dem/ref_x", rx);
  r.get("dem/ref_y", ry);
  r.get("dem/ref_z", rz);
  // This rank's grains: those whose reference position (wrapped at the last rebuild) lies in
  // its slab, in the file's order.
  std::vector<std::uint32_t> mine;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (!decomposed() || dec_->owner(rz[i]) == comm().rank()) mine.push_back(static_cast<std::uint32_t>(i));
  all.permute(mine);
  p_ = std::move(all);
  rx_ = select(rx, mine);
  ry_ = select(ry, mine);
  rz_ = select(rz, mine);
  contacts_ = comm().is_root() ? r.get<real>("dem/contacts") : 0;  // the sum over the ranks
  setup_derived();
  if (r.get<std::uint64_t>("dem/walls") != walls_.size())
    throw InputError(fmt::format("{}: the checkpoint has {} DEM walls, the config gives {}",
                                 r.source(), r.get<std::uint64_t>("dem/walls"),
                                 walls_.size()));
  // The list from the saved reference positions is the list of the uninterrupted run, so the
  // saved springs go back into the slots of their pairs.
  ghosts_.clear();
  if (decomposed()) exchange_ghosts();
  build_from_reference();
  if (comm().sum(static_cast<std::int64_t>(nl_.entries())) != r.get<std::int64_t>("dem/entries"))
    throw RunError(fmt::format("{}: the DEM neighbour list rebuilt from the checkpoint differs "
                               "(config changed?)", r.source()));
  std::vector<std::int64_t> ids;
  std::vector<real> h;
  r.get("dem/spring_pairs", ids);
  r.get("dem/springs", h);
  const std::unordered_set<std::int64_t> here(hist_ids_.begin(), hist_ids_.end());
  saved_.clear();
  for (std::size_t q = 0; q < ids.size() / 2; ++q)
    if (here.count(ids[2 * q]) && here.count(ids[2 * q + 1]))
      saved_[{ids[2 * q], ids[2 * q + 1]}] = {h[3 * q], h[3 * q + 1], h[3 * q + 2]};
  restore_springs();
  saved_.clear();
  std::vector<real> wh;
  r.get("dem/wall_history", wh);
  wall_hist_ = select(wh, mine, 3 * walls_.size());
  hist_walls_ = walls_;
}

}  // namespace sandflow::dem
