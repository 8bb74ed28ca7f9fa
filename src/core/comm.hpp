#pragma once
// Every global reduction goes through this communicator. One rank for now; the MPI backend
// replaces the bodies, not the call sites.
#include <algorithm>
#include <cstdint>

namespace sandflow {

class Comm {
 public:
  int rank() const { return 0; }
  int size() const { return 1; }
  bool is_root() const { return rank() == 0; }
  double sum(double local) const { return local; }
  std::int64_t sum(std::int64_t local) const { return local; }
  double max(double local) const { return local; }
  double min(double local) const { return local; }
};

}  // namespace sandflow
