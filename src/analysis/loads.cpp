#include "analysis/loads.hpp"

#include <algorithm>

#include "analysis/bed_surface.hpp"
#include "analysis/column.hpp"

namespace sandflow::analysis {

LoadProfiles load_profiles(const FrameFields& f, real eps_cr, const std::vector<real>& levels) {
  LoadProfiles p;
  p.eps_cr = eps_cr;
  p.levels = levels;
  p.X = f.x_centres();
  p.q_e.assign(levels.size(), {});
  p.q_d.assign(levels.size(), {});
  const auto yc = f.y_centres();
  const auto& edges = f.bins.y_edges;
  const int ny = f.bins.ny();
  const real floor = edges.front();
  for (int i = 0; i < f.bins.nx; ++i) {
    const auto col = [&](const std::vector<real>& v) {
      return std::vector<real>(v.begin() + static_cast<long>(f.at(i, 0)),
                               v.begin() + static_cast<long>(f.at(i, 0) + ny));
    };
    const auto eps = col(f.eps), qx = col(f.flux_x), up = col(f.flux_up), dn = col(f.flux_down);
    const real y_bed = iso_height(eps, yc, bed_level, floor);
    const real y_cr = iso_height(eps, yc, eps_cr, floor);
    const real y_half = iso_height(eps, yc, 0.5, floor);
    const real y_dil = iso_height(eps, yc, 0.01, floor);
    const real top = edges.back();
    const real qt = integral_below(qx, edges, top);
    const real qb = integral_below(qx, edges, y_cr);
    p.y_bed.push_back(y_bed);
    p.y_cr.push_back(y_cr);
    p.y_half.push_back(y_half);
    p.y_dilute.push_back(y_dil);
    p.q_t.push_back(qt);
    p.q_b.push_back(qb);
    p.q_s.push_back(qt - qb);
    // Zero, not negative, where eps_s,cr lies outside [0.01, 0.5] (e.g. below the threshold of
    // motion, T <= 0, when eps_s,cr = 0 puts all of the load in the bed layer).
    p.delta_b.push_back(std::max<real>(y_cr - y_half, 0));
    p.delta_s.push_back(std::max<real>(y_dil - y_cr, 0));
    const real vol = integral_below(eps, edges, top) - integral_below(eps, edges, y_half);
    const real mom = qt - integral_below(qx, edges, y_half);
    p.u_layer.push_back(vol > 0 ? mom / vol : 0);
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const real y = iso_height(eps, yc, levels[l], floor);
      p.q_e[l].push_back(value_at(up, yc, y));
      p.q_d[l].push_back(-value_at(dn, yc, y));
    }
  }
  return p;
}

LoadSummary summarise(const LoadProfiles& p) {
  LoadSummary s;
  const real n = static_cast<real>(p.X.size());
  auto mean = [n](const std::vector<real>& v) {
    real sum = 0;
    for (real x : v) sum += x;
    return sum / n;
  };
  s.q_t = mean(p.q_t);
  s.q_b = mean(p.q_b);
  s.q_s = mean(p.q_s);
  s.alpha_s = s.q_t != 0 ? s.q_s / s.q_t : 0;  // from the domain-averaged loads, as the paper
  s.delta_b = mean(p.delta_b);
  s.delta_s = mean(p.delta_s);
  for (std::size_t l = 0; l < p.levels.size(); ++l) {
    s.q_e.push_back(mean(p.q_e[l]));
    s.q_d.push_back(mean(p.q_d[l]));
  }
  return s;
}

}  // namespace sandflow::analysis
