// Reading the DEM sections of the config, the quantities derived from them (masses, time-step
// check), and the checkpoint of the complete DEM state.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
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
  const std::string model =
      d.choice("contact_model", "clamped", {"clamped", "lammps_hooke_history", "hertz_mindlin"});
  prm.contact_model = model == "clamped"                ? ContactModel::clamped
                      : model == "lammps_hooke_history" ? ContactModel::lammps_hooke_history
                                                        : ContactModel::hertz_mindlin;
  const bool hertz = prm.contact_model == ContactModel::hertz_mindlin;
  if (hertz) prm.impact_speed = d.real("impact_speed", prm.impact_speed, positive());
  else if (d.has("impact_speed"))
    d.fail("impact_speed", "is read only with contact_model = \"hertz_mindlin\" (the linear "
                           "models' contact time does not depend on the impact speed)");

  SleepParams& sl = prm.sleep;
  sl.on = d.boolean("sleep", false);
  const char* sleep_keys[] = {"sleep_speed", "sleep_force", "wake_force", "sleep_steps"};
  if (sl.on) {
    sl.speed = d.real("sleep_speed", sl.speed, positive());
    sl.force = d.real("sleep_force", sl.force, positive());
    sl.wake_force = d.real("wake_force", sl.wake_force, positive());
    if (sl.wake_force < sl.force)
      d.fail("wake_force", fmt::format("= {:g} must be at least sleep_force = {:g} (a grain put "
                                       "to sleep would wake at once)", sl.wake_force, sl.force));
    sl.steps = d.integer("sleep_steps", sl.steps, between(1, 65535));
  } else {
    for (const char* key : sleep_keys)
      if (d.has(key)) d.fail(key, "is read only with sleep = true");
  }

  Section m = cfg.section("material");
  Material& mat = out.material;
  mat.density = m.real("density", 2500.0, positive());
  // Each model's own stiffness keys; the other model's are an error, not silently unused.
  for (const char* key : hertz ? std::vector<const char*>{"k_n", "k_t"}
                               : std::vector<const char*>{"youngs_modulus", "poisson_ratio"})
    if (m.has(key))
      m.fail(key, hertz ? "is a stiffness of the linear models: contact_model = "
                          "\"hertz_mindlin\" takes youngs_modulus and poisson_ratio"
                        : "is read only with [dem] contact_model = \"hertz_mindlin\"");
  if (hertz) {
    mat.youngs_modulus = m.require_real("youngs_modulus", positive());
    mat.poisson_ratio = m.real("poisson_ratio", mat.poisson_ratio, Range{0.0, 0.5, false, true});
  } else {
    mat.k_n = m.real("k_n", 200.0, positive());
    mat.k_t = m.real("k_t", 2.0 / 7.0 * mat.k_n, positive());
  }
  mat.restitution = m.real("restitution", 0.3, between(min_restitution, 1.0));
  mat.friction = m.real("friction", 0.4, non_negative());
  mat.tangential_damping = m.real("tangential_damping", 0.5, non_negative());
  mat.rolling_friction = m.real("rolling_friction", 0.0, non_negative());
  if (mat.rolling_friction > 0) {
    if (prm.contact_model == ContactModel::lammps_hooke_history)
      m.fail("rolling_friction", "is not available with [dem] contact_model = "
                                 "\"lammps_hooke_history\" (the law that replays LAMMPS' own)");
    mat.rolling_damping = m.real("rolling_damping", mat.rolling_damping, between(0.0, 1.0));
  } else if (m.has("rolling_damping")) {
    m.fail("rolling_damping", "is read only with rolling_friction > 0");
  }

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
  // hc_ components per pair (xi_t, then theta_r with rolling resistance).
  std::vector<std::int64_t> ids;
  std::vector<real> h;
  each_row_spring([&](const PairKey& k, const Spring& v) {
    ids.insert(ids.end(), {k.a, k.b});
    h.insert(h.end(), v.begin(), v.begin() + hc_);
  });
  ids = gather_array(c, ids);
  h = gather_array(c, h);
  // Pairs listed from both sides (on one rank or across a boundary) come twice: once each.
  std::map<std::pair<std::int64_t, std::int64_t>, Spring> pairs;
  for (std::size_t q = 0; q < ids.size() / 2; ++q) {
    Spring v{};
    std::copy_n(h.begin() + hc_ * q, hc_, v.begin());
    pairs[{ids[2 * q], ids[2 * q + 1]}] = v;
  }
  ids.clear();
  h.clear();
  for (const auto& [k, v] : pairs) {
    ids.insert(ids.end(), {k.first, k.second});
    h.insert(h.end(), v.begin(), v.begin() + hc_);
  }
  w.put("dem/spring_pairs", ids);
  w.put("dem/springs", h);
  w.put("dem/spring_components", static_cast<std::uint64_t>(hc_));
  w.put("dem/entries", c.sum(static_cast<std::int64_t>(nl_.entries())));
  w.put("dem/walls", static_cast<std::uint64_t>(walls_.size()));
  w.put("dem/wall_history", gather_array(c, wall_hist_));
  // Sleeping on one rank: the skipped groups' tallies, so that a restart skips what the run
  // would have skipped (decomposed, the first step after a restart passes every group).
  if (prm_.sleep.on && !decomposed() && tallies_valid_) {
    std::vector<real> t = group_nc_;
    t.insert(t.end(), group_ov_.begin(), group_ov_.end());
    w.put("dem/sleep_tallies", t);
  }
}

