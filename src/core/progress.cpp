#include "core/progress.hpp"

#include <cmath>

#include "core/log.hpp"

namespace sandflow {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) return fmt::format("{:.1f}s", s);
  const long t = static_cast<long>(s);
  if (t < 3600) return fmt::format("{}m{:02d}s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{}h{:02d}m", t / 3600, static_cast<int>((t % 3600) / 60));
}

Progress::Progress(std::string label, double t_start, double t_end, double interval_s)
    : label_(std::move(label)), t_start_(t_start), t_end_(t_end), interval_s_(interval_s),
      wall_start_(clock::now()), last_print_(wall_start_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(clock::now() - wall_start_).count();
}

bool Progress::due(long step) {
  if (step_start_ < 0) step_start_ = step;  // the rate counts from the first call
  return std::chrono::duration<double>(clock::now() - last_print_).count() >= interval_s_;
}

void Progress::update(double t_sim, long step, const std::string& extra) {
  if (!due(step)) return;
  last_print_ = clock::now();
  const double wall = elapsed_s();
  const double done = t_sim - t_start_;
  const double rate = done / wall;  // simulated seconds per wall second
  const double eta = rate > 0 ? (t_end_ - t_sim) / rate : -1;
  const double pct = t_end_ > t_start_ ? 100.0 * done / (t_end_ - t_start_) : 100.0;
  log::info("[{}] t = {:.6g} s / {:.6g} s ({:.1f} %), step {}, {:.3g} steps/s, ETA {}{}{}",
            label_, t_sim, t_end_, pct, step, static_cast<double>(step - step_start_) / wall,
            format_duration(eta), extra.empty() ? "" : ", ", extra);
}

void Progress::finish(double t_sim, long step) {
  log::info("[{}] done: t = {:.6g} s, step {}, wall {}", label_, t_sim, step,
            format_duration(elapsed_s()));
}

}  // namespace sandflow
