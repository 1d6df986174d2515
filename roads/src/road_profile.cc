#include "tausynth/roads/road_profile.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fftw_lock.h"
#include "tausynth/roads/pi.h"

namespace tausynth::roads {
namespace internal {
std::mutex& FftwPlannerMutex() {
  static std::mutex m;
  return m;
}
}  // namespace internal

namespace {

// SplitMix64: a small, fully specified generator, so that a seed gives the same road everywhere.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box–Muller; the second value is discarded for simplicity).
  double Normal() {
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  }

 private:
  std::uint64_t state_;
};

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

// Median of a[0 … n−1], reordering a. n ≥ 1.
double MedianInPlace(double* a, std::size_t n) {
  const std::size_t mid = n / 2;
  std::nth_element(a, a + mid, a + n);
  double m = a[mid];
  if (n % 2 == 0) m = 0.5 * (m + *std::max_element(a, a + mid));
  return m;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}
}  // namespace

double RoadProfile::Variance_m2() const {
  if (z_m.empty()) return 0.0;
  double mean = 0.0;
  for (double z : z_m) mean += z;
  mean /= static_cast<double>(z_m.size());
  double s = 0.0;
  for (double z : z_m) s += (z - mean) * (z - mean);
  return s / static_cast<double>(z_m.size());
}

bool RoadProfile::IsValid(std::string* why) const {
  if (!std::isfinite(dx_m) || dx_m <= 0) return Fail(why, "dx_m must be finite and > 0");
  if (!std::isfinite(x0_m)) return Fail(why, "x0_m must be finite");
  if (z_m.size() < 2) return Fail(why, "z_m must hold at least 2 samples");
  for (std::size_t i = 0; i < z_m.size(); ++i)
    if (!std::isfinite(z_m[i])) return Fail(why, "z_m[" + std::to_string(i) + "] is not finite");
  return true;
}

bool ProfileGenerationOptions::IsValid(std::string* why) const {
  if (!std::isfinite(dx_m) || dx_m <= 0) return Fail(why, "dx_m must be finite and > 0");
  if (!std::isfinite(length_m) || length_m < dx_m) return Fail(why, "length_m must be finite and >= dx_m");
  if (length_m / dx_m > 1e9) return Fail(why, "length_m / dx_m must be <= 1e9 samples");
  if (!std::isfinite(Omega_min_rad_per_m) || Omega_min_rad_per_m < 0)
    return Fail(why, "Omega_min_rad_per_m must be finite and >= 0");
  if (!std::isfinite(Omega_max_rad_per_m) || Omega_max_rad_per_m < 0)
    return Fail(why, "Omega_max_rad_per_m must be finite and >= 0");
  return true;
}

RoadProfile GenerateRoadProfile(const TwoSlopePsd& psd, const ProfileGenerationOptions& o) {
  std::string why;
  if (!psd.IsValid(&why)) throw std::invalid_argument("GenerateRoadProfile: psd: " + why);
  if (!o.IsValid(&why)) throw std::invalid_argument("GenerateRoadProfile: options." + why);

  const std::size_t n = static_cast<std::size_t>(std::llround(o.length_m / o.dx_m)) + 1;
  const double dOmega = kTwoPi / (static_cast<double>(n) * o.dx_m);
  const double Omega_max = o.Omega_max_rad_per_m > 0 ? o.Omega_max_rad_per_m
                                                     : std::numeric_limits<double>::infinity();
  const std::size_t nc = n / 2 + 1;
  // Highest non-Nyquist harmonic: k < n/2.
  const std::size_t k_last = (n % 2 == 0) ? n / 2 - 1 : n / 2;

  double* out = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  fftw_complex* in = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * nc));
  if (!out || !in) {
    fftw_free(out);
    fftw_free(in);
    throw std::bad_alloc();
  }
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(internal::FftwPlannerMutex());
    plan = fftw_plan_dft_c2r_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  }
  SplitMix64 rng(o.seed);
  for (std::size_t k = 0; k < nc; ++k) in[k][0] = in[k][1] = 0.0;
  for (std::size_t k = 1; k <= k_last; ++k) {
    const double Omega = static_cast<double>(k) * dOmega;
    // Draw for every k, even when it is filtered out, so that a band limit does not reshuffle
    // the phases of the other harmonics.
    const double phase = kTwoPi * rng.Uniform();
    double re, im;
    if (o.random_amplitudes) {
      // E|Y|² = S ΔΩ / 2 gives the harmonic 2 Re(Y e^{iθ}) the variance S ΔΩ.
      const double sigma = std::sqrt(psd(Omega) * dOmega / 4.0);
      re = sigma * rng.Normal();
      im = sigma * rng.Normal();
    } else {
      // s_k = √(2 S ΔΩ) as in Eq. (32); c2r doubles the k and N−k terms, hence s_k / 2.
      const double half_amp = 0.5 * std::sqrt(2.0 * psd(Omega) * dOmega);
      re = half_amp * std::cos(phase);
      im = half_amp * std::sin(phase);
    }
    if (Omega < o.Omega_min_rad_per_m || Omega > Omega_max) re = im = 0.0;
    in[k][0] = re;
    in[k][1] = im;
  }
  fftw_execute(plan);
  RoadProfile p;
  p.x0_m = 0.0;
  p.dx_m = o.dx_m;
  p.z_m.assign(out, out + n);
  {
    std::lock_guard<std::mutex> lock(internal::FftwPlannerMutex());
    fftw_destroy_plan(plan);
  }
  fftw_free(out);
  fftw_free(in);
  return p;
}