void System::load(const ArchiveReader& r) {
  Particles all;
  Particles::for_each_array(all, [&r](const char* name, auto& a) {
    const std::string key = std::string("dem/p/") + name;
    if (r.has(key) || !Particles::optional_array(name)) r.get(key, a);
  });
  all.rest.resize(all.id.size());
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
  // Checkpoints written before rolling resistance existed hold 3 components per pair.
  const std::size_t hc = r.has("dem/spring_components") ? r.get<std::uint64_t>("dem/spring_components") : 3;
  if (hc != hc_)
    throw InputError(fmt::format(
        "{}: the checkpoint holds {} spring components per contact, the config needs {} ({}): "
        "[material] rolling_friction cannot be switched on or off in a restart",
        r.source(), hc, hc_, hc_ == 6 ? "with rolling resistance" : "without rolling resistance"));
  const std::unordered_set<std::int64_t> here(hist_ids_.begin(), hist_ids_.end());
  saved_.clear();
  for (std::size_t q = 0; q < ids.size() / 2; ++q)
    if (here.count(ids[2 * q]) && here.count(ids[2 * q + 1])) {
      Spring v{};
      std::copy_n(h.begin() + hc * q, hc, v.begin());
      saved_[{ids[2 * q], ids[2 * q + 1]}] = v;
    }
  restore_springs();
  saved_.clear();
  std::vector<real> wh;
  r.get("dem/wall_history", wh);
  wall_hist_ = select(wh, mine, hc_ * walls_.size());
  hist_walls_ = walls_;
  tallies_valid_ = false;
  if (prm_.sleep.on && !decomposed() && r.has("dem/sleep_tallies")) {
    const std::vector<real> t = r.get_vector<real>("dem/sleep_tallies");
    const std::size_t ng = nl_.groups();
    if (t.size() == 2 * ng) {
      group_nc_.assign(t.begin(), t.begin() + ng);
      group_ov_.assign(t.begin() + ng, t.end());
      tallies_valid_ = true;
    }
  }
}

