#include "tausynth/roads/welch_psd.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fftw_lock.h"
#include "tausynth/roads/enum_string.h"
#include "tausynth/roads/pi.h"

namespace tausynth::roads {
namespace {
bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

bool IsSmooth(int n) {
  for (int p : {2, 3, 5, 7})
    while (n % p == 0) n /= p;
  return n == 1;
}

int SegmentSamples(std::size_t num_samples, double dx_m, const WelchOptions& o) {
  const double profile_length = static_cast<double>(num_samples) * dx_m;  // N samples cover N·dx
  if (o.segment_length_m == 0.0) {
    const int m = static_cast<int>(std::floor(static_cast<double>(num_samples) / 5.0));
    return FftFriendlySizeAtMost(std::max(m, 8));
  }
  const double m = std::round(o.segment_length_m / dx_m);
  if (m < 8) throw std::invalid_argument("WelchOptions.segment_length_m must hold at least 8 samples");
  if (m > static_cast<double>(num_samples))
    throw std::invalid_argument("WelchOptions.segment_length_m (" + std::to_string(o.segment_length_m) +
                                " m) is longer than the profile (" + std::to_string(profile_length) + " m)");
  return static_cast<int>(m);
}
}  // namespace

std::string ToString(Detrend d) {
  switch (d) {
    case Detrend::kNone: return "none";
    case Detrend::kMean: return "mean";
    case Detrend::kLinear: return "linear";
  }
  return "?";
}
Detrend DetrendFromString(const std::string& s) {
  return EnumFromString(s, {Detrend::kNone, Detrend::kMean, Detrend::kLinear}, ToString, "Detrend");
}
std::string ToString(WelchWindow w) {
  switch (w) {
    case WelchWindow::kHann: return "hann";
    case WelchWindow::kRectangular: return "rectangular";
  }
  return "?";
}
WelchWindow WelchWindowFromString(const std::string& s) {
  return EnumFromString(s, {WelchWindow::kHann, WelchWindow::kRectangular}, ToString, "WelchWindow");
}

bool WelchOptions::IsValid(std::string* why) const {
  if (!std::isfinite(segment_length_m) || segment_length_m < 0)
    return Fail(why, "segment_length_m must be finite and >= 0 (0 = default)");
  if (!std::isfinite(overlap) || overlap < 0 || overlap > 0.95) return Fail(why, "overlap must be in [0, 0.95]");
  return true;
}

double WelchPsd::Integral_m2() const {
  double s = 0.0;
  for (double v : S_m3) s += v;
  return s * dOmega_rad_per_m;
}

int FftFriendlySizeAtMost(int max_n) {
  if (max_n < 1) throw std::invalid_argument("FftFriendlySizeAtMost: max_n must be >= 1");
  int n = max_n;
  while (!IsSmooth(n)) --n;
  return n;
}

double WelchSegmentLength_m(double profile_length_m, double dx_m, const WelchOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("WelchOptions." + why);
  if (!std::isfinite(dx_m) || dx_m <= 0) throw std::invalid_argument("WelchSegmentLength_m: dx_m must be > 0");
  const std::size_t n = static_cast<std::size_t>(std::llround(profile_length_m / dx_m)) + 1;
  return SegmentSamples(n, dx_m, o) * dx_m;
}

WelchPsd EstimateWelchPsd(const RoadProfile& profile, const WelchOptions& o) {
  std::string why;
  if (!profile.IsValid(&why)) throw std::invalid_argument("EstimateWelchPsd: profile: " + why);
  if (!o.IsValid(&why)) throw std::invalid_argument("EstimateWelchPsd: WelchOptions." + why);
  const std::size_t n = profile.size();
  if (n < 8) throw std::invalid_argument("EstimateWelchPsd: profile must hold at least 8 samples");
  const int m = SegmentSamples(n, profile.dx_m, o);
  const int step = std::max(1, static_cast<int>(std::lround(m * (1.0 - o.overlap))));
  const int k_segments = static_cast<int>((n - static_cast<std::size_t>(m)) / static_cast<std::size_t>(step)) + 1;
  // Centre the segments: the samples left over are split between both ends.
  const std::size_t used = static_cast<std::size_t>(k_segments - 1) * static_cast<std::size_t>(step) +
                           static_cast<std::size_t>(m);
  const std::size_t offset = (n - used) / 2;

  std::vector<double> w(static_cast<std::size_t>(m), 1.0);
  if (o.window == WelchWindow::kHann)
    for (int j = 0; j < m; ++j) {
      const double s = std::sin(kPi * j / m);
      w[static_cast<std::size_t>(j)] = s * s;
    }
  double u2 = 0.0, u4 = 0.0;
  for (double v : w) {
    u2 += v * v;
    u4 += v * v * v * v;
  }

  const int nc = m / 2 + 1;
  double* in = static_cast<double*>(fftw_malloc(sizeof(double) * static_cast<std::size_t>(m)));
  fftw_complex* out = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * static_cast<std::size_t>(nc)));
  if (!in || !out) {
    fftw_free(in);
    fftw_free(out);
    throw std::bad_alloc();
  }
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(internal::FftwPlannerMutex());
    plan = fftw_plan_dft_r2c_1d(m, in, out, FFTW_ESTIMATE);
  }
  std::vector<double> acc(static_cast<std::size_t>(nc), 0.0);
  // Regressor centred on the segment: the line fit separates into mean and slope.
  const double jc = 0.5 * (m - 1);
  double sjj = 0.0;
  for (int j = 0; j < m; ++j) sjj += (j - jc) * (j - jc);
  for (int s = 0; s < k_segments; ++s) {
    const double* z = profile.z_m.data() + offset + static_cast<std::size_t>(s) * static_cast<std::size_t>(step);
    double mean = 0.0, slope = 0.0;
    if (o.detrend != Detrend::kNone) {
      for (int j = 0; j < m; ++j) mean += z[j];
      mean /= m;
    }
    if (o.detrend == Detrend::kLinear) {
      for (int j = 0; j < m; ++j) slope += (j - jc) * z[j];
      slope /= sjj;
    }
    for (int j = 0; j < m; ++j)
      in[j] = w[static_cast<std::size_t>(j)] * (z[j] - mean - slope * (j - jc));
    fftw_execute(plan);
    for (int k = 0; k < nc; ++k) acc[static_cast<std::size_t>(k)] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
  }
  {
    std::lock_guard<std::mutex> lock(internal::FftwPlannerMutex());
    fftw_destroy_plan(plan);
  }
  fftw_free(in);
  fftw_free(out);

  WelchPsd r;
  r.segment_samples = m;
  r.num_segments = k_segments;
  r.segment_length_m = m * profile.dx_m;
  r.dOmega_rad_per_m = kTwoPi / r.segment_length_m;
  r.bin_correlation_sum = m * u4 / (u2 * u2);
  if (o.window != WelchWindow::kRectangular) {
    // μ₂ = Σ_f f² |W(f)|² / Σ_f |W(f)|² (f in bins) = M² Σ_j (w_{j+1} − w_j)² / (4π² Σ_j w_j²)
    // by Parseval, with periodic differences.
    double d2 = 0.0;
    for (int j = 0; j < m; ++j) {
      const double dw = w[static_cast<std::size_t>((j + 1) % m)] - w[static_cast<std::size_t>(j)];
      d2 += dw * dw;
    }
    r.window_second_moment_bins2 = static_cast<double>(m) * m * d2 / (4.0 * kPi * kPi * u2);
  }
  r.Omega_rad_per_m.resize(static_cast<std::size_t>(nc));
  r.S_m3.resize(static_cast<std::size_t>(nc));
  const double scale = profile.dx_m / (kTwoPi * u2 * k_segments);
  for (int k = 0; k < nc; ++k) {
    const bool single = (k == 0) || (m % 2 == 0 && k == m / 2);
    r.Omega_rad_per_m[static_cast<std::size_t>(k)] = k * r.dOmega_rad_per_m;
    r.S_m3[static_cast<std::size_t>(k)] = (single ? 1.0 : 2.0) * scale * acc[static_cast<std::size_t>(k)];
  }
  // Equivalent dof of the segment average for a locally white spectrum:
  // ν = 2K / (1 + 2 Σ_{l≥1} (1 − l/K) ρ_l), ρ_l = (Σ_j w_j w_{j+l·step})² / U².
  double denom = 1.0;
  for (int l = 1; l < k_segments && l * step < m; ++l) {
    double c = 0.0;
    for (int j = 0; j + l * step < m; ++j) c += w[static_cast<std::size_t>(j)] * w[static_cast<std::size_t>(j + l * step)];
    const double rho = (c / u2) * (c / u2);
    denom += 2.0 * (1.0 - static_cast<double>(l) / k_segments) * rho;
  }
  r.dof = 2.0 * k_segments / denom;
  return r;
}

}  // namespace tausynth::roads
