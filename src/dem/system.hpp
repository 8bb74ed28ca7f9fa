#pragma once
// The DEM engine: grains, materials, domain, neighbour list, contact history, time. One step()
// is one velocity-Verlet step of the grains (paper eq. 1): half kick, drift, neighbour-list
// rebuild when a grain has moved more than half the skin, contact forces, half kick.
//
// Set-up: set_from_config() (sections [dem], [material], [domain]) or the setters, then add
// grains to particles(), then init(). After changing grains from outside (adding, removing,
// moving them), call init() again: contact history is carried over by grain id.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "config/config.hpp"
#include "core/types.hpp"
#include "dem/decomposition.hpp"
#include "dem/domain.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/grain_records.hpp"

namespace sandflow {
class ArchiveWriter;
class ArchiveReader;
}  // namespace sandflow

namespace sandflow::dem {

struct Diagnostics {
  real kinetic_translational = 0;  // sum 1/2 m v^2 of mobile grains [J]
  real kinetic_rotational = 0;     // sum 1/2 I w^2 of mobile grains [J]
  real potential_gravity = 0;      // sum -m g.x of mobile grains [J]
  real elastic = 0;  // energy in the contact springs, 1/2 k_n delta^2 + 1/2 k_t |xi_t|^2 [J]
  std::size_t contacts = 0;        // grain-grain and grain-wall contacts at the last force pass
  real max_overlap = 0;            // largest overlap / (r_i + r_j) (walls: / 2 r_i)
  real max_speed = 0;              // largest |v| of a mobile grain [m/s]
  std::size_t mobile = 0;
  std::size_t sleeping = 0;        // mobile grains asleep ([dem] sleep)
};

class System {
 public:
  /// Reads [dem] (dt, skin, sort_interval, gravity, allow_large_dt, contact_model), [material]
  /// (material 0) and [domain]; see docs/dem.md. The time-step guard is applied by init(),
  /// once the grains (and so the contact time) are known.
  void set_from_config(Config& cfg);
  /// The same from settings already read (read_dem_setup).
  void configure(const DemSetup& setup);
  void set_params(const DemParams& p) { prm_ = p; }
  const DemParams& params() const { return prm_; }

  // --- set-up (before init) ---
  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  /// Decomposes the grains over the ranks of d's communicator by z slabs (dem/decomposition.hpp;
  /// kept until replaced). Before init(), every rank may hold any grains, the same ones on several
  /// ranks included (set-up code that runs alike on every rank): init() sends each grain to its
  /// owner and keeps one copy. particles() is then this rank's grains. init(), step(), load(),
  /// save(), diagnostics(), min_contact_time(), gathered() and global_count() are collective:
  /// every rank calls them, in the same order.
  void set_decomposition(std::shared_ptr<const Decomposition> d) { dec_ = std::move(d); }
  bool decomposed() const { return dec_ && dec_->distributed(); }
  /// The communicator of the decomposition (this process alone when there is none).
  const Comm& comm() const { return dec_ ? dec_->comm() : Comm::self(); }
  /// Every rank's grains, on the root in rank order (each rank's in its own order); empty
  /// elsewhere. One rank: a copy of particles().
  Particles gathered() const;
  /// Grains on all ranks together.
  std::size_t global_count() const;
  MaterialTable& materials() { return mat_; }
  const MaterialTable& materials() const { return mat_; }
  void set_domain(const Domain& d) { dom_ = d; }
  const Domain& domain() const { return dom_; }
  void set_dt(real dt) { prm_.dt = dt; }
  void set_gravity(Vec3 g) { prm_.gravity = g; }
  Vec3 gravity() const { return prm_.gravity; }
  /// Skin of the neighbour list, relative to the largest grain diameter.
  void set_skin(real relative) { prm_.skin = relative; }
  /// Steps between re-sorts of the grains by cell (done at a list rebuild); 0 = never.
  void set_sort_interval(long steps) { prm_.sort_interval = steps; }
  void set_allow_large_dt(bool b) { prm_.allow_large_dt = b; }
  /// OpenMP threads for the DEM loops; 0 = the OpenMP default. Results are identical for any
  /// thread count (each grain sums its own row, in a fixed order).
  void set_threads(int n) { threads_ = n; }

