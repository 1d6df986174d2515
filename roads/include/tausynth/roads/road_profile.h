#pragma once
/// \file road_profile.h
/// A sampled spatial road profile (elevation over distance, uniform spacing), its synthesis from
/// the paper's PSD (Eq. 31) by the spectral representation, and removal of isolated spikes.
///
/// Reading and writing CSV files: road_profile_io.h.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tausynth/roads/two_slope_psd.h"

namespace tausynth::roads {

/// Elevation z(x) sampled at x_i = x0_m + i·dx_m, i = 0 … size()−1.
struct RoadProfile {
  double x0_m = 0.0;          ///< distance of the first sample, m
  double dx_m = 0.05;         ///< sample spacing, m (> 0)
  std::vector<double> z_m;    ///< elevations, m

  std::size_t size() const { return z_m.size(); }
  /// Distance of sample i, m.
  double distance_m(std::size_t i) const { return x0_m + static_cast<double>(i) * dx_m; }
  /// Span from the first to the last sample, (size()−1)·dx_m, m (0 for fewer than 2 samples).
  double length_m() const { return size() < 2 ? 0.0 : static_cast<double>(size() - 1) * dx_m; }
  /// Population variance of z about its mean, m² (0 for an empty profile).
  double Variance_m2() const;
  /// At least 2 samples, dx_m finite and > 0, x0_m and every z finite.
  bool IsValid(std::string* why) const;
};

/// Options of GenerateRoadProfile.
struct ProfileGenerationOptions {
  /// Span of the profile, m. The profile holds N = round(length_m/dx_m) + 1 samples. > 0.
  double length_m = 1000.0;
  /// Sample spacing, m. > 0. The highest frequency represented is the Nyquist π/dx_m rad/m.
  double dx_m = 0.05;
  /// Seed of the random phases (and amplitudes). The same seed gives the same profile on every
  /// platform (the generator and the uniform/normal draws are implemented here, not by <random>'s
  /// implementation-defined distributions).
  std::uint64_t seed = 1;
  /// false: deterministic amplitudes s_k = √(2 S_g(Ω_k) ΔΩ) with uniform random phases, the
  /// spectral representation that Eq. (32) also uses; the periodogram of the whole profile is
  /// then exactly the model at every bin. true: complex Gaussian coefficients (Rayleigh
  /// amplitudes), a stationary Gaussian process whose expected PSD is the model.
  bool random_amplitudes = false;
  /// Harmonics below this frequency (rad/m) are left out. 0 keeps every harmonic down to the
  /// fundamental 2π/(N dx). Use it to bound the variance of very long profiles when n1 ≥ 1.
  double Omega_min_rad_per_m = 0.0;
  /// Harmonics above this frequency (rad/m) are left out. 0 means up to (not including) Nyquist.
  double Omega_max_rad_per_m = 0.0;

  /// Finite positive length and spacing, length ≥ dx, non-negative frequency limits.
  bool IsValid(std::string* why) const;
};

/// A profile whose PSD is `psd` (Eq. 31), by the spectral representation evaluated with one
/// inverse real FFT of length N: z(x_i) = Σ_k s_k cos(Ω_k x_i + φ_k), Ω_k = k·2π/(N dx),
/// k = 1 … ⌈N/2⌉−1 (the mean and the Nyquist bin are zero), so that
/// Var z = Σ_k S_g(Ω_k) ΔΩ ≈ ∫ S_g dΩ over the represented band. The profile is periodic with
/// period N·dx (like Eq. 32). x0_m = 0.
/// Throws std::invalid_argument if psd or options are invalid (the message names the field).
RoadProfile GenerateRoadProfile(const TwoSlopePsd& psd, const ProfileGenerationOptions& options);

/// Options of RemoveSpikes (a Hampel filter on the elevations).
struct DespikeOptions {
  /// Half width h of the moving median: each sample is compared with the median of the 2h+1
  /// samples around it. A spike run must be shorter than h+1 samples to be caught. ≥ 1.
  int half_window = 3;
  /// A sample is a spike when |z_i − median_i| exceeds this many robust standard deviations
  /// (1.4826 · median |z − median|, over the whole profile). Genuine short-wave roughness of a
  /// Gaussian road rarely exceeds 6; the default leaves it alone. > 0.
  double threshold = 8.0;
  /// If more than this fraction of samples is flagged, the data are not "isolated spikes" and
  /// nothing is changed (the summary says so). In (0, 1].
  double max_fraction = 0.05;

  bool IsValid(std::string* why) const;
};

/// What RemoveSpikes did.
struct DespikeSummary {
  std::size_t flagged = 0;      ///< samples whose deviation from the moving median was too large
  bool applied = false;         ///< true if the flagged samples were replaced
  double robust_scale_m = 0.0;  ///< 1.4826 · median |z − moving median|, m
  std::string message;          ///< one line for logs
};

/// Replaces isolated spikes by linear interpolation between their nearest unflagged neighbours.
/// Isolated spikes in a profile become a white floor in its PSD, which no robust loss in the
/// frequency domain can reject (it is in every bin), so they must be removed in the distance
/// domain. Throws std::invalid_argument if profile is null or invalid or options are invalid.
DespikeSummary RemoveSpikes(RoadProfile* profile, const DespikeOptions& options = {});

}  // namespace tausynth::roads
