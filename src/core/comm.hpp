#pragma once
// Every global reduction and every message between processes goes through this communicator.
// Two backends behind one interface: MPI (built with SANDFLOW_MPI) and a serial one of a single
// process, where each operation is the identity or a copy. Code written against Comm runs
// unchanged on one rank without MPI.
//
// Sums of doubles are gathered and added in rank order on every rank, not left to
// MPI_Allreduce: every rank then holds the same bits (MPI does not promise that for a
// non-associative operation), and a run repeats itself bit for bit at a given rank count.
// The time spent in communication is accumulated, for the benchmarks' communication share.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sandflow {

class Comm {
 public:
  /// All processes of the program (MPI_COMM_WORLD; the one process without MPI).
  static Comm& world();
  /// This process alone (MPI_COMM_SELF): what code that is not decomposed runs on.
  static Comm& self();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }

  double sum(double local) const;
  std::int64_t sum(std::int64_t local) const;
  /// Element-wise sum over the ranks, in place.
  void sum(std::vector<double>& values) const;
  double max(double local) const;
  /// Element-wise maximum over the ranks, in place (exact: no order to depend on).
  void max(std::vector<double>& values) const;
  double min(double local) const;
  /// True on every rank when it is true on any.
  bool any(bool local) const;
  /// The bitwise or over the ranks: several such votes in one collective.
  std::uint32_t any_bits(std::uint32_t local) const;

  /// Sends n values to rank `dest` and receives m values from rank `source` (halo exchange).
  void sendrecv(const double* send, std::size_t n, int dest, double* recv, std::size_t m,
                int source) const;
  /// Personalised all-to-all: counts and offsets in values, one per rank (FFT transposes).
  void alltoallv(const double* send, const std::vector<int>& send_counts,
                 const std::vector<int>& send_offsets, double* recv,
                 const std::vector<int>& recv_counts, const std::vector<int>& recv_offsets) const;
  /// The concatenation in rank order of every rank's values, on the root; empty elsewhere.
  std::vector<double> gather(const std::vector<double>& local) const;
  void barrier() const;
  /// A barrier in which the waiting ranks sleep (polling every millisecond) instead of spinning:
  /// for one rank that works alone while the others wait (the benchmark's one-rank reference,
  /// which spinning neighbours would slow down on shared cores).
  void sleeping_barrier() const;
  /// Stops every rank of the program with this exit code (MPI_Abort); the caller has printed
  /// why. Without MPI: std::exit.
  [[noreturn]] void abort(int code) const;

  /// Seconds spent in the operations above since the last reset.
  double comm_seconds() const { return seconds_; }
  void reset_comm_seconds() const { seconds_ = 0; }

  Comm(const Comm&) = delete;
  Comm& operator=(const Comm&) = delete;

 private:
  // Which of the two (mpi.h stays out of this header: every file includes it).
  enum class Kind { world, self };
  explicit Comm(Kind kind);
  friend class CommTimer;
  Kind kind_;
  int rank_ = 0, size_ = 1;
  mutable double seconds_ = 0;
};

/// MPI_Init / MPI_Finalize for main: no-ops without MPI, and when the program was not started
/// by an MPI launcher (one rank). Thread level funneled: OpenMP threads compute, only the main
/// thread communicates.
void comm_init(int& argc, char**& argv);
void comm_finalize();

}  // namespace sandflow
