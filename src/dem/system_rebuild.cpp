// The neighbour rebuild: wrap, (re-)sort, list and springs carried over by grain-id pair.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "dem/pair_kernel.hpp"
#include "dem/system.hpp"

namespace sandflow::dem {

void System::wrap_positions() {
  const Vec3 L = dom_.length();
  auto wrap = [](std::vector<real>& x, real lo, real len) {
    for (auto& v : x) {
      v -= len * std::floor((v - lo) / len);
      if (v >= lo + len) v -= len;  // round-off at the upper end
      if (v < lo) v = lo;
    }
  };
  if (dom_.periodic_x) wrap(p_.x, dom_.lo.x, L.x);
  if (dom_.periodic_z) wrap(p_.z, dom_.lo.z, L.z);
}

void System::collect_history() {
  saved_.clear();
  each_row_spring([this](const PairKey& k, const Spring& h) { saved_[k] = h; });
}

void System::rebuild(bool allow_sort, bool dedupe) {
  const std::size_t nw = walls_.size(), hw = hc_ * nw;  // wall springs per grain
  // On one rank the new rows take their springs from the previous rows directly (in parallel);
  // decomposed, grains change owner and carry their springs by id pair (saved_), as do ids too
  // sparse to index a table by.
  const std::size_t span = decomposed() ? 0 : id_span();
  const bool from_rows = span > 0;
  if (!from_rows) collect_history();
  ghosts_.clear();
  // Wall springs: reset when the walls changed (set_domain between inits), else they follow
  // the grains by id when grains were changed from outside.
  auto same = [](const Wall& a, const Wall& b) {
    return a.axis == b.axis && a.position == b.position && a.normal == b.normal;
  };
  if (!std::equal(walls_.begin(), walls_.end(), hist_walls_.begin(), hist_walls_.end(), same)) {
    wall_hist_.assign(hw * p_.size(), 0);
    hist_walls_ = walls_;
  } else if (hist_owned_ != p_.size() ||
             !std::equal(p_.id.begin(), p_.id.end(), hist_ids_.begin())) {
    std::unordered_map<std::int64_t, std::size_t> old;
    for (std::size_t i = 0; i < hist_owned_; ++i) old[hist_ids_[i]] = i;
    std::vector<real> w(hw * p_.size(), 0);
    if (wall_hist_.size() == hw * hist_owned_)
      for (std::size_t i = 0; i < p_.size(); ++i) {
        auto it = old.find(p_.id[i]);
        if (it == old.end()) continue;
        std::copy_n(&wall_hist_[hw * it->second], hw, &w[hw * i]);
      }
    wall_hist_.swap(w);
  }
  wrap_positions();
  if (decomposed()) migrate(dedupe);
  const std::size_t n = p_.size();
  if (allow_sort) {
    CellGrid g;
    real rmax = 0;
    for (auto r : p_.radius) rmax = std::max(rmax, r);
    g.setup(dom_, 2 * rmax + skin_);
    const auto order = cell_order(p_, g);
    p_.permute(order);
    std::vector<real> w(wall_hist_.size());
    for (std::size_t i = 0; i < n; ++i)
      std::copy_n(&wall_hist_[hw * order[i]], hw, &w[hw * i]);
    wall_hist_.swap(w);
    last_sort_ = step_;
  }
  inverse_masses();
  rx_ = p_.x;
  ry_ = p_.y;
  rz_ = p_.z;
  if (decomposed()) exchange_ghosts();
  if (from_rows) {
    prev_.rows = nl_.rows();
    prev_.lanes = nl_.lanes();
    prev_.length.swap(nl_.length);
    prev_.group_start.swap(nl_.group_start);
    prev_.nbr.swap(nl_.nbr);
    prev_.hist.swap(hist_);
    prev_.ids.swap(hist_ids_);
  }
  build_from_reference();
  if (from_rows) restore_from_previous(span);
  else restore_springs();
  tallies_valid_ = false;  // new groups
  ++rebuilds_;
}

std::size_t System::id_span() const {
  std::int64_t top = -1;
  bool negative = false;
  for (const std::vector<std::int64_t>* ids : {&hist_ids_, &p_.id})
    for (auto id : *ids) {
      top = std::max(top, id);
      negative = negative || id < 0;
    }
  // Ids are dense in every case sandflow sets up.
  const std::size_t span = static_cast<std::size_t>(top + 1);
  return negative || span > 8 * (hist_ids_.size() + p_.size()) + 1024 ? 0 : span;
}

void System::restore_from_previous(std::size_t span) {
  // The spring of pair (a, b) is in a's previous row, or (a without one: a new or a fixed grain
  // until now) the opposite of the one in b's: the values the map by id pair would give.
  const PreviousRows& o = prev_;
  if (o.rows == 0 || o.nbr.empty()) return;
  row_of_.assign(span, -1);
  for (std::size_t r = 0; r < o.rows; ++r) row_of_[o.ids[r]] = static_cast<std::int32_t>(r);
  const std::size_t ks = o.nbr.size(), k = nl_.slots(), hc = hc_;
  const auto find = [&o, ks, hc](std::int32_t r, std::int64_t id, real* h) {
    const std::size_t row = static_cast<std::size_t>(r);
    const std::size_t s0 = o.group_start[row / o.lanes] + row % o.lanes;
    for (std::size_t m = 0; m < o.length[row]; ++m) {
      const std::size_t s = s0 + m * o.lanes;
      if (o.ids[o.nbr[s]] != id) continue;
      for (std::size_t c = 0; c < hc; ++c) h[c] = o.hist[c * ks + s];
      return true;
    }
    return false;
  };
#pragma omp parallel for schedule(static) num_threads(threads())
  for (std::size_t i = 0; i < nl_.rows(); ++i) {
    const std::int64_t a = hist_ids_[i];
    const std::int32_t ra = row_of_[a];
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const std::size_t s = nl_.slot(i, m);
      const std::int64_t b = hist_ids_[nl_.nbr[s]];
      real h[6];
      if (!(ra >= 0 && find(ra, b, h))) {
        const std::int32_t rb = row_of_[b];
        if (!(rb >= 0 && find(rb, a, h))) continue;
        for (std::size_t c = 0; c < hc; ++c) h[c] = -h[c];
      }
      for (std::size_t c = 0; c < hc; ++c) hist_[c * k + s] = h[c];
    }
  }
}

