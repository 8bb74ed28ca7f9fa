// `sandflow analyze bedforms` on a synthetic run directory with known answers: the table, the
// figure data and figures, batch against in-place accumulators, and bad inputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <regex>

#include "../app/cli_support.hpp"
#include "../io/io_test_support.hpp"
#include "analysis/csv_table.hpp"
#include "analysis/transport.hpp"
#include "core/atomic_file.hpp"
#include "synthetic_run.hpp"

using namespace sandflow;
using analysis::test::SyntheticRun;
namespace fs = std::filesystem;

namespace {

real json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no " << key << " in summary.json";
    return NAN;
  }
  return std::stod(m[1].str());
}

/// Every file of the run outside analysis/, and analysis/accumulated/, with its content.
std::map<std::string, std::string> run_data(const fs::path& run) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), run).string();
    if (rel.rfind("analysis/", 0) == 0 && rel.rfind("analysis/accumulated/", 0) != 0) continue;
    out[rel] = io::test::slurp(e.path());
  }
  return out;
}

/// A copy of the synthetic run, if SANDFLOW_KEEP_SYNTHETIC_RUN names a folder (the docs'
/// figures are drawn from it).
void keep_copy(const fs::path& run) {
  if (const char* keep = std::getenv("SANDFLOW_KEEP_SYNTHETIC_RUN")) {
    fs::remove_all(keep);
    fs::copy(run, keep, fs::copy_options::recursive);
  }
}

}  // namespace

