#pragma once
// Progress of a long run: simulated time, rate and ETA, printed at most every `interval_s`.
#include <chrono>
#include <string>

namespace sandflow {

class Progress {
 public:
  Progress(std::string label, double t_start, double t_end, double interval_s = 10.0);
  /// Call every step; prints when `interval_s` of wall time passed since the last line.
  void update(double t_sim, long step, const std::string& extra = "");
  /// Whether update() would print now (call it every step, as update): callers whose `extra`
  /// costs a pass over the grains (or a collective operation: decide with Comm::any) build it
  /// only then.
  bool due(long step);
  void finish(double t_sim, long step);
  double elapsed_s() const;

 private:
  using clock = std::chrono::steady_clock;
  std::string label_;
  double t_start_, t_end_, interval_s_;
  clock::time_point wall_start_, last_print_;
  long step_start_ = -1;
};

/// "1h02m", "3m05s", "12.3s".
std::string format_duration(double seconds);

}  // namespace sandflow