void System::restore_springs() {
  // Carry the springs over by id pair.
  if (saved_.empty()) return;
  for (std::size_t i = 0; i < nl_.rows(); ++i)
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const std::size_t s = nl_.slot(i, m);
      const std::int64_t a = hist_ids_[i], b = hist_ids_[nl_.nbr[s]];
      const real sign = a < b ? 1 : -1;
      auto it = saved_.find(a < b ? PairKey{a, b} : PairKey{b, a});
      if (it == saved_.end()) continue;
      Spring h = it->second;
      for (real& v : h) v *= sign;
      set_spring(s, h);
    }
}

real System::mass_of(std::size_t j) const {
  return j < p_.size() ? p_.mass[j] : ghosts_.mass[j - p_.size()];
}
bool System::fixed_of(std::size_t j) const {
  return j < p_.size() ? p_.is_fixed(j) : ghosts_.is_fixed(j - p_.size());
}
std::size_t System::material_of(std::size_t j) const {
  return j < p_.size() ? p_.material[j] : ghosts_.material[j - p_.size()];
}

void System::build_from_reference() {
  const std::size_t n = p_.size(), n_all = n + ghosts_.size();
  rad_ = p_.radius;
  rad_.insert(rad_.end(), ghosts_.radius.begin(), ghosts_.radius.end());
  nl_.build(n, n_all, p_.kind.data(), rad_.data(), rx_.data(), ry_.data(), rz_.data(), dom_, skin_,
            pair_pass_lanes(), threads());
  hist_ids_ = p_.id;
  hist_ids_.insert(hist_ids_.end(), ghosts_.id.begin(), ghosts_.id.end());
  // Equal mobile grains (owned and ghosts): eta_n takes two values per material pair, against a
  // mobile grain (m_eff = m/2) and against a fixed one (m_eff = m), computed as the kernel would
  // (not under Hertz-Mindlin: there eta_n also depends on the overlap).
  pair_eta_mobile_.clear();
  pair_eta_fixed_.clear();
  real m0 = -1;
  bool uniform = true;
  for (std::size_t j = 0; j < n_all && uniform; ++j) {
    if (fixed_of(j)) continue;
    if (m0 < 0) m0 = mass_of(j);
    uniform = mass_of(j) == m0;
  }
  if (uniform && m0 > 0 && prm_.contact_model != ContactModel::hertz_mindlin)
    for (std::size_t t = 0; t < pair_kn_.size(); ++t) {
      pair_eta_mobile_.push_back(pair_g2_[t] * std::sqrt(m0 * m0 / (m0 + m0) * pair_kn_[t]));
      pair_eta_fixed_.push_back(pair_g2_[t] * std::sqrt(m0 * pair_kn_[t]));
    }
  hist_owned_ = n;
  wall_hist_.resize(hc_ * walls_.size() * n, 0);
  // Grains that may touch a wall before the next rebuild (none moves more than skin/2); the
  // others' wall springs are zero, as they are not in contact now.
  const std::size_t nw = walls_.size();
  wall_near_.clear();
  for (std::size_t i = 0; i < n && nw > 0; ++i) {
    const real ref[3] = {rx_[i], ry_[i], rz_[i]};
    bool near = false;
    for (std::size_t w = 0; w < nw; ++w) {
      const Wall& W = walls_[w];
      const bool reach = p_.radius[i] - W.normal * (ref[W.axis] - W.position) > -skin_;
      near = near || reach;
      if (!reach) std::fill_n(&wall_hist_[hc_ * (nw * i + w)], hc_, real(0));
    }
    if (near && !p_.is_fixed(i)) wall_near_.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t slots = nl_.slots();
  hist_.assign(hc_ * slots, 0);
  row_springs_.assign(slots / nl_.lanes(), 1);  // restore_springs fills some: check every row once
  const bool multi = mat_.size() > 1;
  ptype_.assign(multi ? slots : 0, 0);
  listed_pairs_ = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const std::size_t s = nl_.slot(i, m);
      const std::uint32_t j = nl_.nbr[s];
      listed_pairs_ += fixed_of(j) ? 1 : 0.5;  // listed once (in the mobile row) or twice
      if (multi) ptype_[s] = static_cast<std::uint32_t>(p_.material[i] * mat_.size() + material_of(j));
    }
}

}  // namespace sandflow::dem
