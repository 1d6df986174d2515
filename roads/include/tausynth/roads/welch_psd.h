#pragma once
/// \file welch_psd.h
/// Welch estimate of the displacement PSD of a spatial road profile, one-sided, in the units and
/// convention of Eq. (31): Ω in rad/m, S_g in m³ (m² per rad/m), ∫_0^∞ S_g(Ω) dΩ = variance.
///
/// The profile is cut into segments of M samples (step M·(1 − overlap)); each segment is
/// detrended, multiplied by a window w, and transformed (FFTW). With ΔΩ = 2π/(M dx) and
/// U = Σ w², the one-sided estimate at Ω_k = k ΔΩ, k = 0 … ⌊M/2⌋, is the segment average of
///   S_k = c_k · dx · |Σ_j w_j z_j e^{−2πijk/M}|² / (2π U),   c_k = 2 (c_0 = c_{M/2} = 1),
/// so that Σ_k S_k ΔΩ equals the mean window-weighted variance of the segments (Parseval).

#include <string>
#include <vector>

#include "tausynth/roads/road_profile.h"

namespace tausynth::roads {

/// What is removed from each segment before windowing.
enum class Detrend {
  kNone,    ///< nothing
  kMean,    ///< the segment mean
  kLinear,  ///< the least-squares straight line (removes the leakage of very long waves)
};
std::string ToString(Detrend d);
/// Throws std::invalid_argument for an unknown name ("none", "mean", "linear").
Detrend DetrendFromString(const std::string& s);

/// Data window applied to each segment.
enum class WelchWindow {
  kHann,         ///< w_j = sin²(π j / M) (periodic Hann); sidelobes fall 18 dB/octave
  kRectangular,  ///< w_j = 1; for exact Parseval checks, leaks badly on steep spectra
};
std::string ToString(WelchWindow w);
/// Throws std::invalid_argument for an unknown name ("hann", "rectangular").
WelchWindow WelchWindowFromString(const std::string& s);

/// Options of EstimateWelchPsd.
struct WelchOptions {
  /// Segment length, m. 0 selects the default: the profile's length / 5, i.e. 9 segments at
  /// 50 % overlap, rounded down to an FFT-friendly number of samples (a product of 2, 3, 5, 7).
  /// Longer segments reach lower frequencies (ΔΩ = 2π/segment) but average fewer segments.
  /// Otherwise ≥ 8 samples and ≤ the profile (the call throws if it is longer).
  double segment_length_m = 0.0;
  /// Fraction of a segment shared with the next one, in [0, 0.95]. 0.5 is the usual choice
  /// for the Hann window (almost all the variance reduction that overlap can give).
  double overlap = 0.5;
  /// Detrending of each segment.
  Detrend detrend = Detrend::kLinear;
  /// Window of each segment.
  WelchWindow window = WelchWindow::kHann;

  bool IsValid(std::string* why) const;
};

/// A one-sided PSD estimate.
struct WelchPsd {
  std::vector<double> Omega_rad_per_m;  ///< Ω_k = k ΔΩ, k = 0 … ⌊M/2⌋ (includes Ω = 0), rad/m
  std::vector<double> S_m3;             ///< S_g(Ω_k), m³ (per rad/m)
  double dOmega_rad_per_m = 0.0;        ///< bin spacing ΔΩ = 2π/(M dx), rad/m
  double segment_length_m = 0.0;        ///< M dx, m
  int segment_samples = 0;              ///< M
  int num_segments = 0;                 ///< K
  /// Equivalent degrees of freedom ν of one bin (χ²_ν/ν law): 2K reduced by the correlation of
  /// overlapping windowed segments. Fits in log units use it to remove the bias
  /// E[ln Ŝ] − ln S = ψ(ν/2) − ln(ν/2) and to predict the scatter √ψ′(ν/2).
  double dof = 0.0;
  /// Σ_l corr(Ŝ_k, Ŝ_{k+l}) over all lags l for a locally white spectrum, = M Σw⁴ / (Σw²)²
  /// (1 for the rectangular window, 35/18 for Hann). Standard errors of fits to neighbouring
  /// bins are inflated by its square root.
  double bin_correlation_sum = 1.0;
  /// Second moment μ₂ of the spectral window |W|², in bins² (1/3 for Hann; 0 for the rectangular
  /// window, whose second moment diverges). On a spectrum S ∝ Ω^−n the main lobe raises bin k by
  /// the factor ≈ 1 + μ₂ n(n+1) / (2k²), which the fit can take into account.
  double window_second_moment_bins2 = 0.0;
  /// Σ_k S_k ΔΩ: the integral of the estimate, m².
  double Integral_m2() const;
};

/// Welch PSD of a profile. Throws std::invalid_argument if the profile or the options are
/// invalid or the segment is longer than the profile (the message names the field).
WelchPsd EstimateWelchPsd(const RoadProfile& profile, const WelchOptions& options = {});

/// The segment length (m) that EstimateWelchPsd uses for a profile of `profile_length_m` at
/// spacing dx_m with these options (resolves segment_length_m = 0). Same preconditions.
double WelchSegmentLength_m(double profile_length_m, double dx_m, const WelchOptions& options);

/// Largest n ≤ max_n whose prime factors are all 2, 3, 5 or 7 (FFTW is fastest on these). max_n ≥ 1.
int FftFriendlySizeAtMost(int max_n);

}  // namespace tausynth::roads
