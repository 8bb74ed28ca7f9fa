#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include <fmt/format.h>

#include "core/error.hpp"
#include "dem/contact.hpp"
#include "dem/pair_kernel.hpp"

namespace sandflow::dem {

int System::threads() const {
  // A parallel region costs microseconds (much more on a loaded machine): by default small
  // systems run on one thread. The results do not depend on it.
  if (threads_ > 0) return threads_;
  return p_.size() < 2048 ? 1 : omp_get_max_threads();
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
  for (const PairCoefficients& c : mat_.pairs()) {
    pair_kn_.push_back(c.k_n);
    pair_g2_.push_back(2.0 * model_damping_ratio(prm_.contact_model, c));  // damping_coefficient's 2 gamma
    pair_kt_.push_back(c.k_t);
    pair_mu_.push_back(c.friction);
    pair_td_.push_back(c.tangential_damping);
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
  std::vector<real> mmin(mat_.size(), 0);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.is_fixed(i)) continue;
    real& m = mmin[p_.material[i]];
    m = m == 0 ? p_.mass[i] : std::min(m, p_.mass[i]);
  }
  real tc = 0;
  for (std::size_t k = 0; k < mat_.size(); ++k) {
    if (mmin[k] == 0) continue;
    const PairCoefficients& c = mat_.pair(k, k);
    const real t = prm_.contact_model == ContactModel::clamped
                       ? contact_time(c.gamma, c.k_n, 0.5 * mmin[k])
                       : unclamped_contact_time(c.gamma_unclamped, c.k_n, 0.5 * mmin[k]);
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
        "the lightest grains); reduce it or set [dem] allow_large_dt = true",
        prm_.dt, tc / 50, tc));
}

void System::init() {
  if (!(prm_.dt > 0)) throw InputError("[dem] dt must be > 0");
  setup_derived();
  check_time_step();
  rebuild(prm_.sort_interval > 0, true);
  compute_forces(false, false);
}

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
  each_row_spring([this](const PairKey& k, const Vec3& h) { saved_[k] = h; });
}

void System::rebuild(bool allow_sort, bool dedupe) {
  const std::size_t nw = walls_.size();
  collect_history();
  ghosts_.clear();
  // Wall springs: reset when the walls changed (set_domain between inits), else they follow
  // the grains by id when grains were changed from outside.
  auto same = [](const Wall& a, const Wall& b) {
    return a.axis == b.axis && a.position == b.position && a.normal == b.normal;
  };
  if (!std::equal(walls_.begin(), walls_.end(), hist_walls_.begin(), hist_walls_.end(), same)) {
    wall_hist_.assign(3 * nw * p_.size(), 0);
    hist_walls_ = walls_;
  } else if (hist_owned_ != p_.size() ||
             !std::equal(p_.id.begin(), p_.id.end(), hist_ids_.begin())) {
    std::unordered_map<std::int64_t, std::size_t> old;
    for (std::size_t i = 0; i < hist_owned_; ++i) old[hist_ids_[i]] = i;
    std::vector<real> w(3 * nw * p_.size(), 0);
    if (wall_hist_.size() == 3 * nw * hist_owned_)
      for (std::size_t i = 0; i < p_.size(); ++i) {
        auto it = old.find(p_.id[i]);
        if (it == old.end()) continue;
        std::copy_n(&wall_hist_[3 * nw * it->second], 3 * nw, &w[3 * nw * i]);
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
      std::copy_n(&wall_hist_[3 * nw * order[i]], 3 * nw, &w[3 * nw * i]);
    wall_hist_.swap(w);
    last_sort_ = step_;
  }
  inverse_masses();
  rx_ = p_.x;
  ry_ = p_.y;
  rz_ = p_.z;
  if (decomposed()) exchange_ghosts();
  build_from_reference();
  restore_springs();
  ++rebuilds_;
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
      set_spring(s, {sign * it->second.x, sign * it->second.y, sign * it->second.z});
    }
}

