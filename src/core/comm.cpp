#include "core/comm.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#ifdef SANDFLOW_MPI
// The C interface only: mpi.h would otherwise pull in the C++ bindings, which need their own
// library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace sandflow {

// Adds the lifetime of a communication to the communicator's account.
class CommTimer {
 public:
  explicit CommTimer(const Comm& c) : c_(c), t0_(std::chrono::steady_clock::now()) {}
  ~CommTimer() {
    c_.seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  CommTimer(const CommTimer&) = delete;
  CommTimer& operator=(const CommTimer&) = delete;

 private:
  const Comm& c_;
  std::chrono::steady_clock::time_point t0_;
};

#ifdef SANDFLOW_MPI

namespace {
// Before MPI_Init (a program that never starts MPI: the unit tests, a plain run without
// mpirun) a communicator is one process, and no operation calls MPI.
bool started() {
  int on = 0;
  MPI_Initialized(&on);
  return on != 0;
}

// The MPI communicator of a Comm of kind world (or self).
MPI_Comm handle(bool world) { return world ? MPI_COMM_WORLD : MPI_COMM_SELF; }
}  // namespace

Comm::Comm(Kind kind) : kind_(kind) {
  if (!started()) return;
  MPI_Comm_rank(handle(kind == Kind::world), &rank_);
  MPI_Comm_size(handle(kind == Kind::world), &size_);
}

Comm& Comm::world() {
  static Comm c(Kind::world);
  return c;
}

Comm& Comm::self() {
  static Comm c(Kind::self);
  return c;
}

void comm_init(int& argc, char**& argv) {
  // Started without a launcher (mpirun, srun), the program is one rank and starts no MPI: a
  // singleton MPI_Init would cost 0.4 s and helper processes on every plain command. Each
  // launcher leaves its mark in the environment (Open MPI, PMIx, PMI-1/2 as srun and MPICH's
  // hydra set it).
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") ||
                        std::getenv("PMI_RANK") || std::getenv("PMI_SIZE");
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // Errors of MPI calls abort the program (the default handler does too; said so here because
  // no call site checks a return code).
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
}

void comm_finalize() {
  if (started()) MPI_Finalize();
}

double Comm::sum(double local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  std::vector<double> all(size_);
  MPI_Allgather(&local, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, handle(kind_ == Kind::world));
  double s = 0;
  for (double v : all) s += v;
  return s;
}

std::int64_t Comm::sum(std::int64_t local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  std::int64_t s = 0;
  MPI_Allreduce(&local, &s, 1, MPI_INT64_T, MPI_SUM, handle(kind_ == Kind::world));
  return s;
}

void Comm::sum(std::vector<double>& values) const {
  if (size_ == 1 || values.empty()) return;
  CommTimer t(*this);
  const std::size_t n = values.size();
  std::vector<double> all(n * size_);
  MPI_Allgather(values.data(), static_cast<int>(n), MPI_DOUBLE, all.data(), static_cast<int>(n),
                MPI_DOUBLE, handle(kind_ == Kind::world));
  for (std::size_t q = 0; q < n; ++q) {
    double s = 0;
    for (int r = 0; r < size_; ++r) s += all[static_cast<std::size_t>(r) * n + q];
    values[q] = s;
  }
}

double Comm::max(double local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  double m = 0;
  MPI_Allreduce(&local, &m, 1, MPI_DOUBLE, MPI_MAX, handle(kind_ == Kind::world));
  return m;
}

void Comm::max(std::vector<double>& values) const {
  if (size_ == 1 || values.empty()) return;
  CommTimer t(*this);
  std::vector<double> local = values;
  MPI_Allreduce(local.data(), values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX,
                handle(kind_ == Kind::world));
}

double Comm::min(double local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  double m = 0;
  MPI_Allreduce(&local, &m, 1, MPI_DOUBLE, MPI_MIN, handle(kind_ == Kind::world));
  return m;
}

bool Comm::any(bool local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  int in = local ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, handle(kind_ == Kind::world));
  return out != 0;
}

