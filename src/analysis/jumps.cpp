#include "analysis/jumps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/csv_table.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

JumpStatistics::JumpStatistics(JumpParams prm) : prm_(prm) {
  if (!(prm_.length > 0) || !(prm_.bin_width > 0) || prm_.bins < 1)
    throw InputError("jump statistics: needs L_x > 0, a bin width > 0 and at least one bin");
  counts_.assign(static_cast<std::size_t>(prm_.bins), 0);
}

void JumpStatistics::add(double time, const dem::Particles& p) {
  const real L = prm_.length;
  const real dt = timed_ ? static_cast<real>(time - last_time_) : 0;
  for (std::size_t g = 0; g < p.size(); ++g) {
    if (p.is_fixed(g)) continue;
    const bool fast = p.vx[g] > prm_.threshold;
    const auto [it, fresh] = slot_.try_emplace(p.id[g], id_.size());
    const std::size_t s = it->second;
    if (fresh) {
      id_.push_back(p.id[g]);
      last_x_.push_back(p.x[g]);
      last_u_.push_back(p.vx[g]);
      unwrapped_.push_back(p.x[g]);
      start_.push_back(0);
      state_.push_back(fast ? cut : resting);
      continue;
    }
    // The image of the step nearest to the one the velocities predict (header). A grain that
    // first appears now has no velocity before: 0 predicted.
    real d = p.x[g] - last_x_[s];
    const real predicted = 0.5 * (last_u_[s] + p.vx[g]) * dt;
    d = periodic_step(d, predicted, L);
    last_x_[s] = p.x[g];
    last_u_[s] = p.vx[g];
    unwrapped_[s] += d;
    if (state_[s] == resting && fast) {
      state_[s] = jumping;
      start_[s] = unwrapped_[s];
    } else if (state_[s] != resting && !fast) {
      if (state_[s] == jumping) {
        const real len = unwrapped_[s] - start_[s];
        ++jumps_;
        sum_ += len;
        max_ = std::max(max_, len);
        const long b = static_cast<long>(std::floor(std::max<real>(len, 0) / prm_.bin_width));
        if (b >= prm_.bins)
          ++overflow_;
        else
          ++counts_[static_cast<std::size_t>(b)];
      }
      state_[s] = resting;
    }
  }
  last_time_ = time;
  timed_ = true;
}

void JumpStatistics::save(ArchiveWriter& w, const std::string& prefix) const {
  w.put(prefix + ".params", std::vector<real>{prm_.threshold, prm_.length, prm_.bin_width,
                                              static_cast<real>(prm_.bins)});
  w.put(prefix + ".id", id_);
  w.put(prefix + ".last_x", last_x_);
  w.put(prefix + ".last_u", last_u_);
  w.put(prefix + ".last_time", std::vector<double>{timed_ ? last_time_ : std::nan("")});
  w.put(prefix + ".unwrapped", unwrapped_);
  w.put(prefix + ".start", start_);
  w.put(prefix + ".state", state_);
  w.put(prefix + ".counts", counts_);
  w.put(prefix + ".totals", std::vector<long>{overflow_, jumps_});
  w.put(prefix + ".sums", std::vector<real>{sum_, max_});
}