void System::migrate(bool dedupe) {
  // Each grain whose (wrapped) centre left the slab goes to its owner with its wall springs and
  // every saved spring of its pairs: its row's, which is all of them when the other grain is
  // fixed (fixed grains have no rows). Blocks per destination: [grains, records..., springs,
  // (a, b, xi_t)...]. With `dedupe` (init: set-up code may have put the same grain on several
  // ranks) one copy of a grain is kept.
  const Comm& c = comm();
  const int me = c.rank(), P = c.size();
  const std::size_t n = p_.size(), nw = walls_.size(), rec = Particles::record_size();
  std::vector<int> dest(n);
  std::unordered_map<std::int64_t, int> leaving;
  std::vector<std::uint32_t> keep;
  std::vector<std::vector<double>> send(P);
  std::vector<std::size_t> springs_at(P, 0);  // where each block's spring count goes
  for (int r = 0; r < P; ++r)
    if (r != me) send[r].push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    dest[i] = dec_->owner(p_.z[i]);
    if (dest[i] == me) {
      keep.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    leaving[p_.id[i]] = dest[i];
    std::vector<double>& b = send[dest[i]];
    p_.pack(i, b);
    b.insert(b.end(), wall_hist_.begin() + 3 * nw * i, wall_hist_.begin() + 3 * nw * (i + 1));
    ++b[0];
  }
  for (int r = 0; r < P; ++r)
    if (r != me) {
      springs_at[r] = send[r].size();
      send[r].push_back(0);
    }
  auto put = [&](int r, const PairKey& key, const Vec3& h) {
    std::vector<double>& b = send[r];
    b.insert(b.end(), {static_cast<double>(key.a), static_cast<double>(key.b), h.x, h.y, h.z});
    ++b[springs_at[r]];
  };
  if (!leaving.empty())
    for (const auto& [key, h] : saved_) {
      const auto ia = leaving.find(key.a), ib = leaving.find(key.b);
      const int ra = ia == leaving.end() ? me : ia->second;
      const int rb = ib == leaving.end() ? me : ib->second;
      if (ra != me) put(ra, key, h);
      if (rb != me && rb != ra) put(rb, key, h);
    }
  const std::vector<double> got = dec_->exchange_all(send);

  p_.permute(keep);
  std::vector<real> w;
  w.reserve(3 * nw * keep.size());
  for (auto i : keep) w.insert(w.end(), wall_hist_.begin() + 3 * nw * i, wall_hist_.begin() + 3 * nw * (i + 1));
  std::unordered_set<std::int64_t> have;
  if (dedupe && !got.empty()) have.insert(p_.id.begin(), p_.id.end());
  std::size_t q = 0;
  while (q < got.size()) {
    const auto ng = static_cast<std::size_t>(got[q++]);
    for (std::size_t k = 0; k < ng; ++k, q += rec + 3 * nw) {
      const auto id = static_cast<std::int64_t>(got[q]);
      if (dedupe && !have.insert(id).second) continue;
      p_.unpack(&got[q]);
      w.insert(w.end(), got.begin() + q + rec, got.begin() + q + rec + 3 * nw);
    }
    const auto ns = static_cast<std::size_t>(got[q++]);
    for (std::size_t k = 0; k < ns; ++k, q += 5)
      saved_[{static_cast<std::int64_t>(got[q]), static_cast<std::int64_t>(got[q + 1])}] =
          {got[q + 2], got[q + 3], got[q + 4]};
  }
  wall_hist_.swap(w);
}

