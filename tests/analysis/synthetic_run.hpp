#pragma once
// A synthetic run directory with known answers, as a coupled bedform run would leave it:
// config.toml, diagnostics.csv, bed_surface.csv (written by BedSurfaceRecorder from a
// cell-centred solid fraction), particle and fluid snapshots, and the in-place accumulators in
// analysis/accumulated/ fed with the same grains (with a checkpoint round trip halfway).
//   bed: eta(x, t) = 3 mm + A sin(2 pi 2 (x - U_d (t - t0)) / L_x + phi): two waves of
//        L_d = 32 d_p in L_x = 64 d_p, H_d = 2 A = 2 d_p, U_d = 0.017 U_b, a crest on a cell
//        centre at t0; the solid fraction ramps linearly from 0.55 to 0 over 4 d_p around
//        eta (so the 0.1 level always lies between two centres on the ramp);
//   grains: a cubic lattice jittered in y by up to 0.3 d_p below eta (at rest; centre binning
//        on bins of d_p / 2 then gives a smooth solid fraction), and 40 saltating grains one d_p
//        above it, hopping 5.5 mm per snapshot at 0.11 m/s for k = 1..6 snapshots between rests of
//        two snapshots (jumps of k x 5.5 mm), rising at 0.02 m/s then settling;
//   diagnostics: dp/dx for u*' = 0.032 m/s up to t = 0.1 s (the frozen bed), for u* = 0.037
//        m/s after.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "analysis/bed_surface.hpp"
#include "analysis/bedform_analysis.hpp"
#include "analysis/jumps.hpp"
#include "analysis/moving_frame.hpp"
#include "field/field.hpp"
#include "grid/grid.hpp"
#include "io/checkpoint.hpp"
#include "io/field_snapshot.hpp"
#include "io/particle_snapshot.hpp"
#include "io/time_series.hpp"

namespace sandflow::analysis::test {

struct SyntheticRun {
  static constexpr real d = 0.5e-3, U_b = 0.39, Lx = 64 * d, top = 20 * d, Lz = 8 * d;
  static constexpr int nx = 32, ny = 40, nz = 2;
  static constexpr real A = d, U_d = 0.017 * U_b, base = 3e-3;
  static constexpr real u_skin = 0.032, u_total = 0.037;
  static constexpr double t0 = 0.2, t_end = 1.0, bed_dt = 0.02, snap_dt = 0.05;
  static constexpr real hop = 5.5e-3;  // per snapshot, 0.11 m/s
  // Known answers.
  real h_b = 0;                   // top - initial bed surface
  std::vector<long> jump_counts;  // histogram of bin 10 d_p, 60 bins
  long jumps = 0;