  /// Validates the set-up (time-step guard included), wraps, sorts, builds the neighbour list
  /// (carrying contact history over by grain id) and evaluates the forces.
  void init();
  void step() { run(1); }
  /// steps steps. Between them the grains advance in the records the kernel reads
  /// (grain_records.hpp); particles() holds them again, whole, when run returns.
  void run(long steps);
  /// The totals fx..tz of the last force pass carry the external force and torque fex..tez of
  /// that pass, and the next step opens with a half kick of them. A caller that changes the
  /// external force between steps (the coupled step: a new fluid force each fluid step) takes the
  /// old one out of the totals before and puts the new one in after, so that the grains feel
  /// each fluid force over exactly the steps it is held: the momentum the fluid gives in a fluid
  /// step is then what the grains receive. Fixed grains keep zero totals.
  void withdraw_external() { shift_external(-1); }
  void restore_external() { shift_external(1); }

  real time() const { return time_; }
  void set_time(real t) { time_ = t; }
  long step_count() const { return step_; }
  real dt() const { return prm_.dt; }
  /// Contacts at the last force pass on this rank (a pair across a slab boundary counts half).
  std::size_t contacts() const { return static_cast<std::size_t>(contacts_ + 0.5); }
  long rebuilds() const { return rebuilds_; }
  const NeighbourList& neighbours() const { return nl_; }
  /// Groups of the list the last force pass skipped ([dem] sleep).
  std::size_t skipped_groups() const {
    return prm_.sleep.on ? static_cast<std::size_t>(std::count(skip_.begin(), skip_.end(), 1)) : 0;
  }
  /// Distinct pairs in the list (a pair listed from both sides counts once).
  real listed_pairs() const { return listed_pairs_; }
  Diagnostics diagnostics() const;
  /// The shortest grain-grain contact time among the mobile grains (the lightest pair).
  real min_contact_time() const;

  /// Complete state (grains, forces, contact history, reference positions, counters), so that
  /// a run continued after load() is bit for bit the uninterrupted one. The materials, domain
  /// and [dem] settings come from the config, as for the first run.
  void save(ArchiveWriter& w) const;
  void load(const ArchiveReader& r);

  /// Tangential spring of a grain-grain contact (by grain ids; zero if none), for tests.
  Vec3 tangential_history(std::int64_t id_a, std::int64_t id_b) const;
  /// Its rolling spring theta_r (zero without rolling resistance), for tests.
  Vec3 rolling_history(std::int64_t id_a, std::int64_t id_b) const;
  /// Whether some material pair has rolling resistance (then 6 spring components per contact).
  bool rolling() const { return hc_ == 6; }
  /// The same from the materials, before init(): what rolling() will be.
  bool materials_roll() const {
    return std::any_of(mat_.pairs().begin(), mat_.pairs().end(),
                       [](const PairCoefficients& c) { return c.rolling_friction > 0; });
  }
  /// Memory that rolling resistance adds per grain [bytes]: 3 spring components on each of ~8
  /// neighbour slots and 3 more accumulators.
  static constexpr double rolling_bytes_per_grain = 8 * 3 * 8 + 3 * 8;