void System::exchange_ghosts() {
  // The grains within the list's cut-off of a slab end (by reference position) go to the
  // neighbour beyond it: the grain's record and its reference position. With two ranks both
  // ends face the same neighbour, which gets each grain once: minimum image finds the pair
  // across either end.
  const std::vector<int>& nb = dec_->neighbours();
  const int P = comm().size(), me = comm().rank();
  const int lower = (me + P - 1) % P, upper = (me + 1) % P;
  const real lo = dec_->lo(), hi = dec_->hi();
  ghost_send_.assign(nb.size(), {});
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const bool down = rz_[i] < lo + cutoff_, up = rz_[i] >= hi - cutoff_;
    for (std::size_t k = 0; k < nb.size(); ++k)
      if ((down && nb[k] == lower) || (up && nb[k] == upper))
        ghost_send_[k].push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t rec = Particles::record_size(), G = rec + 3;
  std::vector<std::vector<double>> send(nb.size()), recv;
  for (std::size_t k = 0; k < nb.size(); ++k)
    for (const std::uint32_t i : ghost_send_[k]) {
      p_.pack(i, send[k]);
      send[k].insert(send[k].end(), {rx_[i], ry_[i], rz_[i]});
    }
  dec_->exchange_neighbours_sized(send, recv);
  ghosts_.clear();
  ghost_recv_.resize(nb.size());
  for (std::size_t k = 0; k < nb.size(); ++k) {
    ghost_recv_[k] = recv[k].size() / G;
    for (std::size_t m = 0; m < recv[k].size(); m += G) {
      ghosts_.unpack(&recv[k][m]);
      rx_.push_back(recv[k][m + rec]);
      ry_.push_back(recv[k][m + rec + 1]);
      rz_.push_back(recv[k][m + rec + 2]);
    }
  }
}