void System::setup_derived() {
  const std::size_t n = p_.size();
  if (mat_.size() == 0) throw InputError("DEM: no material defined ([material])");
  const Vec3 L = dom_.length();
  for (int a = 0; a < 3; ++a)
    if (!(L[a] > 0)) throw InputError(fmt::format("[domain] hi must exceed lo on axis {}", a));
  real rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p_.radius[i] > 0)) throw InputError(fmt::format("DEM: grain {} has radius <= 0", p_.id[i]));
    if (p_.material[i] >= mat_.size())
      throw InputError(fmt::format("DEM: grain {} has material {} of {}", p_.id[i], p_.material[i],
                                   mat_.size()));
    rmax = std::max(rmax, p_.radius[i]);
    if (!prm_.sleep.on) p_.rest[i] = 0;  // a run without sleeping wakes every grain
  }
  rmax = comm().max(rmax);  // the same skin and cut-off on every rank
  skin_ = prm_.skin * 2 * rmax;
  // Minimum image needs each periodic length to be at least twice the list cut-off.
  const real cut = cutoff_ = 2 * rmax + skin_;
  if ((dom_.periodic_x && L.x < 2 * cut) || (dom_.periodic_z && L.z < 2 * cut))
    throw InputError(fmt::format("[domain] a periodic length is below 2 (d_max + skin) = {} m", 2 * cut));
  if (decomposed()) {
    // Ghosts come from the next slab only: each slab must span the list's cut-off.
    const std::vector<real>& c = dec_->cuts();
    if (!dom_.periodic_z || c.front() != dom_.lo.z || c.back() != dom_.hi.z)
      throw InputError("[domain] the grains are decomposed in z slabs of a periodic z: set "
                       "periodic_z = true (or run on one rank)");
    if (dec_->thinnest() < cut)
      throw InputError(fmt::format(
          "{} ranks cut the grains' domain into z slabs of {:.4g} m, thinner than the neighbour "
          "cut-off d_max + skin = {:.4g} m: run on at most {} ranks",
          comm().size(), dec_->thinnest(), cut, static_cast<int>(L.z / cut)));
  }
  walls_ = walls_of(dom_);
  pair_kn_.clear(); pair_kt_.clear(); pair_mu_.clear(); pair_td_.clear(); pair_g2_.clear();
  pair_mur_.clear(); pair_etar_.clear();
  const ContactModel cm = prm_.contact_model;
  const bool rolling = materials_roll();
  if (rolling && cm == ContactModel::lammps_hooke_history)
    throw InputError("[material] rolling_friction > 0 is not available with [dem] contact_model = "
                     "\"lammps_hooke_history\"");
  if (rolling != (hc_ == 6)) {
    // Rolling resistance switched on or off between inits: the tangential springs stay, the
    // rolling ones start from (or go to) zero. The slot arrays are component-major (append or
    // drop the last three components), the wall springs per (grain, wall) change stride.
    const std::size_t from = hc_, to = rolling ? 6 : 3;
    if (hist_.size() == from * nl_.slots()) hist_.resize(to * nl_.slots(), 0);
    if (prev_.hist.size() == from * prev_.nbr.size()) prev_.hist.resize(to * prev_.nbr.size(), 0);
    const std::size_t nw = hist_walls_.size();
    if (nw > 0 && wall_hist_.size() % (from * nw) == 0) {
      const std::size_t per = wall_hist_.size() / from;  // (grain, wall) entries
      std::vector<real> w(to * per, 0);
      for (std::size_t e = 0; e < per; ++e)
        std::copy_n(&wall_hist_[from * e], 3, &w[to * e]);
      wall_hist_.swap(w);
    }
    for (auto& [key, h] : saved_) std::fill(h.begin() + 3, h.end(), real(0));
    hc_ = to;
  }
  for (const PairCoefficients& c : mat_.pairs()) {
    if (cm == ContactModel::hertz_mindlin && !(c.k_hz > 0))
      throw InputError("[dem] contact_model = \"hertz_mindlin\" needs every material's "
                       "youngs_modulus > 0");
    pair_kn_.push_back(model_normal_stiffness(cm, c));
    pair_g2_.push_back(model_damping_factor(cm, c));
    pair_kt_.push_back(model_tangential_stiffness(cm, c));
    pair_mu_.push_back(c.friction);
    pair_td_.push_back(c.tangential_damping);
    if (rolling) {
      pair_mur_.push_back(c.rolling_friction);
      pair_etar_.push_back(c.rolling_damping);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (p_.is_fixed(i)) {
      p_.vx[i] = p_.vy[i] = p_.vz[i] = 0;
      p_.wx[i] = p_.wy[i] = p_.wz[i] = 0;
    }
  inverse_masses();
}

void System::inverse_masses() {
  const std::size_t n = p_.size();
  inv_m_.resize(n);
  inv_i_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_m_[i] = 1 / p_.mass[i];
    inv_i_[i] = 1 / p_.inertia[i];
  }
}

real System::min_contact_time() const {
  // The lightest and the smallest grain of each material against its like: both shorten the
  // contact (Hertz-Mindlin's t_c grows with m_eff^(2/5) and falls with R*^(1/5)).
  std::vector<real> mmin(mat_.size(), 0), rmin(mat_.size(), 0);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.is_fixed(i)) continue;
    real& m = mmin[p_.material[i]];
    real& r = rmin[p_.material[i]];
    m = m == 0 ? p_.mass[i] : std::min(m, p_.mass[i]);
    r = r == 0 ? p_.radius[i] : std::min(r, p_.radius[i]);
  }
  real tc = 0;
  for (std::size_t k = 0; k < mat_.size(); ++k) {
    if (mmin[k] == 0) continue;
    const real t = model_contact_time(prm_.contact_model, mat_.pair(k, k), 0.5 * mmin[k],
                                      0.5 * rmin[k], prm_.impact_speed);
    tc = tc == 0 ? t : std::min(tc, t);
  }
  // The lightest grains of all ranks (0: no mobile grains anywhere).
  const real all = comm().min(tc > 0 ? tc : std::numeric_limits<real>::infinity());
  return std::isinf(all) ? 0 : all;
}

void System::check_time_step() const {
  const real tc = min_contact_time();
  if (tc > 0 && prm_.dt > tc / 50 && !prm_.allow_large_dt)
    throw InputError(fmt::format(
        "[dem] dt = {:g} s exceeds t_c/50 = {:g} s (t_c = {:g} s, the grain-grain contact time of "
        "the lightest grains{}); reduce it or set [dem] allow_large_dt = true",
        prm_.dt, tc / 50, tc,
        prm_.contact_model == ContactModel::hertz_mindlin
            ? fmt::format(" at [dem] impact_speed = {:g} m/s", prm_.impact_speed)
            : std::string()));
}

}  // namespace sandflow::dem
