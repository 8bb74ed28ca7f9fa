#include "analysis/moving_frame.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/csv_table.hpp"
#include "core/error.hpp"

namespace sandflow::analysis {

real FrameBins::frame_x(real x, double t) const {
  real X = std::fmod(x - velocity * (t - t0), length);
  if (X < 0) X += length;
  return X >= length ? 0 : X;
}

std::vector<real> FrameFields::y_centres() const {
  std::vector<real> y;
  for (int j = 0; j < bins.ny(); ++j) y.push_back(0.5 * (bins.y_edges[j] + bins.y_edges[j + 1]));
  return y;
}

std::vector<real> FrameFields::x_centres() const {
  std::vector<real> x;
  for (int i = 0; i < bins.nx; ++i) x.push_back((i + 0.5) * bins.dx());
  return x;
}

MovingFrameAverage::MovingFrameAverage(FrameBins bins) : bins_(std::move(bins)) {
  if (bins_.nx < 1 || bins_.ny() < 1 || !(bins_.length > 0) || !(bins_.width > 0))
    throw InputError("moving-frame average: needs nx >= 1, two or more y edges, L_x, L_z > 0");
  for (int j = 0; j < bins_.ny(); ++j)
    if (!(bins_.y_edges[j + 1] > bins_.y_edges[j]))
      throw InputError("moving-frame average: y edges must ascend");
  const auto n = static_cast<std::size_t>(bins_.nx * bins_.ny());
  for (auto* v : {&vol_, &mx_, &my_, &up_, &down_, &uf_, &vf_, &nf_}) v->assign(n, 0.0);
}

namespace {
/// The y bin holding y, or -1 outside the edges.
int y_bin(const std::vector<real>& edges, real y) {
  if (y < edges.front() || y >= edges.back()) return -1;
  return static_cast<int>(std::upper_bound(edges.begin(), edges.end(), y) - edges.begin()) - 1;
}
}  // namespace

void MovingFrameAverage::add(double time, const dem::Particles& p) {
  const int ny = bins_.ny();
  const real dxi = 1 / bins_.dx();
  for (std::size_t g = 0; g < p.size(); ++g) {
    const int j = y_bin(bins_.y_edges, p.y[g]);
    if (j < 0) continue;
    const int i = std::min(bins_.nx - 1, static_cast<int>(bins_.frame_x(p.x[g], time) * dxi));
    const auto b = static_cast<std::size_t>(i * ny + j);
    const real r = p.radius[g];
    const real vol = 4.0 / 3.0 * pi * r * r * r;
    vol_[b] += vol;
    mx_[b] += vol * p.vx[g];
    my_[b] += vol * p.vy[g];
    (p.vy[g] > 0 ? up_[b] : down_[b]) += vol * p.vy[g];
  }
  ++samples_;
}

void MovingFrameAverage::add_fluid(double time, const field::Field& u, const field::Field& v,
                                   const grid::Grid& g) {
  std::vector<real> xc, yc, vel(3 * static_cast<std::size_t>(g.cells()));
  for (int i = 0; i < g.nx; ++i) xc.push_back(g.xc(i));
  for (int j = 0; j < g.ny; ++j) yc.push_back(g.yc(j));
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t q = (static_cast<std::size_t>(k) * g.ny + j) * g.nx + i;
        // Face value (i, j, k) sits on the upper face of cell i (j): centre = mean of two faces.
        vel[3 * q] = 0.5 * (u(i, j, k) + u(i - 1, j, k));
        vel[3 * q + 1] = 0.5 * (v(i, j, k) + v(i, j - 1, k));
      }
  add_fluid_centres(time, xc, yc, g.nz, vel);
}