void System::refresh_ghosts() {
  // Every step: the ghosts' positions and velocities, in the order of the last exchange.
  const std::size_t k = ghost_send_.size();
  gsend_.resize(k);
  grecv_.resize(k);
  for (std::size_t q = 0; q < k; ++q) {
    std::vector<double>& b = gsend_[q];
    b.clear();
    for (const std::uint32_t i : ghost_send_[q])
      b.insert(b.end(), {p_.x[i], p_.y[i], p_.z[i], p_.vx[i], p_.vy[i], p_.vz[i], p_.wx[i],
                         p_.wy[i], p_.wz[i]});
    grecv_[q].resize(9 * ghost_recv_[q]);
  }
  dec_->exchange_neighbours(gsend_, grecv_);
  Particles& g = ghosts_;
  std::size_t i = 0;
  for (std::size_t q = 0; q < k; ++q)
    for (std::size_t m = 0; m < grecv_[q].size(); m += 9, ++i) {
      const double* v = &grecv_[q][m];
      g.x[i] = v[0]; g.y[i] = v[1]; g.z[i] = v[2];
      g.vx[i] = v[3]; g.vy[i] = v[4]; g.vz[i] = v[5];
      g.wx[i] = v[6]; g.wy[i] = v[7]; g.wz[i] = v[8];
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
  // mobile grain (m_eff = m/2) and against a fixed one (m_eff = m), computed as the kernel would.
  pair_eta_mobile_.clear();
  pair_eta_fixed_.clear();
  real m0 = -1;
  bool uniform = true;
  for (std::size_t j = 0; j < n_all && uniform; ++j) {
    if (fixed_of(j)) continue;
    if (m0 < 0) m0 = mass_of(j);
    uniform = mass_of(j) == m0;
  }
  if (uniform && m0 > 0)
    for (std::size_t t = 0; t < pair_kn_.size(); ++t) {
      pair_eta_mobile_.push_back(pair_g2_[t] * std::sqrt(m0 * m0 / (m0 + m0) * pair_kn_[t]));
      pair_eta_fixed_.push_back(pair_g2_[t] * std::sqrt(m0 * pair_kn_[t]));
    }
  hist_owned_ = n;
  wall_hist_.resize(3 * walls_.size() * n, 0);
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
      if (!reach) std::fill_n(&wall_hist_[3 * (nw * i + w)], 3, real(0));
    }
    if (near && !p_.is_fixed(i)) wall_near_.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t slots = nl_.slots();
  hist_.assign(3 * slots, 0);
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

Vec3 System::spring(std::size_t s) const {
  const std::size_t k = nl_.slots();
  return {hist_[s], hist_[k + s], hist_[2 * k + s]};
}

void System::set_spring(std::size_t s, Vec3 h) {
  const std::size_t k = nl_.slots();
  hist_[s] = h.x;
  hist_[k + s] = h.y;
  hist_[2 * k + s] = h.z;
  row_springs_[s / nl_.lanes()] = 1;
}

template <ContactModel M, bool Update>
void System::forces(bool kick) {
  const std::size_t n = p_.size(), n_all = n + ghosts_.size();
  const std::size_t lanes = nl_.lanes(), stride = nl_.groups() * lanes;
  // Pack what the pair loop reads of a grain into one record of two cache lines, so that a
  // neighbour costs two adjacent lines, not ten arrays: position and radius, velocity and the
  // mass (the kernel derives eta_n from the pair's masses; a fixed grain's is stored as -1, it
  // counts as infinitely heavy), then r w. The ghosts' records follow the owned grains'.
  rec_.resize(n_all);
  acc_.resize(6 * stride);
  {
    GrainRecord* __restrict R = rec_.data();
    const auto pack = [](const Particles& q, std::size_t i) {
      return GrainRecord{{q.x[i], q.y[i], q.z[i], q.radius[i], q.vx[i], q.vy[i], q.vz[i],
                          q.is_fixed(i) ? -1 : q.mass[i], q.radius[i] * q.wx[i],
                          q.radius[i] * q.wy[i], q.radius[i] * q.wz[i], 0, 0, 0, 0, 0}};
    };
    const Particles& q = p_;
#pragma omp parallel for schedule(static) num_threads(threads())
    for (std::size_t i = 0; i < n; ++i) R[i] = pack(q, i);
    for (std::size_t k = 0; k < ghosts_.size(); ++k) R[n + k] = pack(ghosts_, k);
  }
  const GrainRecord* __restrict R = rec_.data();
  const PairCoefficients* pc = mat_.pairs().data();
  const Vec3 L = dom_.length();
  const real dt = prm_.dt;
  real nc = 0;
  real maxov = 0;

  // Pass 1, grain-grain: whole groups of rows per call, each grain's sum in its row order.
  const PairPass pass{R->v, nl_.length.data(), nl_.group_length.data(),
                      nl_.group_start.data(), nl_.nbr.data(),
                      mat_.size() > 1 ? ptype_.data() : nullptr, pair_kn_.data(), pair_kt_.data(),
                      pair_mu_.data(), pair_td_.data(), pair_g2_.data(),
                      pair_eta_mobile_.empty() ? nullptr : pair_eta_mobile_.data(),
                      pair_eta_fixed_.empty() ? nullptr : pair_eta_fixed_.data(), hist_.data(), row_springs_.data(), nl_.slots(), acc_.data(),
                      stride, n, dom_.periodic_x ? L.x : 0, dom_.periodic_x ? 1 / L.x : 0,
                      dom_.periodic_z ? L.z : 0, dom_.periodic_z ? 1 / L.z : 0, dt, Update,
                      M == ContactModel::lammps_hooke_history};
  constexpr std::size_t chunk = 64;  // groups per call
  const std::size_t ng = nl_.groups();
  const std::size_t nchunks = (ng + chunk - 1) / chunk;
#pragma omp parallel for schedule(static) num_threads(threads()) reduction(+ : nc) reduction(max : maxov)
  for (std::size_t c = 0; c < nchunks; ++c) {
    const PairTally t = pair_pass(pass, c * chunk, std::min(ng, (c + 1) * chunk));
    nc += t.contacts;
    maxov = std::max(maxov, t.worst_overlap);
  }

  // Pass 2, walls: only the grains that can reach one before the next rebuild (wall_near_),
  // added to their sums.
  Particles& p = p_;
  real* __restrict acc = acc_.data();
  const std::size_t nw = walls_.size();
  const Wall* walls = walls_.data();
  real* __restrict whist = wall_hist_.data();
  const std::size_t nmat = mat_.size();
  const std::uint32_t* near = wall_near_.data();
  const std::size_t nnear = wall_near_.size();
#pragma omp parallel for schedule(static) num_threads(threads()) reduction(+ : nc) reduction(max : maxov)
  for (std::size_t q = 0; q < nnear; ++q) {
    const std::size_t i = near[q];
    const real ri = R[i].v[3];
    for (std::size_t w = 0; w < nw; ++w) {
      const Wall& W = walls[w];
      const real pos = R[i].v[W.axis];
      const real delta = ri - W.normal * (pos - W.position);
      real* h = whist + 3 * (nw * i + w);
      if (delta <= 0) {
        if constexpr (Update) h[0] = h[1] = h[2] = 0;
        continue;
      }
      // The wall is of the grain's own material and infinitely heavy: m_eff = m_i.
      const std::size_t mi = p.material[i];
      const PairCoefficients& c = pc[mi * nmat + mi];
      const real e = damping_coefficient(model_damping_ratio(M, c), c.k_n, p.mass[i]);
      const ContactCoef k{c.k_n, c.k_t, c.friction, e, c.tangential_damping * e};
      const real nx = W.axis == 0 ? W.normal : 0, ny = W.axis == 1 ? W.normal : 0,
                 nz = W.axis == 2 ? W.normal : 0;
      real o[6];
      const real* v = R[i].v;
      contact_law<M, Update>(nx, ny, nz, delta, v[4], v[5], v[6], v[8], v[9], v[10], k, dt, h, o);
      for (int c6 = 0; c6 < 6; ++c6) acc[c6 * stride + i] += o[c6];
      ++nc;
      maxov = std::max(maxov, delta / (2 * ri));
    }
  }

  // Pass 3, a streaming pass over the grains: gravity, the external (fluid) force and, when
  // asked, the closing half kick of velocity Verlet. Fixed grains get no force (and, with
  // v = 0, no kick); branch-free, so that it vectorises.
  const real gx = prm_.gravity.x, gy = prm_.gravity.y, gz = prm_.gravity.z;
  const real hk = kick ? 0.5 * prm_.dt : 0;
  const real* __restrict im = inv_m_.data();
  const real* __restrict ii = inv_i_.data();
  const real* __restrict mass = p.mass.data();
  const real* __restrict rad = p.radius.data();
  const std::uint8_t* __restrict kind = p.kind.data();
  const real *__restrict fex = p.fex.data(), *__restrict fey = p.fey.data(), *__restrict fez = p.fez.data();
  const real *__restrict tex = p.tex.data(), *__restrict tey = p.tey.data(), *__restrict tez = p.tez.data();
  real *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  real *__restrict tx = p.tx.data(), *__restrict ty = p.ty.data(), *__restrict tz = p.tz.data();
  real *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
  real *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
  const real *__restrict a0 = acc, *__restrict a1 = acc + stride, *__restrict a2 = acc + 2 * stride;
  const real *__restrict a3 = acc + 3 * stride, *__restrict a4 = acc + 4 * stride, *__restrict a5 = acc + 5 * stride;
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);
#pragma omp parallel for simd schedule(static) num_threads(threads())
  for (std::size_t i = 0; i < n; ++i) {
    const real m = mass[i], ri = rad[i];
    const bool mobile = kind[i] != fixed;
    const real Fx = mobile ? a0[i] + m * gx + fex[i] : 0;
    const real Fy = mobile ? a1[i] + m * gy + fey[i] : 0;
    const real Fz = mobile ? a2[i] + m * gz + fez[i] : 0;
    const real Tx = mobile ? -ri * a3[i] + tex[i] : 0;
    const real Ty = mobile ? -ri * a4[i] + tey[i] : 0;
    const real Tz = mobile ? -ri * a5[i] + tez[i] : 0;
    fx[i] = Fx; fy[i] = Fy; fz[i] = Fz;
    tx[i] = Tx; ty[i] = Ty; tz[i] = Tz;
    const real a = hk * im[i], b = hk * ii[i];
    vx[i] += a * Fx; vy[i] += a * Fy; vz[i] += a * Fz;
    wx[i] += b * Tx; wy[i] += b * Ty; wz[i] += b * Tz;
  }
  contacts_ = nc;
  max_overlap_ = maxov;
}