std::uint32_t Comm::any_bits(std::uint32_t local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  std::uint32_t out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_UINT32_T, MPI_BOR, handle(kind_ == Kind::world));
  return out;
}

void Comm::sendrecv(const double* send, std::size_t n, int dest, double* recv, std::size_t m,
                    int source) const {
  if (dest == rank_ && source == rank_) {
    std::copy_n(send, std::min(n, m), recv);
    return;
  }
  CommTimer t(*this);
  MPI_Sendrecv(send, static_cast<int>(n), MPI_DOUBLE, dest, 0, recv, static_cast<int>(m),
               MPI_DOUBLE, source, 0, handle(kind_ == Kind::world), MPI_STATUS_IGNORE);
}

void Comm::alltoallv(const double* send, const std::vector<int>& send_counts,
                     const std::vector<int>& send_offsets, double* recv,
                     const std::vector<int>& recv_counts,
                     const std::vector<int>& recv_offsets) const {
  if (size_ == 1) {
    std::copy_n(send + send_offsets[0], send_counts[0], recv + recv_offsets[0]);
    return;
  }
  CommTimer t(*this);
  MPI_Alltoallv(send, send_counts.data(), send_offsets.data(), MPI_DOUBLE, recv,
                recv_counts.data(), recv_offsets.data(), MPI_DOUBLE, handle(kind_ == Kind::world));
}

std::vector<double> Comm::gather(const std::vector<double>& local) const {
  if (size_ == 1) return local;
  CommTimer t(*this);
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(size_), offsets(size_);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, handle(kind_ == Kind::world));
  std::vector<double> all;
  if (rank_ == 0) {
    long total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = static_cast<int>(total);
      total += counts[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(local.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
              0, handle(kind_ == Kind::world));
  return all;
}

void Comm::barrier() const {
  if (size_ == 1) return;
  CommTimer t(*this);
  MPI_Barrier(handle(kind_ == Kind::world));
}

void Comm::sleeping_barrier() const {
  if (size_ == 1) return;
  CommTimer t(*this);
  MPI_Request req;
  MPI_Ibarrier(handle(kind_ == Kind::world), &req);
  int done = 0;
  for (MPI_Test(&req, &done, MPI_STATUS_IGNORE); !done; MPI_Test(&req, &done, MPI_STATUS_IGNORE))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Comm::abort(int code) const {
  if (started()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else  // serial backend: one process

Comm::Comm(Kind kind) : kind_(kind) {}

Comm& Comm::world() {
  static Comm c(Kind::world);
  return c;
}

Comm& Comm::self() { return world(); }

void comm_init(int&, char**&) {}
void comm_finalize() {}

double Comm::sum(double local) const { return local; }
std::int64_t Comm::sum(std::int64_t local) const { return local; }
void Comm::sum(std::vector<double>&) const {}
double Comm::max(double local) const { return local; }
void Comm::max(std::vector<double>&) const {}
double Comm::min(double local) const { return local; }
bool Comm::any(bool local) const { return local; }
std::uint32_t Comm::any_bits(std::uint32_t local) const { return local; }

void Comm::sendrecv(const double* send, std::size_t n, int, double* recv, std::size_t m,
                    int) const {
  std::copy_n(send, std::min(n, m), recv);
}

void Comm::alltoallv(const double* send, const std::vector<int>& send_counts,
                     const std::vector<int>& send_offsets, double* recv,
                     const std::vector<int>&, const std::vector<int>& recv_offsets) const {
  std::copy_n(send + send_offsets[0], send_counts[0], recv + recv_offsets[0]);
}

std::vector<double> Comm::gather(const std::vector<double>& local) const { return local; }
void Comm::barrier() const {}
void Comm::sleeping_barrier() const {}
void Comm::abort(int code) const { std::exit(code); }

#endif

}  // namespace sandflow