void JumpStatistics::load(const ArchiveReader& r, const std::string& prefix) {
  const std::vector<real> mine{prm_.threshold, prm_.length, prm_.bin_width,
                               static_cast<real>(prm_.bins)};
  if (r.get_vector<real>(prefix + ".params") != mine)
    throw InputError(
        fmt::format("{}: the jump statistics saved under \"{}\" were set up with "
                    "another threshold, length or histogram",
                    r.source(), prefix));
  id_ = r.get_vector<std::int64_t>(prefix + ".id");
  last_x_ = r.get_vector<real>(prefix + ".last_x");
  // Checkpoints written before the velocities were kept: the next step is unwrapped to the
  // nearest image of zero, as then.
  const bool has_u = r.has(prefix + ".last_u");
  last_u_ = has_u ? r.get_vector<real>(prefix + ".last_u") : std::vector<real>(last_x_.size(), 0);
  const double t = has_u ? r.get_vector<double>(prefix + ".last_time").at(0) : std::nan("");
  timed_ = !std::isnan(t);
  last_time_ = timed_ ? t : 0;
  unwrapped_ = r.get_vector<real>(prefix + ".unwrapped");
  start_ = r.get_vector<real>(prefix + ".start");
  state_ = r.get_vector<std::uint8_t>(prefix + ".state");
  counts_ = r.get_vector<long>(prefix + ".counts");
  const auto totals = r.get_vector<long>(prefix + ".totals");
  const auto sums = r.get_vector<real>(prefix + ".sums");
  const std::size_t n = id_.size();
  if (last_x_.size() != n || last_u_.size() != n || unwrapped_.size() != n || start_.size() != n ||
      state_.size() != n ||
      counts_.size() != static_cast<std::size_t>(prm_.bins) || totals.size() != 2 ||
      sums.size() != 2)
    throw InputError(fmt::format("{}: the jump statistics under \"{}\" are inconsistent",
                                 r.source(), prefix));
  overflow_ = totals[0];
  jumps_ = totals[1];
  sum_ = sums[0];
  max_ = sums[1];
  slot_.clear();
  for (std::size_t s = 0; s < n; ++s) slot_[id_[s]] = s;
}

void JumpStatistics::write(const std::filesystem::path& dir) const {
  JumpHistogram h;
  const real total = static_cast<real>(jumps_);
  for (int b = 0; b < prm_.bins; ++b) {
    const long n = counts_[static_cast<std::size_t>(b)];
    h.lo.push_back(b * prm_.bin_width);
    h.hi.push_back((b + 1) * prm_.bin_width);
    h.count.push_back(n);
    h.pdf.push_back(total > 0 ? static_cast<real>(n) / (total * prm_.bin_width) : 0.0);
  }
  h.jumps = jumps_;
  h.overflow = overflow_;
  h.mean = mean_length();
  h.max = max_;
  write_jump_histogram(dir, h);
}

void write_jump_histogram(const std::filesystem::path& dir, const JumpHistogram& h) {
  std::vector<std::vector<double>> rows;
  for (std::size_t b = 0; b < h.lo.size(); ++b)
    rows.push_back({h.lo[b], h.hi[b], static_cast<double>(h.count[b]), h.pdf[b]});
  write_csv(dir / "jump_lengths.csv", {"length_lo", "length_hi", "count", "pdf"}, rows);
  write_csv(dir / "jump_lengths_meta.csv", {"jumps", "overflow", "mean", "max"},
            {{static_cast<double>(h.jumps), static_cast<double>(h.overflow), h.mean, h.max}});
}

JumpHistogram read_jump_histogram(const std::filesystem::path& dir) {
  const auto t = read_csv(dir / "jump_lengths.csv");
  JumpHistogram h;
  const auto lo = t.column("length_lo"), hi = t.column("length_hi"), c = t.column("count"),
             p = t.column("pdf");
  for (const auto& r : t.rows) {
    h.lo.push_back(r[lo]);
    h.hi.push_back(r[hi]);
    h.count.push_back(static_cast<long>(r[c]));
    h.pdf.push_back(r[p]);
  }
  const auto m = read_csv(dir / "jump_lengths_meta.csv");
  if (m.rows.size() != 1) throw InputError(fmt::format("{}: expected one row", m.file.string()));
  h.jumps = static_cast<long>(m.rows[0][m.column("jumps")]);
  h.overflow = static_cast<long>(m.rows[0][m.column("overflow")]);
  h.mean = m.rows[0][m.column("mean")];
  h.max = m.rows[0][m.column("max")];
  return h;
}

}  // namespace sandflow::analysis
