#include "analysis/bedforms.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "core/error.hpp"

namespace sandflow::analysis {

namespace {

/// Weight of mode m in a real signal's power: 2 for 0 < m < n/2 (the conjugate mode), else 1.
real mode_weight(std::size_t m, std::size_t n) { return (m == 0 || 2 * m == n) ? 1.0 : 2.0; }

}  // namespace

std::vector<cplx> fourier_modes(const std::vector<real>& a) {
  const std::size_t n = a.size();
  std::vector<cplx> out(n / 2 + 1);
  for (std::size_t m = 0; m <= n / 2; ++m) {
    cplx sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const real ph = -2 * pi * static_cast<real>((m * i) % n) / static_cast<real>(n);
      sum += a[i] * cplx(std::cos(ph), std::sin(ph));
    }
    out[m] = sum / static_cast<real>(n);
  }
  return out;
}

real periodic_lag(const std::vector<real>& a, const std::vector<real>& b, real length, real centre,
                  real half_width) {
  const std::size_t n = a.size();
  const auto A = fourier_modes(a), B = fourier_modes(b);
  std::vector<cplx> c(A.size());
  for (std::size_t m = 1; m < A.size(); ++m) c[m] = mode_weight(m, n) * std::conj(A[m]) * B[m];
  // R(s) = sum_m Re(c_m e^{i k_m s}), the cross-correlation of a(x - s) with b(x), and its
  // first two derivatives.
  auto corr = [&](real s, int order) {
    real r = 0;
    for (std::size_t m = 1; m < c.size(); ++m) {
      const real k = 2 * pi * static_cast<real>(m) / length;
      const real cs = std::cos(k * s), sn = std::sin(k * s);
      const real re = c[m].real() * cs - c[m].imag() * sn;  // Re(c e^{iks})
      const real im = c[m].real() * sn + c[m].imag() * cs;  // Im(c e^{iks})
      r += order == 0 ? re : (order == 1 ? -k * im : -k * k * re);
    }
    return r;
  };
  // Coarse search on a quarter of the sample spacing, then Newton on R'(s) = 0 inside that
  // spacing (a maximum located by its derivative is exact to round-off; by its value only to
  // the square root of it).
  const real h = 0.25 * length / static_cast<real>(n);
  const long steps = static_cast<long>(std::floor(half_width / h));
  real best = centre, best_r = corr(centre, 0);
  for (long j = -steps; j <= steps; ++j) {
    const real s = centre + static_cast<real>(j) * h;
    const real r = corr(s, 0);
    if (r > best_r) {
      best_r = r;
      best = s;
    }
  }
  real s = best;
  for (int it = 0; it < 30; ++it) {
    const real d2 = corr(s, 2);
    if (!(d2 < 0)) break;
    const real next = std::clamp(s - corr(s, 1) / d2, best - h, best + h);
    const bool done = std::abs(next - s) <= 1e-15 * length;
    s = next;
    if (done) break;
  }
  return s;
}

std::vector<real> periodic_shift(const std::vector<real>& a, real s, real length) {
  const std::size_t n = a.size();
  const auto A = fourier_modes(a);
  std::vector<real> out(n, A[0].real());
  for (std::size_t m = 1; m < A.size(); ++m) {
    // The Nyquist mode of an even n is real on the samples: shift its cosine only.
    const cplx am = 2 * m == n ? cplx(A[m].real(), 0) : A[m];
    const real w = mode_weight(m, n);
    for (std::size_t i = 0; i < n; ++i) {
      const real ph = 2 * pi * static_cast<real>(m) *
                      (static_cast<real>(i) / static_cast<real>(n) + s / length);
      out[i] += w * (am.real() * std::cos(ph) - am.imag() * std::sin(ph));
    }
  }
  return out;
}

BedformGeometry bedform_geometry(const BedSurfaceSeries& s, std::size_t first, std::size_t last) {
  if (last > s.time.size() || last < first + 2)
    throw InputError("bedform analysis: the window holds fewer than two bed-surface rows");
  const real L = s.length();
  const std::size_t n = s.x.size();
  BedformGeometry g;
  g.t0 = s.time[first];
  // The dominant mode fixes L_d and with it the lag's ambiguity: profiles with m waves look
  // alike every L_d, so each lag is searched within half a wavelength of the previous one.
  const std::size_t rows = last - first;
  g.power.assign(n / 2 + 1, 0.0);
  for (std::size_t r = first; r < last; ++r) {
    const auto A = fourier_modes(s.eta[r]);
    for (std::size_t m = 0; m < A.size(); ++m)
      g.power[m] += mode_weight(m, n) * std::norm(A[m]) / static_cast<real>(rows);
  }
  std::size_t peak = 1;
  for (std::size_t m = 2; m < g.power.size(); ++m)
    if (g.power[m] > g.power[peak]) peak = m;
  g.waves = static_cast<int>(peak);
  g.wavelength = L / static_cast<real>(peak);
  // Each row's displacement is its lag against the window's first row (not the sum of
  // successive lags, whose noise would add up as a random walk).
  real disp = 0;
  for (std::size_t r = first; r < last; ++r) {
    if (r > first) disp = periodic_lag(s.eta[first], s.eta[r], L, disp, 0.5 * g.wavelength);
    g.time.push_back(s.time[r]);
    g.displacement.push_back(disp);
  }
  // Least-squares slope of displacement against time: the stripes of the space-time diagram.
  double tm = 0, dm = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    tm += g.time[r];
    dm += g.displacement[r];
  }
  tm /= static_cast<double>(rows);
  dm /= static_cast<double>(rows);
  double stt = 0, std_ = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    stt += (g.time[r] - tm) * (g.time[r] - tm);
    std_ += (g.time[r] - tm) * (g.displacement[r] - dm);
  }
  g.migration_velocity = std_ / stt;

  g.mean_profile.assign(n, 0.0);
  for (std::size_t r = first; r < last; ++r) {
    auto p = periodic_shift(s.eta[r], g.migration_velocity * (s.time[r] - g.t0), L);
    for (std::size_t i = 0; i < n; ++i) g.mean_profile[i] += p[i] / static_cast<real>(rows);
    g.frame_profiles.push_back(std::move(p));
  }
  // Crest minus trough in each window of one wavelength (each holds a crest and a trough).
  real h = 0;
  for (std::size_t w = 0; w < peak; ++w) {
    const std::size_t i0 = w * n / peak, i1 = (w + 1) * n / peak;
    const auto [lo, hi] = std::minmax_element(g.mean_profile.begin() + static_cast<long>(i0),
                                              g.mean_profile.begin() + static_cast<long>(i1));
    h += *hi - *lo;
  }
  g.height = h / static_cast<real>(peak);
  return g;
}

}  // namespace sandflow::analysis
