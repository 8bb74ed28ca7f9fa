// Several ranks (z slabs, dem/decomposition.hpp): grains to their owners at a rebuild, ghost
// copies of the neighbours' grains near a slab end and their refresh every step.
#include <algorithm>
#include <unordered_set>

#include "dem/system.hpp"

namespace sandflow::dem {

void System::migrate(bool dedupe) {
  // Each grain whose (wrapped) centre left the slab goes to its owner with its wall springs and
  // every saved spring of its pairs: its row's, which is all of them when the other grain is
  // fixed (fixed grains have no rows). Blocks per destination: [grains, records..., springs,
  // (a, b, springs)...]. With `dedupe` (init: set-up code may have put the same grain on several
  // ranks) one copy of a grain is kept.
  const Comm& c = comm();
  const int me = c.rank(), P = c.size();
  const std::size_t n = p_.size(), hw = hc_ * walls_.size(), rec = Particles::record_size();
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
    b.insert(b.end(), wall_hist_.begin() + hw * i, wall_hist_.begin() + hw * (i + 1));
    ++b[0];
  }
  for (int r = 0; r < P; ++r)
    if (r != me) {
      springs_at[r] = send[r].size();
      send[r].push_back(0);
    }
  auto put = [&](int r, const PairKey& key, const Spring& h) {
    std::vector<double>& b = send[r];
    b.insert(b.end(), {static_cast<double>(key.a), static_cast<double>(key.b)});
    b.insert(b.end(), h.begin(), h.begin() + hc_);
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
  w.reserve(hw * keep.size());
  for (auto i : keep) w.insert(w.end(), wall_hist_.begin() + hw * i, wall_hist_.begin() + hw * (i + 1));
  std::unordered_set<std::int64_t> have;
  if (dedupe && !got.empty()) have.insert(p_.id.begin(), p_.id.end());
  std::size_t q = 0;
  while (q < got.size()) {
    const auto ng = static_cast<std::size_t>(got[q++]);
    for (std::size_t k = 0; k < ng; ++k, q += rec + hw) {
      const auto id = static_cast<std::int64_t>(got[q]);
      if (dedupe && !have.insert(id).second) continue;
      p_.unpack(&got[q]);
      w.insert(w.end(), got.begin() + q + rec, got.begin() + q + rec + hw);
    }
    const auto ns = static_cast<std::size_t>(got[q++]);
    for (std::size_t k = 0; k < ns; ++k, q += 2 + hc_) {
      Spring h{};
      std::copy_n(got.begin() + q + 2, hc_, h.begin());
      saved_[{static_cast<std::int64_t>(got[q]), static_cast<std::int64_t>(got[q + 1])}] = h;
    }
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
  // Every step: the ghosts' positions and velocities, in the order of the last exchange, from
  // the owners' records (which System::run advances).
  const std::size_t k = ghost_send_.size();
  gsend_.resize(k);
  grecv_.resize(k);
  for (std::size_t q = 0; q < k; ++q) {
    std::vector<double>& b = gsend_[q];
    b.clear();
    for (const std::uint32_t i : ghost_send_[q]) {
      const real* r = rec_[i].v;
      b.insert(b.end(), {r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10]});
    }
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

}  // namespace sandflow::dem