 private:
  /// The springs of one contact: xi_t, then (with rolling resistance) theta_r; both are odd
  /// under i <-> j. Only the first hc_ components are used.
  using Spring = std::array<real, 6>;
  void setup_derived();
  void check_time_step() const;
  void rebuild(bool allow_sort, bool dedupe = false);
  void build_from_reference();
  void wrap_positions();
  void collect_history();
  /// put(key, springs) for every non-zero spring of the rows, keyed by (smaller id, larger id) and
  /// oriented from the smaller id's side (xi_t of (b, a) is -xi_t of (a, b)); a pair listed from
  /// both sides comes twice, with exactly opposite springs, so the same value.
  template <class Put>
  void each_row_spring(Put&& put) const {
    const std::size_t rows = std::min(nl_.rows(), hist_ids_.size());
    for (std::size_t i = 0; i < rows; ++i)
      for (std::size_t m = 0; m < nl_.length[i]; ++m) {
        const std::size_t s = nl_.slot(i, m);
        Spring h = spring(s);
        if (std::all_of(h.begin(), h.end(), [](real v) { return v == 0; })) continue;
        const std::int64_t a = hist_ids_[i], b = hist_ids_[nl_.nbr[s]];
        if (a < b) put(PairKey{a, b}, h);
        else {
          for (real& v : h) v = -v;
          put(PairKey{b, a}, h);
        }
      }
  }
  /// After build_from_reference: the springs of saved_ into the slots of their pairs.
  void restore_springs();
  /// One plus the largest grain id of the previous list and of the grains now, or 0 when the ids
  /// are negative or too sparse to index a table of that length.
  std::size_t id_span() const;
  /// After build_from_reference on one rank: the springs of prev_ into the slots of their pairs
  /// (span: id_span() before the rebuild).
  void restore_from_previous(std::size_t span);
  void inverse_masses();
  /// Decomposed runs: grains to their owners (with wall springs and saved_ springs), ghost
  /// copies from the neighbours (chosen by reference position) and their refresh every step.
  void migrate(bool dedupe);
  void exchange_ghosts();
  void refresh_ghosts();
  /// Mass, kind and material of grain j of the list (owned, or a ghost past them).
  real mass_of(std::size_t j) const;
  bool fixed_of(std::size_t j) const;
  std::size_t material_of(std::size_t j) const;
  /// The records of the owned grains (sized for the ghosts too) and of the ghosts, from p_ and
  /// ghosts_.
  void pack_owned();
  void pack_ghosts();
  /// p_'s positions and velocities from the records (before a rebuild reads and reorders them).
  void unpack_motion();
  /// How a force pass ends: with the closing half kick and the next step's opening half kick and
  /// drift in the records (between the steps of a run), with the closing half kick into p_ (the
  /// last step of a run), or with the totals F, T into p_ alone (init).
  enum class Closing { into_next_step, kick, no_kick };
  /// The grain-grain and wall forces at the records' state, and the closing; update advances
  /// the springs by one step. Returns the largest squared distance of a grain from its position
  /// at the last rebuild after the next drift (into_next_step), else 0.
  real compute_forces(bool update, Closing closing);
  template <ContactModel M, bool Update, bool Rolling>
  real forces(Closing closing);
  template <ContactModel M, bool Update, bool Rolling>
  void wall_forces(std::size_t i0, std::size_t i1, real* sums, std::size_t span, real& nc,
                   real& maxov);
  /// Grains [i0, i1): their totals F, T into p_ (with gravity and the external force) and, with
  /// kick, the closing half kick; p_'s positions and velocities from the records.
  template <bool Rolling>
  void close(std::size_t i0, std::size_t i1, const real* sums, std::size_t span, bool kick);
  Spring spring(std::size_t slot) const;
  void set_spring(std::size_t slot, const Spring& h);
  /// Opening half kick and drift of p_; true when the list must be rebuilt.
  bool kick_drift();
  /// fx..tz += sign (fex..tez) on the mobile grains.
  void shift_external(real sign);
  // Sleeping grains ([dem] sleep; docs/dem.md).
  bool asleep(std::size_t i) const { return p_.rest[i] >= prm_.sleep.steps; }
  /// Wakes the sleepers whose net force (a new external force included) exceeds the threshold.
  void wake_by_force();
  /// still_ per grain of the list (asleep or fixed) and skip_ per group: 1 where the group's
  /// grains and every partner of theirs are still, so that nothing of the group changes.
  void update_skip();
  /// After the closing of grains [i0, i1): sleepers stay frozen (next record, or p_, from now),
  /// a sleeper whose net force exceeds wake_force, or that a moving grain touches, wakes (its
  /// step stands), an awake grain at rest counts the step and falls asleep after sleep_steps.
  template <bool Rolling>
  void sleep_pass(std::size_t i0, std::size_t i1, const real* sums, std::size_t span,
                  bool into_next, const real* now, real* next);
  int threads() const;