void MovingFrameAverage::add_fluid_centres(double time, const std::vector<real>& xc,
                                           const std::vector<real>& yc, int nz,
                                           const std::vector<real>& vel) {
  const int ny = bins_.ny();
  const real dxi = 1 / bins_.dx();
  const auto nxc = xc.size(), nyc = yc.size();
  std::vector<int> xbin(nxc);
  for (std::size_t i = 0; i < nxc; ++i)
    xbin[i] = std::min(bins_.nx - 1, static_cast<int>(bins_.frame_x(xc[i], time) * dxi));
  for (int k = 0; k < nz; ++k)
    for (std::size_t jc = 0; jc < nyc; ++jc) {
      const int j = y_bin(bins_.y_edges, yc[jc]);
      if (j < 0) continue;
      for (std::size_t ic = 0; ic < nxc; ++ic) {
        const std::size_t q = (static_cast<std::size_t>(k) * nyc + jc) * nxc + ic;
        const auto b = static_cast<std::size_t>(xbin[ic] * ny + j);
        uf_[b] += vel[3 * q];
        vf_[b] += vel[3 * q + 1];
        nf_[b] += 1;
      }
    }
  ++fluid_samples_;
}

void MovingFrameAverage::save(ArchiveWriter& w, const std::string& prefix) const {
  w.put(prefix + ".y_edges", bins_.y_edges);
  w.put(prefix + ".frame",
        std::vector<real>{bins_.length, bins_.width, bins_.velocity, static_cast<real>(bins_.t0),
                          static_cast<real>(bins_.nx)});
  w.put(prefix + ".samples", std::vector<long>{samples_, fluid_samples_});
  w.put(prefix + ".vol", vol_);
  w.put(prefix + ".mx", mx_);
  w.put(prefix + ".my", my_);
  w.put(prefix + ".up", up_);
  w.put(prefix + ".down", down_);
  w.put(prefix + ".uf", uf_);
  w.put(prefix + ".vf", vf_);
  w.put(prefix + ".nf", nf_);
}

void MovingFrameAverage::load(const ArchiveReader& r, const std::string& prefix) {
  const auto edges = r.get_vector<real>(prefix + ".y_edges");
  const auto frame = r.get_vector<real>(prefix + ".frame");
  const std::vector<real> mine{bins_.length, bins_.width, bins_.velocity,
                               static_cast<real>(bins_.t0), static_cast<real>(bins_.nx)};
  if (edges != bins_.y_edges || frame != mine)
    throw InputError(
        fmt::format("{}: the moving-frame bins saved under \"{}\" differ from the "
                    "configured ones",
                    r.source(), prefix));
  const auto s = r.get_vector<long>(prefix + ".samples");
  if (s.size() != 2)
    throw InputError(fmt::format("{}: bad \"{}.samples\"", r.source(), prefix));
  samples_ = s[0];
  fluid_samples_ = s[1];
  const std::pair<const char*, std::vector<real>*> arrays[] = {
      {".vol", &vol_},   {".mx", &mx_}, {".my", &my_}, {".up", &up_},
      {".down", &down_}, {".uf", &uf_}, {".vf", &vf_}, {".nf", &nf_}};
  for (const auto& [name, v] : arrays) {
    auto a = r.get_vector<real>(prefix + name);
    if (a.size() != v->size())
      throw InputError(fmt::format("{}: \"{}{}\" has {} values, expected {}", r.source(),
                                   prefix, name, a.size(), v->size()));
    *v = std::move(a);
  }
}

FrameFields MovingFrameAverage::fields() const {
  FrameFields f;
  f.bins = bins_;
  f.samples = samples_;
  f.fluid_samples = fluid_samples_;
  const int ny = bins_.ny();
  const std::size_t n = vol_.size();
  for (auto* v : {&f.eps, &f.u_p, &f.v_p, &f.flux_x, &f.flux_up, &f.flux_down, &f.u_f, &f.v_f})
    v->assign(n, 0.0);
  const real ns = static_cast<real>(std::max<long>(samples_, 1));
  for (int i = 0; i < bins_.nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const auto b = static_cast<std::size_t>(i * ny + j);
      const real vb = bins_.dx() * (bins_.y_edges[j + 1] - bins_.y_edges[j]) * bins_.width;
      f.eps[b] = vol_[b] / (ns * vb);
      f.flux_x[b] = mx_[b] / (ns * vb);
      f.flux_up[b] = up_[b] / (ns * vb);
      f.flux_down[b] = down_[b] / (ns * vb);
      if (vol_[b] > 0) {
        f.u_p[b] = mx_[b] / vol_[b];
        f.v_p[b] = my_[b] / vol_[b];
      }
      if (nf_[b] > 0) {
        f.u_f[b] = uf_[b] / nf_[b];
        f.v_f[b] = vf_[b] / nf_[b];
      }
    }
  return f;
}

