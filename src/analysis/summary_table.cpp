#include "analysis/summary_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"

namespace sandflow::analysis {

namespace fs = std::filesystem;

namespace {

std::string json_list(const std::vector<real>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.6g}", i ? ", " : "", v[i]);
  return "[" + s + "]";
}

}  // namespace

void write_summary_tables(const fs::path& out, const BedformSummary& s) {
  const real d = s.sediment.d, qs = d * s.sediment.sqrt_gRd(), es = s.sediment.sqrt_gRd();
  // One list drives the CSV, the JSON and the Markdown table.
  struct Item {
    const char* key;
    const char* label;
    real value;
  };
  std::vector<Item> items = {
      {"u_star", "total shear velocity u* [m/s]", s.shear.total},
      {"u_star_skin", "skin-friction shear velocity u*' [m/s]", s.shear.skin},
      {"u_star_form", "form and collision shear velocity u*'' [m/s]", s.shear.form},
      {"form_share", "u*''^2 / u*^2", s.shear.form_share()},
      {"Re_p", "particle Reynolds number Re_p", s.re_p},
      {"D_star", "D* (eq. 12)", s.d_star},
      {"theta_cr", "critical Shields parameter theta_cr (Brownlie)", s.theta_cr},
      {"ws_over_u_star_skin", "w_s / u*'", s.ws_over_u},
      {"theta", "Shields parameter theta", s.theta},
      {"theta_over_theta_cr", "mobility theta / theta_cr", s.theta / s.theta_cr},
      {"transport_stage", "transport stage T (eq. 13)", s.stage},
      {"reference_level_over_d", "van Rijn's reference level a / d_p (max(H_d / 2, k_s, 0.01 H_b))",
       s.reference_level / d},
      {"eps_cr", "critical concentration eps_s,cr (eq. 11 with a)", s.eps_cr},
      {"q_t_star", "total load q_t*", s.q_t / qs},
      {"q_b_star", "bed load q_b*", s.q_b / qs},
      {"q_s_star", "suspended load q_s*", s.q_s / qs},
      {"alpha_s", "suspended fraction alpha_s = q_s/q_t", s.alpha_s},
      {"L_d_over_d", "wavelength L_d / d_p", s.wavelength / d},
      {"H_d_over_d", "height H_d / d_p", s.height / d},
      {"U_d_over_U_b", "migration velocity U_d / U_b", s.migration / s.u_bulk},
      {"q_bf_star", "bedform transport q_bf* (eq. 10)", s.q_bf / qs},
      {"delta_b_over_d", "bed-load layer thickness / d_p", s.delta_b / d},
      {"delta_s_over_d", "suspended layer thickness / d_p", s.delta_s / d},
      {"w_s", "settling velocity w_s [m/s]", s.w_s},
      {"E_star_van_rijn", "van Rijn (1984) entrainment E*", s.e_van_rijn / es},
      {"E_star_smith_mclean", "Smith & McLean (1977) entrainment E*", s.e_smith_mclean / es},
      {"E_star_garcia_parker", "Garcia & Parker (1991) entrainment E*", s.e_garcia_parker / es},
      {"mean_jump_over_d", "mean jump length / d_p", s.mean_jump / d},
  };
  std::string csv = "quantity,value\n", md, js = "{\n";
  md += fmt::format(
      "# Bedform analysis\n\nWindow t* in [{:.4g}, {:.4g}], skin friction from t* in "
      "[{:.4g}, {:.4g}]; grain statistics from {} ({} output times).\n\n",
      s.t_star_lo, s.t_star_hi, s.skin_t_star_lo, s.skin_t_star_hi, s.grain_source,
      s.grain_samples);
  md += "| quantity | value |\n|---|---|\n";
  for (const auto& it : items) {
    csv += fmt::format("{},{}\n", it.key, it.value);
    js += fmt::format("  \"{}\": {},\n", it.key,
                      std::isfinite(it.value) ? fmt::format("{}", it.value) : "null");
    md += fmt::format("| {} | {:.3g} |\n", it.label, it.value);
  }
  std::vector<real> qe, qd;
  for (std::size_t l = 0; l < s.levels.size(); ++l) {
    qe.push_back(s.q_e[l] / es);
    qd.push_back(s.q_d[l] / es);
    csv +=
        fmt::format("entrainment_star_{},{}\ndeposition_star_{},{}\n", s.levels[l], qe.back(),
                    s.levels[l], qd.back());
    md += fmt::format(
        "| entrainment E* at eps_s = {} | {:.3g} |\n| deposition D* at eps_s = {} "
        "| {:.3g} |\n",
        s.levels[l], qe.back(), s.levels[l], qd.back());
  }
  // The rates by level are named in words: "D_star" is the dimensionless grain size (eq. 12).
  js += fmt::format("  \"levels\": {},\n  \"entrainment_star\": {},\n  \"deposition_star\": {},\n",
                    json_list(s.levels), json_list(qe), json_list(qd));
  js += fmt::format(
      "  \"jumps\": {},\n  \"waves\": {},\n  \"grain_source\": \"{}\",\n"
      "  \"grain_samples\": {},\n  \"t_star_window\": [{}, {}],\n"
      "  \"skin_t_star_window\": [{}, {}],\n  \"d_p\": {},\n  \"rho_s\": {},\n"
      "  \"rho_f\": {},\n  \"nu\": {},\n  \"U_b\": {},\n  \"H_b\": {},\n"
      "  \"initial_bed\": {}\n}}\n",
      s.jumps, s.waves, s.grain_source, s.grain_samples, s.t_star_lo, s.t_star_hi, s.skin_t_star_lo,
      s.skin_t_star_hi, d, s.sediment.rho_s, s.sediment.rho_f, s.sediment.nu, s.u_bulk, s.h_b,
      s.initial_bed);
  md += fmt::format(
      "\nInputs: d_p = {} m, rho_s = {} kg/m^3, rho_f = {} kg/m^3, nu = {} m^2/s, "
      "U_b = {} m/s, H_b = {} m; {} jumps counted.\n",
      d, s.sediment.rho_s, s.sediment.rho_f, s.sediment.nu, s.u_bulk, s.h_b, s.jumps);
  write_file_atomic(out / "summary.csv", csv);
  write_file_atomic(out / "summary.json", js);
  write_file_atomic(out / "summary.md", md);
}

}  // namespace sandflow::analysis