  Particles p_;
  MaterialTable mat_;
  Domain dom_;
  std::vector<Wall> walls_;
  DemParams prm_;
  int threads_ = 0;
  std::shared_ptr<const Decomposition> dec_;
  Particles ghosts_;  // copies of neighbouring ranks' grains: what the pair pass reads of them
  std::vector<std::vector<std::uint32_t>> ghost_send_;  // per neighbour rank: grains sent
  std::vector<std::size_t> ghost_recv_;                 // per neighbour rank: ghosts received
  std::vector<std::vector<double>> gsend_, grecv_;      // refresh buffers

  real time_ = 0;
  long step_ = 0, last_sort_ = 0, rebuilds_ = 0;
  real skin_ = 0;    // absolute [m]
  real cutoff_ = 0;  // of the list: d_max + skin [m]

  NeighbourList nl_;
  std::size_t hc_ = 3;        // spring components per contact: 3 (xi_t), 6 (and theta_r)
  std::vector<real> hist_;    // springs: component c of slot s at hist_[c * slots + s]
  std::vector<std::uint8_t> row_springs_;  // per row of lanes slots: 0 when its springs are all 0
  real listed_pairs_ = 0;
  std::vector<std::uint32_t> ptype_;  // per slot: material pair (several materials only)
  // Per material pair, for the vector kernel: k_n, k_t, mu, eta_t / eta_n, 2 gamma.
  std::vector<real> pair_kn_, pair_kt_, pair_mu_, pair_td_, pair_g2_;
  std::vector<real> pair_mur_, pair_etar_;  // rolling resistance: mu_r, eta_r (empty without)
  std::vector<real> pair_eta_mobile_, pair_eta_fixed_;  // eta_n with equal mobile grains (else empty)
  std::vector<real> wall_hist_;       // hc_ per (grain, wall)
  std::vector<std::uint32_t> wall_near_;  // mobile grains within reach of a wall until the next rebuild
  std::vector<Wall> hist_walls_;      // the walls wall_hist_ refers to
  std::vector<std::int64_t> hist_ids_;  // ids of the list's grains (owned, then ghosts)
  std::size_t hist_owned_ = 0;          // owned grains at the last build
  std::vector<real> rx_, ry_, rz_;      // positions at the last rebuild (owned, then ghosts)
  std::vector<real> rad_;               // radii of the list's grains
  std::vector<real> inv_m_, inv_i_;
  // What the pair loop reads of a grain (grain_records.hpp): x, y, z, r, v, mass (-1: fixed), w.
  struct alignas(32) GrainRecord { real v[record_reals]; };
  std::vector<GrainRecord> rec_, rec_next_;  // this step's, and the next step's written by the force pass
  std::vector<real> sums_;  // per thread, for one call of the kernel: force, sum n x F_t, rolling torque
  std::vector<std::uint8_t> still_, skip_;   // sleeping: per grain of the list, per group
  std::vector<real> group_nc_, group_ov_;     // sleeping: each group's tally at its last pass
  bool tallies_valid_ = false;  // group_nc_, group_ov_ describe the current list
  real contacts_ = 0;  // sum of the weights of the touching slots, and the wall contacts
  real max_overlap_ = 0;

  struct PairKey {
    std::int64_t a, b;
    bool operator==(const PairKey& o) const { return a == o.a && b == o.b; }
  };
  struct PairHash {
    std::size_t operator()(const PairKey& k) const {
      return static_cast<std::size_t>(static_cast<std::uint64_t>(k.a) * 0x9E3779B97F4A7C15ULL ^
                                      static_cast<std::uint64_t>(k.b));
    }
  };
  std::unordered_map<PairKey, Spring, PairHash> saved_;  // history by id pair during a rebuild
  // The rows, springs and ids before a rebuild (one rank), and the previous row of each id.
  struct PreviousRows {
    std::vector<std::uint32_t> length, group_start, nbr;
    std::vector<real> hist;
    std::vector<std::int64_t> ids;
    std::size_t rows = 0, lanes = 1;
  } prev_;
  std::vector<std::int32_t> row_of_;
};

}  // namespace sandflow::dem
