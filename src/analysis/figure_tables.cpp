#include "analysis/figure_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/csv_table.hpp"
#include "analysis/transport.hpp"

namespace sandflow::analysis {

void write_figure_tables(const std::filesystem::path& out, const BedformSummary& s,
                         const BedSurfaceSeries& bed, const BedformGeometry& geo,
                         const FrameFields& fields, const LoadProfiles& lp,
                         const std::vector<std::vector<double>>& trajectories) {
  const real d = s.sediment.d, eta0 = s.initial_bed, tscale = s.u_bulk / s.h_b;
  const real qs = d * s.sediment.sqrt_gRd(), es = s.sediment.sqrt_gRd();
  write_frame_fields(out, fields);
  {
    std::vector<std::string> names{"t_star"};
    for (real x : bed.x) names.push_back(fmt::format("{}", x / d));
    std::vector<std::vector<double>> r;
    for (std::size_t i = 0; i < bed.time.size(); ++i) {
      std::vector<double> row{bed.time[i] * tscale};
      for (real e : bed.eta[i]) row.push_back((e - eta0) / d);
      r.push_back(std::move(row));
    }
    write_csv(out / "space_time.csv", names, r);
  }
  {
    // The moving-frame profiles, at most 12 of them evenly spread over the window.
    const std::size_t n = geo.frame_profiles.size(), step = std::max<std::size_t>(1, n / 12);
    std::vector<std::string> names{"X_over_d", "mean"};
    for (std::size_t k = 0; k < n; k += step)
      names.push_back(fmt::format("t*={:.4g}", geo.time[k] * tscale));
    std::vector<std::vector<double>> r;
    for (std::size_t i = 0; i < bed.x.size(); ++i) {
      std::vector<double> row{bed.x[i] / d, (geo.mean_profile[i] - eta0) / d};
      for (std::size_t k = 0; k < n; k += step)
        row.push_back((geo.frame_profiles[k][i] - eta0) / d);
      r.push_back(std::move(row));
    }
    write_csv(out / "bed_profiles.csv", names, r);
    std::vector<std::vector<double>> dr;
    for (std::size_t k = 0; k < n; ++k)
      dr.push_back({geo.time[k] * tscale, geo.displacement[k] / d,
                    s.migration * (geo.time[k] - geo.t0) / d});
    write_csv(out / "displacement.csv", {"t_star", "measured_over_d", "fit_over_d"}, dr);
  }
  {
    std::vector<std::string> names{
        "X_over_d", "eta_over_d", "y_cr_over_d",    "y_half_over_d",  "y_dilute_over_d", "q_t_star",
        "q_b_star", "q_s_star",   "delta_b_over_d", "delta_s_over_d", "u_layer_over_U_b"};
    for (real l : s.levels) names.push_back(fmt::format("entrainment_star_{}", l));
    for (real l : s.levels) names.push_back(fmt::format("deposition_star_{}", l));
    std::vector<std::vector<double>> r;
    for (std::size_t i = 0; i < lp.X.size(); ++i) {
      std::vector<double> row{lp.X[i] / d,
                              (lp.y_bed[i] - eta0) / d,
                              (lp.y_cr[i] - eta0) / d,
                              (lp.y_half[i] - eta0) / d,
                              (lp.y_dilute[i] - eta0) / d,
                              lp.q_t[i] / qs,
                              lp.q_b[i] / qs,
                              lp.q_s[i] / qs,
                              lp.delta_b[i] / d,
                              lp.delta_s[i] / d,
                              lp.u_layer[i] / s.u_bulk};
      for (std::size_t l = 0; l < s.levels.size(); ++l) row.push_back(lp.q_e[l][i] / es);
      for (std::size_t l = 0; l < s.levels.size(); ++l) row.push_back(lp.q_d[l][i] / es);
      r.push_back(std::move(row));
    }
    write_csv(out / "loads_profile.csv", names, r);
  }
  write_csv(out / "trajectories.csv", {"set", "id", "t_star", "x_over_d", "y_over_d", "u_p"},
            trajectories);
  {
    const auto c = shields_curves(s.sediment, 0.5, 200, 80);
    std::vector<std::vector<double>> r;
    for (std::size_t i = 0; i < c.d_star.size(); ++i)
      r.push_back({c.d_star[i], c.theta_cr[i], c.theta_susp_van_rijn[i], c.theta_susp_bagnold[i]});
    write_csv(out / "shields_diagram.csv",
              {"D_star", "theta_cr", "theta_suspension_van_rijn", "theta_suspension_bagnold"}, r);
    std::vector<std::vector<double>> e;
    for (int i = 0; i <= 60; ++i) {
      const real th = 0.04 * std::pow(25.0, i / 60.0);  // theta from 0.04 to 1
      const real us = std::sqrt(th * gravity * s.sediment.R() * d);
      e.push_back({th, entrainment_van_rijn(s.sediment, us) / es,
                   entrainment_smith_mclean(s.sediment, us, s.w_s) / es,
                   entrainment_garcia_parker(s.sediment, us, s.w_s) / es});
    }
    write_csv(out / "entrainment_functions.csv",
              {"theta", "van_rijn_1984", "smith_mclean_1977", "garcia_parker_1991"}, e);
  }
}

}  // namespace sandflow::analysis