void System::compute_forces(bool update, bool kick) {
  // The law is a template parameter of the force pass: no dispatch per contact.
  if (prm_.contact_model == ContactModel::lammps_hooke_history)
    update ? forces<ContactModel::lammps_hooke_history, true>(kick)
           : forces<ContactModel::lammps_hooke_history, false>(kick);
  else
    update ? forces<ContactModel::clamped, true>(kick) : forces<ContactModel::clamped, false>(kick);
}

bool System::kick_drift() {
  const std::size_t n = p_.size();
  const real dt = prm_.dt, h = 0.5 * prm_.dt;
  Particles& p = p_;
  // Fixed grains have v = 0 and F = T = 0, so the same arithmetic leaves them where they are:
  // no branch, and the loop vectorises.
  const real* __restrict im = inv_m_.data();
  const real* __restrict ii = inv_i_.data();
  const real *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  const real *__restrict tx = p.tx.data(), *__restrict ty = p.ty.data(), *__restrict tz = p.tz.data();
  real *__restrict vx = p.vx.data(), *__restrict vy = p.vy.data(), *__restrict vz = p.vz.data();
  real *__restrict wx = p.wx.data(), *__restrict wy = p.wy.data(), *__restrict wz = p.wz.data();
  real *__restrict x = p.x.data(), *__restrict y = p.y.data(), *__restrict z = p.z.data();
  const real *__restrict rx = rx_.data(), *__restrict ry = ry_.data(), *__restrict rz = rz_.data();
  real maxd2 = 0;
#pragma omp parallel for simd schedule(static) num_threads(threads()) reduction(max : maxd2)
  for (std::size_t i = 0; i < n; ++i) {
    const real a = h * im[i], b = h * ii[i];
    const real ux = vx[i] + a * fx[i], uy = vy[i] + a * fy[i], uz = vz[i] + a * fz[i];
    vx[i] = ux; vy[i] = uy; vz[i] = uz;
    wx[i] += b * tx[i]; wy[i] += b * ty[i]; wz[i] += b * tz[i];
    const real X = x[i] + dt * ux, Y = y[i] + dt * uy, Z = z[i] + dt * uz;
    x[i] = X; y[i] = Y; z[i] = Z;
    const real dx = X - rx[i], dy = Y - ry[i], dz = Z - rz[i];
    maxd2 = std::max(maxd2, dx * dx + dy * dy + dz * dz);
  }
  return 4 * maxd2 > skin_ * skin_;
}