void MovingFrameAverage::write(const std::filesystem::path& dir) const {
  write_frame_fields(dir, fields());
}

void write_frame_fields(const std::filesystem::path& dir, const FrameFields& f) {
  const int ny = f.bins.ny();
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < f.bins.nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const auto b = f.at(i, j);
      rows.push_back({static_cast<double>(i), static_cast<double>(j), (i + 0.5) * f.bins.dx(),
                      f.bins.y_edges[j], f.bins.y_edges[j + 1], f.eps[b], f.u_p[b], f.v_p[b],
                      f.flux_x[b], f.flux_up[b], f.flux_down[b], f.u_f[b], f.v_f[b]});
    }
  write_csv(dir / "moving_frame.csv",
            {"i", "j", "X", "y_lo", "y_hi", "eps_s", "u_p", "v_p", "flux_x", "flux_up", "flux_down",
             "u_f", "v_f"},
            rows);
  write_csv(dir / "moving_frame_meta.csv",
            {"nx", "ny", "length", "width", "velocity", "t0", "samples", "fluid_samples"},
            {{static_cast<double>(f.bins.nx), static_cast<double>(ny), f.bins.length, f.bins.width,
              f.bins.velocity, f.bins.t0, static_cast<double>(f.samples),
              static_cast<double>(f.fluid_samples)}});
}

FrameFields read_frame_fields(const std::filesystem::path& dir) {
  const auto meta = read_csv(dir / "moving_frame_meta.csv");
  if (meta.rows.size() != 1)
    throw InputError(fmt::format("{}: expected one row", meta.file.string()));
  FrameFields f;
  const auto& m = meta.rows[0];
  auto get = [&](const char* name) { return m[meta.column(name)]; };
  f.bins.nx = static_cast<int>(get("nx"));
  const int ny = static_cast<int>(get("ny"));
  f.bins.length = get("length");
  f.bins.width = get("width");
  f.bins.velocity = get("velocity");
  f.bins.t0 = get("t0");
  f.samples = static_cast<long>(get("samples"));
  f.fluid_samples = static_cast<long>(get("fluid_samples"));
  const auto t = read_csv(dir / "moving_frame.csv");
  if (f.bins.nx < 1 || ny < 1 || t.rows.size() != static_cast<std::size_t>(f.bins.nx * ny))
    throw InputError(fmt::format("{}: {} rows, the meta file says {} x {} bins", t.file.string(),
                                 t.rows.size(), f.bins.nx, ny));
  const std::size_t c[] = {t.column("eps_s"),  t.column("u_p"),     t.column("v_p"),
                           t.column("flux_x"), t.column("flux_up"), t.column("flux_down"),
                           t.column("u_f"),    t.column("v_f")};
  std::vector<real>* dst[] = {&f.eps,     &f.u_p,       &f.v_p, &f.flux_x,
                              &f.flux_up, &f.flux_down, &f.u_f, &f.v_f};
  for (int q = 0; q < 8; ++q) dst[q]->resize(t.rows.size());
  const std::size_t ylo = t.column("y_lo"), yhi = t.column("y_hi");
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (int q = 0; q < 8; ++q) (*dst[q])[r] = t.rows[r][c[q]];
  for (int j = 0; j < ny; ++j) f.bins.y_edges.push_back(t.rows[static_cast<std::size_t>(j)][ylo]);
  f.bins.y_edges.push_back(t.rows[static_cast<std::size_t>(ny - 1)][yhi]);
  return f;
}

}  // namespace sandflow::analysis