  /// The water: a 1/7-power profile above the bed, following its slope, zero in it.
  static Vec3 water(real x, real y, double t) {
    const real e = eta(x, t), h = (y - e) / (top - e);
    if (h <= 0) return {};
    const real slope =
        2 * pi * 2 / Lx * A * std::cos(2 * pi * 2 * (x - U_d * (t - t0)) / Lx + phase());
    const real u = 1.2 * U_b * std::pow(h, 1.0 / 7.0);
    return {u, u * slope * (1 - h), 0};
  }
  static real phase() { return 0.5 * pi - 2 * pi * 2 * (0.5 * Lx / nx) / Lx; }
  static real eta(real x, double t) {
    // phase(): a crest on the centre of cell 0 at t0.
    return base + A * std::sin(2 * pi * 2 * (x - U_d * (t - t0)) / Lx + phase());
  }
};

/// Writes the run into `dir` (created); `snapshots` false leaves the snapshots out.
inline SyntheticRun write_synthetic_run(const std::filesystem::path& dir, bool snapshots = true) {
  using R = SyntheticRun;
  namespace fs = std::filesystem;
  SyntheticRun run;
  fs::create_directories(dir / "snapshots");
  fs::create_directories(dir / "analysis" / accumulated_folder);
  std::ofstream(dir / "config.toml") << "[material]\ndensity = 2500.0\n[fluid]\nnu = 1.0e-6\n"
                                        "rho = 1000.0\nu_bulk = 0.39\n[bed.mobile]\n"
                                        "diameter = 0.0005\n[domain]\nlo = [0.0, 0.0, 0.0]\n"
                                        "hi = [0.032, 0.01, 0.004]\n";
  // Bed surface from a solid fraction on the fluid grid.
  const grid::Grid g(R::nx, R::ny, R::nz, R::Lx, R::top, R::Lz, grid::Stretch::uniform, 0);
  BedSurfaceRecorder rec(g);
  rec.create(dir);
  field::Field eps(R::nx, R::ny, R::nz, field::Loc::cell);
  const int rows = static_cast<int>(std::lround((R::t_end - R::t0) / R::bed_dt));
  for (int n = 0; n <= rows; ++n) {
    const double t = R::t0 + n * R::bed_dt;
    for (int k = 0; k < R::nz; ++k)
      for (int j = 0; j < R::ny; ++j)
        for (int i = 0; i < R::nx; ++i) {
          const real s = 0.5 - (g.yc(j) - R::eta(g.xc(i), t)) / (4 * R::d);
          eps(i, j, k) = 0.55 * std::clamp<real>(s, 0, 1);
        }
    rec.record(t, eps);
    if (n == 0) {
      real mean = 0;
      for (real e : bed_surface(eps, g)) mean += e / R::nx;
      run.h_b = R::top - mean;
    }
  }
  // Diagnostics from t = 0: the frozen bed to 0.1 s, then the developed bedforms.
  {
    io::TimeSeries ts;
    ts.create(dir / "diagnostics.csv");
    for (int n = 0; n <= 100; ++n) {
      const double t = 0.01 * n;
      const real u = t <= 0.1 + 1e-12 ? R::u_skin : R::u_total;
      ts.append(t, {{"u_bulk", R::U_b}, {"dpdx", -1000.0 * u * u / run.h_b}});
    }
  }
  // Grains, and the in-place accumulators fed the same ones.
  FrameBins bins;
  bins.length = R::Lx;
  bins.width = R::Lz;
  bins.nx = R::nx;
  for (real y = 0; y < R::top + 1e-9 * R::d; y += 0.5 * R::d) bins.y_edges.push_back(y);
  bins.velocity = R::U_d;
  bins.t0 = R::t0;
  auto frame = std::make_unique<MovingFrameAverage>(bins);
  const JumpParams jp{R::U_d, R::Lx, 10 * R::d, 60};
  auto jumps = std::make_unique<JumpStatistics>(jp);
  const int snaps = static_cast<int>(std::lround((R::t_end - R::t0) / R::snap_dt));
  // Saltating grains: a schedule of rests (2 snapshots) and hops of k snapshots.
  const int salt = 40;
  std::mt19937_64 rng(17);
  std::vector<std::vector<real>> sx(salt), su(salt), sv(salt);
  run.jump_counts.assign(60, 0);
  for (int s = 0; s < salt; ++s) {
    real x = 0.77e-3 * s;
    int n = 0;
    while (n <= snaps) {
      for (int r = 0; r < 2 && n <= snaps; ++r, ++n) {
        sx[s].push_back(x);
        su[s].push_back(0.0);
        sv[s].push_back(0.0);
      }
      const int k = 1 + static_cast<int>(rng() % 6);
      // k fast samples, each hop / snap_dt, the position advancing after each (so the jump
      // starts at x and the next resting sample finds the grain k hops further).
      for (int q = 0; q < k && n <= snaps; ++q, ++n) {
        sx[s].push_back(x);
        su[s].push_back(R::hop / R::snap_dt);
        sv[s].push_back(2 * q < k ? 0.02 : -0.02);  // rising, then settling
        x += R::hop;
      }
      // The jump ends at the next (resting) sample, if it is inside the record.
      if (n <= snaps) {
        ++run.jumps;
        ++run.jump_counts[static_cast<std::size_t>(std::floor(k * R::hop / (10 * R::d)))];
      }
    }
  }
  const fs::path ckpt = dir / "analysis" / accumulated_folder / "checkpoint.bin";
  for (int n = 0; n <= snaps; ++n) {
    const double t = R::t0 + n * R::snap_dt;
    dem::Particles p;
    std::int64_t id = 0;
    std::mt19937_64 jitter(3);  // the same loose lattice at every time
    for (int i = 0; i < 64; ++i)
      for (int k = 0; k < 8; ++k)
        for (int j = 0; j < 20; ++j, ++id) {
          const real dy = 0.6 * (static_cast<real>(jitter() % 1000) / 1000 - 0.5) * R::d;
          const real x = (i + 0.5) * R::d, y = (j + 0.5) * R::d + dy, z = (k + 0.5) * R::d;
          if (y + 0.5 * R::d < R::eta(x, t))
            p.add(id, dem::Kind::mobile, 0, 0.5 * R::d, 2500, {x, y, z});
        }
    for (int s = 0; s < salt; ++s) {
      const real x = std::fmod(sx[s][static_cast<std::size_t>(n)], R::Lx);
      p.add(100000 + s, dem::Kind::mobile, 0, 0.5 * R::d, 2500,
            {x, R::eta(x, t) + R::d, (s % 8 + 0.5) * R::d},
            {su[s][static_cast<std::size_t>(n)], sv[s][static_cast<std::size_t>(n)], 0});
    }
    // The water on the faces (in place) and at the centres (its snapshot), the centre the mean
    // of two faces in both.
    field::Field u(R::nx, R::ny, R::nz, field::Loc::face_x),
        v(R::nx, R::ny, R::nz, field::Loc::face_y);
    for (int k = -1; k <= R::nz; ++k)
      for (int j = -1; j <= R::ny; ++j)
        for (int i = -1; i <= R::nx; ++i) {
          u(i, j, k) = SyntheticRun::water(g.xf(i + 1), g.yc(j), t).x;
          v(i, j, k) = SyntheticRun::water(g.xc(i), g.yf(std::clamp(j + 1, 0, R::ny)), t).y;
        }
    if (snapshots) {
      io::write_particle_snapshot(dir / "snapshots", n, t, p);
      std::vector<real> vel(3 * static_cast<std::size_t>(g.cells()), 0.0);
      for (int k = 0; k < R::nz; ++k)
        for (int j = 0; j < R::ny; ++j)
          for (int i = 0; i < R::nx; ++i) {
            const std::size_t q = (static_cast<std::size_t>(k) * R::ny + j) * R::nx + i;
            vel[3 * q] = 0.5 * (u(i, j, k) + u(i - 1, j, k));
            vel[3 * q + 1] = 0.5 * (v(i, j, k) + v(i, j - 1, k));
          }
      io::write_field_snapshot(dir / "snapshots", "fluid", n, t, g.x_faces(), g.y_faces(),
                               g.z_faces(), R::nx, R::ny, R::nz,
                               {{"velocity", 3, vel.data(), "m/s"}});
    }
    frame->add(t, p);
    frame->add_fluid(t, u, v, g);
    jumps->add(t, p);
    if (n == snaps / 2) {  // a restart: accumulators saved and rebuilt from the checkpoint
      io::CheckpointWriter w;
      frame->save(w, "frame");
      jumps->save(w, "jumps");
      w.write(ckpt);
      frame = std::make_unique<MovingFrameAverage>(bins);
      jumps = std::make_unique<JumpStatistics>(jp);
      io::CheckpointReader r(ckpt);
      frame->load(r, "frame");
      jumps->load(r, "jumps");
    }
  }
  fs::remove(ckpt);
  frame->write(dir / "analysis" / accumulated_folder);
  jumps->write(dir / "analysis" / accumulated_folder);
  return run;
}

}  // namespace sandflow::analysis::test