TEST(AnalyzeBedforms, SyntheticRunGivesTheKnownBedformsTransportAndJumps) {
  io::test::ScratchDir dir;
  const fs::path run = dir.path() / "run";
  const auto known = analysis::test::write_synthetic_run(run);
  const auto before = run_data(run);
  const bool plots = io::test::python_has("matplotlib") && io::test::python_has("numpy");
  const auto r =
      cli_support::sandflow("analyze bedforms " + run.string() +
                            " --plot-script " SANDFLOW_SOURCE_DIR "/scripts/plot_bedforms.py");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path out = run / "analysis";
  const std::string js = io::test::slurp(out / "summary.json");
  const real d = SyntheticRun::d;
  // Each key once: a JSON reader keeps only one of two equal keys (D* and the deposition rates
  // were both "D_star").
  {
    std::map<std::string, int> seen;
    const std::regex key("\n  \"([A-Za-z0-9_]+)\": ");
    for (auto it = std::sregex_iterator(js.begin(), js.end(), key); it != std::sregex_iterator();
         ++it)
      EXPECT_EQ(++seen[(*it)[1].str()], 1) << (*it)[1].str();
    EXPECT_GT(seen.size(), 40u);
  }
  // Bedforms: the bed surface is exact (the solid fraction is linear across the level) and the
  // sinusoid band-limited, so the lag, the spectrum and the moving-frame profile are exact up
  // to round-off and the lag's Newton tolerance: 1e-9 relative.
  EXPECT_NEAR(json_number(js, "L_d_over_d"), 32, 32e-9);
  EXPECT_NEAR(json_number(js, "H_d_over_d"), 2, 2e-9);
  EXPECT_NEAR(json_number(js, "U_d_over_U_b"), 0.017, 0.017e-9);
  // Shear velocities from the driving gradient (tau = -dp/dx H_b), same 1e-9.
  EXPECT_NEAR(json_number(js, "u_star_skin"), SyntheticRun::u_skin, 1e-9 * SyntheticRun::u_skin);
  EXPECT_NEAR(json_number(js, "u_star"), SyntheticRun::u_total, 1e-9 * SyntheticRun::u_total);
  EXPECT_NEAR(json_number(js, "H_b"), known.h_b, 1e-9 * known.h_b);
  const analysis::Sediment sed{d, 2500, 1000, 1e-6};
  EXPECT_NEAR(json_number(js, "theta"), analysis::shields(sed, SyntheticRun::u_skin), 1e-9);
  EXPECT_NEAR(json_number(js, "q_bf_star"),
              0.5 * 0.017 * SyntheticRun::U_b * 2 * d / 2 / (d * sed.sqrt_gRd()), 1e-9);
  // Jumps: the histogram of the scheduled hops, count for count.
  EXPECT_EQ(static_cast<long>(json_number(js, "jumps")), known.jumps);
  const auto h = analysis::read_csv(out / "jump_lengths.csv");
  ASSERT_EQ(h.rows.size(), known.jump_counts.size());
  for (std::size_t b = 0; b < h.rows.size(); ++b)
    EXPECT_EQ(static_cast<long>(h.rows[b][2]), known.jump_counts[b]) << "bin " << b;
  // Every table of the figures, and the figures themselves when matplotlib is there.
  for (const char* f :
       {"summary.csv", "summary.md", "space_time.csv", "bed_profiles.csv", "displacement.csv",
        "moving_frame.csv", "moving_frame_meta.csv", "loads_profile.csv", "trajectories.csv",
        "shields_diagram.csv", "entrainment_functions.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  if (plots) {
    for (const char* f :
         {"space_time.png", "bed_profiles.png", "concentration.png", "fluid_velocity.png",
          "trajectories.png", "jump_pdf.png", "entrainment.png", "vertical_flux.png", "loads.png",
          "thickness.png", "shields.png"})
      EXPECT_TRUE(fs::exists(out / "figures" / f)) << f;
  } else {
    EXPECT_NE(r.output.find("figures skipped"), std::string::npos) << r.output;
  }
  // The run's own data, the accumulators included, are untouched.
  EXPECT_TRUE(run_data(run) == before);
  keep_copy(run);
  // A window of the later half (t* from 40): fewer rows and snapshots, the same bedforms. Its
  // first row no longer has a crest on a cell centre: crest minus trough of the samples of a
  // sinusoid with 16 cells per wavelength lies in [2 A cos(pi/16), 2 A].
  const auto w =
      cli_support::sandflow("analyze bedforms --no-plots " + run.string() + " --window 40:100");
  ASSERT_EQ(w.code, 0) << w.output;
  const std::string jw = io::test::slurp(out / "summary.json");
  EXPECT_NEAR(json_number(jw, "U_d_over_U_b"), 0.017, 0.017e-9);
  EXPECT_LE(json_number(jw, "H_d_over_d"), 2 + 2e-9);
  EXPECT_GE(json_number(jw, "H_d_over_d"), 2 * std::cos(pi / 16));
  const real t_star_s = SyntheticRun::U_b / known.h_b;  // t* per second
  const long in_window = static_cast<long>(std::floor((1.0 - 40 / t_star_s) / 0.05 + 1e-9)) + 1;
  EXPECT_EQ(static_cast<long>(json_number(jw, "grain_samples")), in_window);
}

TEST(AnalyzeBedforms, BatchAndInPlaceAccumulatorsAgree) {
  // The same synthetic run twice: with its snapshots (batch: the command re-reads them with
  // the U_d it measures) and without (in place: the averages the run accumulated with the
  // exact U_d, through a checkpoint). Grains sit at bin centres, so the 1e-12 difference of
  // the frame velocities moves none across a bin edge: the tables agree to 1e-9 (round-off of
  // the text and of sums taken in the same order).
  io::test::ScratchDir dir;
  const fs::path batch = dir.path() / "batch", inplace = dir.path() / "inplace";
  analysis::test::write_synthetic_run(batch, true);
  analysis::test::write_synthetic_run(inplace, false);
  const auto a = cli_support::sandflow("analyze bedforms --no-plots " + batch.string());
  const auto b = cli_support::sandflow("analyze bedforms --no-plots " + inplace.string());
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_NE(a.output.find("from snapshots"), std::string::npos) << a.output;
  EXPECT_NE(b.output.find("from accumulated"), std::string::npos) << b.output;
  for (const char* file :
       {"loads_profile.csv", "moving_frame.csv", "jump_lengths.csv", "jump_lengths_meta.csv"}) {
    const auto ta = analysis::read_csv(batch / "analysis" / file);
    const auto tb = analysis::read_csv(inplace / "analysis" / file);
    ASSERT_EQ(ta.names, tb.names) << file;
    ASSERT_EQ(ta.rows.size(), tb.rows.size()) << file;
    // Columns are compared on their own scale (largest magnitude in the column).
    for (std::size_t c = 0; c < ta.names.size(); ++c) {
      real scale = 0;
      for (const auto& row : ta.rows) scale = std::max(scale, std::abs(row[c]));
      for (std::size_t i = 0; i < ta.rows.size(); ++i)
        EXPECT_NEAR(ta.rows[i][c], tb.rows[i][c], 1e-9 * scale + 1e-300)
            << file << " column " << ta.names[c] << " row " << i;
    }
  }
  const auto ja = io::test::slurp(batch / "analysis" / "summary.json");
  const auto jb = io::test::slurp(inplace / "analysis" / "summary.json");
  for (const char* key : {"q_t_star", "q_b_star", "alpha_s", "mean_jump_over_d", "jumps",
                          "E_star_van_rijn", "delta_b_over_d"}) {
    const real qa = json_number(ja, key), qb = json_number(jb, key);
    EXPECT_GT(qa, 0) << key;
    EXPECT_NEAR(qa, qb, 1e-9 * qa) << key;
  }
}

TEST(AnalyzeBedforms, MissingOrCorruptFilesAreNamedAndNothingIsOverwritten) {
  io::test::ScratchDir dir;
  const fs::path clean = dir.path() / "clean";
  analysis::test::write_synthetic_run(clean);
  int k = 0;
  // Each case: a fresh copy, one thing broken; the command fails with exit code 2 and a message
  // naming the file (and the key or line), and leaves the run's files as they were.
  auto expect_error = [&](const std::function<void(const fs::path&)>& brk,
                          const std::vector<std::string>& words, const std::string& extra = "") {
    const fs::path run = dir.path() / ("case" + std::to_string(k++));
    fs::copy(clean, run, fs::copy_options::recursive);
    brk(run);
    const auto before = run_data(run);
    const auto r = cli_support::sandflow("analyze bedforms --no-plots " + run.string() + extra);
    EXPECT_EQ(r.code, 2) << r.output;
    for (const auto& w : words)
      EXPECT_NE(r.output.find(w), std::string::npos) << w << "\n" << r.output;
    EXPECT_TRUE(run_data(run) == before) << r.output;
  };
  expect_error([](const fs::path& r) { fs::remove(r / "bed_surface.csv"); },
               {"bed_surface.csv does not exist"});
  expect_error(
      [](const fs::path& r) {
        write_file_atomic(r / "diagnostics.csv", "time,u_bulk,dpdx\n0,0.39,-0.1\n0.01,0.39,x\n");
      },
      {"diagnostics.csv line 3", "\"dpdx\""});
  expect_error(
      [](const fs::path& r) {
        write_file_atomic(r / "diagnostics.csv", "time,u_bulk\n0,0.39\n0.5,0.39\n");
      },
      {"diagnostics.csv: no column \"dpdx\""});
  expect_error(
      [](const fs::path& r) { write_file_atomic(r / "snapshots" / "particles_000003.h5", "junk"); },
      {"particles_000003.h5 is not a readable HDF5 file"});
  expect_error(
      [](const fs::path& r) {
        write_file_atomic(r / "config.toml",
                          "[material]\ndensity = 2500.0\n[fluid]\nrho = 1000.0\n"
                          "u_bulk = 0.39\n[bed.mobile]\ndiameter = 0.0005\n");
      },
      {"config.toml: no [fluid] nu; pass --nu"});
  expect_error([](const fs::path& r) { write_file_atomic(r / "config.toml", "[fluid\nnu = "); },
               {"config.toml"});
  expect_error([](const fs::path& r) { fs::remove(r / "config.toml"); },
               {"config.toml does not exist"});
  expect_error([](const fs::path&) {}, {"--window 5:2", "start < end"}, " --window 5:2");
  expect_error(
      [](const fs::path& r) {
        fs::remove_all(r / "snapshots");
        fs::remove_all(r / "analysis");
      },
      {"no particle snapshot", "accumulated/moving_frame.csv"});
  expect_error(
      [](const fs::path& r) {
        fs::remove_all(r / "snapshots");
        write_file_atomic(r / "analysis" / "accumulated" / "moving_frame_meta.csv", "nx,ny\n");
      },
      {"moving_frame_meta.csv: expected one row"});
  // The run's parameters on the command line instead of a missing config: it runs.
  const fs::path run = dir.path() / "noconfig";
  fs::copy(clean, run, fs::copy_options::recursive);
  fs::remove(run / "config.toml");
  const auto r = cli_support::sandflow("analyze bedforms --no-plots " + run.string() +
                                       " --dp 0.0005 --rho-s 2500 --rho-f 1000 --nu 1e-6 "
                                       "--u-bulk 0.39 --top 0.01 --width 0.004");
  EXPECT_EQ(r.code, 0) << r.output;
}

// A coupled run's stages.csv sets the default windows: the bedforms after the release (the last
// stage), u*' over the second half of the stage before it (the frozen bed). Here the frozen
// stage is [0.3, 0.6] s, where the synthetic driving is already the developed one, so u*' comes
// out as u_total (without the file it is u_skin, from the first tenth: the test above).
TEST(AnalyzeBedforms, StagesFileSetsTheDefaultWindows) {
  io::test::ScratchDir dir;
  const fs::path run = dir.path() / "run";
  analysis::test::write_synthetic_run(run);
  write_file_atomic(run / "stages.csv", "time,stage,step\n0,0,0\n0.3,1,30\n0.6,2,60\n");
  const auto r = cli_support::sandflow("analyze bedforms " + run.string() + " --plot-script \"\"");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string js = io::test::slurp(run / "analysis" / "summary.json");
  EXPECT_NEAR(json_number(js, "u_star_skin"), SyntheticRun::u_total, 1e-9 * SyntheticRun::u_total);
  EXPECT_NEAR(json_number(js, "u_star"), SyntheticRun::u_total, 1e-9 * SyntheticRun::u_total);
  EXPECT_NEAR(json_number(js, "L_d_over_d"), 32, 32e-9);  // the bed after the release: the same
}
