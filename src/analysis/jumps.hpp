#pragma once
// Streamwise jump lengths (paper section 5.3): a grain is jumping while its streamwise velocity
// exceeds the threshold U_d. Sampled at the output times, a jump starts at the first sample
// with u_p > U_d and ends at the next sample with u_p <= U_d; its length is the streamwise
// distance between the two, unwrapped across the periodic boundary: of the periodic images of
// each step between samples, the one nearest to the step the grain's two velocities predict,
// (u_1 + u_2) / 2 dt. (The image nearest to zero, which assumes steps below L_x / 2, fails
// for saltating grains: 0.3 m/s over the 0.2 s between a ripple run's snapshots is 0.06 m, more
// than half of a 0.1 m box.) A grain already jumping
// at its first sample, or still jumping at the last, gives no length (its jump is cut by the
// window). Accumulated in place during a run or from the snapshots afterwards.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/types.hpp"
#include "dem/particles.hpp"
#include "core/archive.hpp"

namespace sandflow::analysis {

/// The periodic image of a streamwise step d between two samples (period L) nearest to the step
/// the grain's velocities predict, (u_1 + u_2) / 2 dt (the header's rule).
inline real periodic_step(real d, real predicted, real L) {
  return d - L * std::nearbyint((d - predicted) / L);
}

struct JumpParams {
  real threshold = 0;  // U_d [m/s]
  real length = 0;     // periodic length L_x [m]
  real bin_width = 0;  // histogram bin [m]
  int bins = 0;        // lengths from 0 to bins * bin_width; beyond: `overflow`
};

class JumpStatistics {
 public:
  explicit JumpStatistics(JumpParams prm);
  /// One output time; fixed grains are ignored.
  void add(double time, const dem::Particles& p);
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);
  /// dir/jump_lengths.csv: bin edges, counts and the probability density [1/m] (of all jumps,
  /// the overflow included); dir/jump_lengths_meta.csv: jumps, overflow, mean and max [m].
  void write(const std::filesystem::path& dir) const;

  const JumpParams& params() const { return prm_; }
  const std::vector<long>& counts() const { return counts_; }
  long overflow() const { return overflow_; }
  long jumps() const { return jumps_; }
  real mean_length() const { return jumps_ ? sum_ / static_cast<real>(jumps_) : 0; }
  real max_length() const { return max_; }

 private:
  enum State : std::uint8_t { resting = 0, jumping = 1, cut = 2 };
  JumpParams prm_;
  std::unordered_map<std::int64_t, std::size_t> slot_;
  std::vector<std::int64_t> id_;
  std::vector<real> last_x_, last_u_, unwrapped_, start_;
  double last_time_ = 0;  // of the previous sample
  bool timed_ = false;    // last_u_ and last_time_ hold a previous sample's values
  std::vector<std::uint8_t> state_;
  std::vector<long> counts_;
  long overflow_ = 0, jumps_ = 0;
  real sum_ = 0, max_ = 0;
};

struct JumpHistogram {
  std::vector<real> lo, hi, pdf;  // [m], [m], [1/m]
  std::vector<long> count;
  long jumps = 0, overflow = 0;
  real mean = 0, max = 0;  // [m]
};
/// Reads back what JumpStatistics::write wrote (for `analyze bedforms` without snapshots).
JumpHistogram read_jump_histogram(const std::filesystem::path& dir);
/// Writes `h` as JumpStatistics::write does.
void write_jump_histogram(const std::filesystem::path& dir, const JumpHistogram& h);

}  // namespace sandflow::analysis