bool DespikeOptions::IsValid(std::string* why) const {
  if (half_window < 1) return Fail(why, "half_window must be >= 1");
  if (!std::isfinite(threshold) || threshold <= 0) return Fail(why, "threshold must be finite and > 0");
  if (!std::isfinite(max_fraction) || max_fraction <= 0 || max_fraction > 1)
    return Fail(why, "max_fraction must be in (0, 1]");
  return true;
}

DespikeSummary RemoveSpikes(RoadProfile* profile, const DespikeOptions& o) {
  if (!profile) throw std::invalid_argument("RemoveSpikes: profile is null");
  std::string why;
  if (!profile->IsValid(&why)) throw std::invalid_argument("RemoveSpikes: profile: " + why);
  if (!o.IsValid(&why)) throw std::invalid_argument("RemoveSpikes: options." + why);

  std::vector<double>& z = profile->z_m;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(z.size());
  const std::ptrdiff_t h = o.half_window;
  std::vector<double> resid(z.size());
  std::vector<double> win(static_cast<std::size_t>(2 * h + 1));
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i - h);
    const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(n - 1, i + h);
    const std::size_t len = static_cast<std::size_t>(hi - lo + 1);
    std::copy(z.begin() + lo, z.begin() + hi + 1, win.begin());
    resid[static_cast<std::size_t>(i)] = z[static_cast<std::size_t>(i)] - MedianInPlace(win.data(), len);
  }
  std::vector<double> absr(resid.size());
  for (std::size_t i = 0; i < resid.size(); ++i) absr[i] = std::fabs(resid[i]);
  DespikeSummary s;
  s.robust_scale_m = 1.4826 * Median(absr);
  const double limit = o.threshold * s.robust_scale_m;
  std::vector<char> bad(z.size(), 0);
  for (std::size_t i = 0; i < z.size(); ++i) {
    // A zero scale (piecewise-constant data) flags nothing: no evidence of noise to compare with.
    if (s.robust_scale_m > 0 && absr[i] > limit) {
      bad[i] = 1;
      ++s.flagged;
    }
  }
  std::ostringstream msg;
  const double frac = static_cast<double>(s.flagged) / static_cast<double>(z.size());
  if (s.flagged == 0) {
    msg << "no spikes (robust scale " << s.robust_scale_m << " m)";
  } else if (frac > o.max_fraction || s.flagged == z.size()) {
    msg << s.flagged << " samples (" << 100.0 * frac << "%) exceed " << o.threshold
        << " robust std devs: more than max_fraction, left unchanged";
  } else {
    // Linear interpolation between the nearest good neighbours on either side.
    std::ptrdiff_t i = 0;
    while (i < n) {
      if (!bad[static_cast<std::size_t>(i)]) { ++i; continue; }
      std::ptrdiff_t j = i;
      while (j < n && bad[static_cast<std::size_t>(j)]) ++j;
      const std::ptrdiff_t a = i - 1, b = j;  // good neighbours (may be out of range)
      for (std::ptrdiff_t k = i; k < j; ++k) {
        double v;
        if (a < 0) v = z[static_cast<std::size_t>(b)];
        else if (b >= n) v = z[static_cast<std::size_t>(a)];
        else {
          const double t = static_cast<double>(k - a) / static_cast<double>(b - a);
          v = (1 - t) * z[static_cast<std::size_t>(a)] + t * z[static_cast<std::size_t>(b)];
        }
        z[static_cast<std::size_t>(k)] = v;
      }
      i = j;
    }
    s.applied = true;
    msg << "replaced " << s.flagged << " spike samples (" << 100.0 * frac << "%) by interpolation";
  }
  s.message = msg.str();
  return s;
}

}  // namespace tausynth::roads