void System::shift_external(real sign) {
  Particles& p = p_;
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads())
  for (long i = 0; i < n; ++i) {
    if (p.kind[i] == fixed) continue;
    p.fx[i] += sign * p.fex[i], p.fy[i] += sign * p.fey[i], p.fz[i] += sign * p.fez[i];
    p.tx[i] += sign * p.tex[i], p.ty[i] += sign * p.tey[i], p.tz[i] += sign * p.tez[i];
  }
}

void System::step() {
  bool stale = kick_drift();
  if (decomposed()) stale = comm().any(stale);  // every rank rebuilds at the same step
  if (stale)
    rebuild(prm_.sort_interval > 0 && step_ + 1 - last_sort_ >= prm_.sort_interval);
  else if (decomposed())
    refresh_ghosts();
  compute_forces(true, true);
  ++step_;
  time_ += prm_.dt;
}

Diagnostics System::diagnostics() const {
  Diagnostics d;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.is_fixed(i)) continue;
    const real v2 = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
    const real w2 = p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i];
    d.kinetic_translational += 0.5 * p_.mass[i] * v2;
    d.kinetic_rotational += 0.5 * p_.inertia[i] * w2;
    d.potential_gravity -= p_.mass[i] * (prm_.gravity.x * p_.x[i] + prm_.gravity.y * p_.y[i] + prm_.gravity.z * p_.z[i]);
    d.max_speed = std::max(d.max_speed, std::sqrt(v2));
    ++d.mobile;
  }
  const Vec3 L = dom_.length();
  const real Lx = dom_.periodic_x ? L.x : 0, iLx = dom_.periodic_x ? 1 / L.x : 0;
  const real Lz = dom_.periodic_z ? L.z : 0, iLz = dom_.periodic_z ? 1 / L.z : 0;
  const std::size_t nm = mat_.size(), n = p_.size();
  const Particles& g = ghosts_;
  for (std::size_t i = 0; i < nl_.rows(); ++i)
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const std::size_t s = nl_.slot(i, m);
      const std::uint32_t j = nl_.nbr[s];
      const bool own = j < n;
      const real xj = own ? p_.x[j] : g.x[j - n], yj = own ? p_.y[j] : g.y[j - n];
      const real zj = own ? p_.z[j] : g.z[j - n], rj = own ? p_.radius[j] : g.radius[j - n];
      real dx = p_.x[i] - xj, dy = p_.y[i] - yj, dz = p_.z[i] - zj;
      dx -= Lx * std::nearbyint(dx * iLx);
      dz -= Lz * std::nearbyint(dz * iLz);
      const real delta = p_.radius[i] + rj - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta <= 0) continue;
      const PairCoefficients& c = mat_.pair(p_.material[i], material_of(j));
      const Vec3 h = spring(s);
      d.elastic += (fixed_of(j) ? 1 : 0.5) * (0.5 * c.k_n * delta * delta +
                                           0.5 * c.k_t * (h.x * h.x + h.y * h.y + h.z * h.z));
    }
  const std::size_t nw = walls_.size();
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::size_t w = 0; w < nw && !p_.is_fixed(i); ++w) {
      const Wall& W = walls_[w];
      const real pos = W.axis == 0 ? p_.x[i] : (W.axis == 1 ? p_.y[i] : p_.z[i]);
      const real delta = p_.radius[i] - W.normal * (pos - W.position);
      if (delta <= 0) continue;
      const PairCoefficients& c = mat_.pairs()[p_.material[i] * (nm + 1)];
      const real* h = &wall_hist_[3 * (nw * i + w)];
      d.elastic += 0.5 * c.k_n * delta * delta + 0.5 * c.k_t * (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    }
  d.contacts = contacts();
  d.max_overlap = max_overlap_;
  if (!decomposed()) return d;
  // The sums over the ranks (each pair across a boundary counted half on each side).
  std::vector<double> sums{d.kinetic_translational, d.kinetic_rotational, d.potential_gravity,
                           d.elastic, contacts_,
                           static_cast<double>(d.mobile)};
  comm().sum(sums);
  d.kinetic_translational = sums[0];
  d.kinetic_rotational = sums[1];
  d.potential_gravity = sums[2];
  d.elastic = sums[3];
  d.contacts = static_cast<std::size_t>(std::llround(sums[4]));
  d.mobile = static_cast<std::size_t>(sums[5]);
  d.max_overlap = comm().max(d.max_overlap);
  d.max_speed = comm().max(d.max_speed);
  return d;
}

Particles System::gathered() const {
  if (!decomposed()) return p_;
  std::vector<double> mine;
  mine.reserve(Particles::record_size() * p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) p_.pack(i, mine);
  const std::vector<double> all = comm().gather(mine);
  Particles out;
  for (std::size_t q = 0; q < all.size(); q += Particles::record_size()) out.unpack(&all[q]);
  return out;
}

std::size_t System::global_count() const {
  return static_cast<std::size_t>(comm().sum(static_cast<std::int64_t>(p_.size())));
}

Vec3 System::tangential_history(std::int64_t a, std::int64_t b) const {
  for (std::size_t i = 0; i < nl_.rows(); ++i)
    for (std::size_t m = 0; m < nl_.length[i]; ++m) {
      const std::size_t s = nl_.slot(i, m);
      const std::int64_t ia = hist_ids_[i], ib = hist_ids_[nl_.nbr[s]];
      const Vec3 h = spring(s);
      if (ia == a && ib == b) return h;
      if (ia == b && ib == a) return {-h.x, -h.y, -h.z};
    }
  return {};
}

}  // namespace sandflow::dem
