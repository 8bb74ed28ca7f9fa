#include "analysis/trajectories.hpp"

#include <cmath>
#include <random>

namespace sandflow::analysis {

namespace {
/// Up to `count` of `from`, chosen at random without repetition (partial Fisher-Yates on a
/// 64-bit Mersenne Twister, whose sequence the C++ standard fixes).
std::vector<std::int64_t> choose(std::vector<std::int64_t> from, int count, std::mt19937_64& rng) {
  const std::size_t k = std::min(from.size(), static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng() % (from.size() - i));
    std::swap(from[i], from[j]);
  }
  from.resize(k);
  return from;
}
}  // namespace

TrackedGrains select_tracked(const dem::Particles& p, const std::vector<real>& eta, real length,
                             real d, const TrajectoryRule& rule) {
  const auto n = static_cast<long>(eta.size());
  const real dx = length / static_cast<real>(n);
  std::vector<std::int64_t> fast, surface;
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.is_fixed(g)) continue;
    real x = std::fmod(p.x[g], length);
    if (x < 0) x += length;
    const long i = std::min(n - 1, static_cast<long>(x / dx));
    const real slope = (eta[static_cast<std::size_t>((i + 1) % n)] -
                        eta[static_cast<std::size_t>((i + n - 1) % n)]) /
                       (2 * dx);
    const real h = eta[static_cast<std::size_t>(i)];
    if (slope > 0 && p.vx[g] > rule.speed) fast.push_back(p.id[g]);
    if (std::abs(p.y[g] - h) < d) surface.push_back(p.id[g]);
  }
  std::mt19937_64 rng(rule.seed);
  TrackedGrains t;
  t.fast = choose(std::move(fast), rule.fast_count, rng);
  t.surface = choose(std::move(surface), rule.surface_count, rng);
  return t;
}

}  // namespace sandflow::analysis
