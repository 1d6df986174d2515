#pragma once
/// \file harmonic_road.h
/// The random road of Eq. (32) as a sum of N_f harmonics (spectral representation):
///   z_r(t) = Σ_{n=1}^{N_f} s_n sin(n ω0 t + φ_n),
///   s_n = sqrt(2 S_g(n ΔΩ) ΔΩ),  ΔΩ = 2π / l (rad/m),  ω0 = ΔΩ v0 (rad/s),
/// with S_g of Eq. (31) and phases φ_n uniform in [0, 2π). The plant is driven by the road
/// velocity w(t) = ż_r(t) = Σ s_n n ω0 cos(n ω0 t + φ_n) (../shared/paper/NOTES.md item 7).
///
/// The road is periodic in time with period l / v0 (5 s for the paper's l = 100 m, v0 = 20 m/s;
/// ../shared/paper/NOTES.md item 6). The fast sampler uses that: when the sample spacing divides the period, one
/// period is computed exactly by an inverse real FFT of the harmonic coefficients and tiled.

#include <cstdint>
#include <iosfwd>
#include <string>

#include <Eigen/Dense>

#include "tausynth/roads/two_slope_psd.h"

namespace tausynth::roads {

/// Parameters of Eq. (32). Defaults are the paper's (Section 5.2): v0 = 20 m/s, l = 100 m,
/// N_f = 200, and the PSD of Eq. (31) with S_g(Ω0) = 256e−6 m³, n1 = 2, n2 = 1.5.
struct HarmonicRoadParams {
  TwoSlopePsd psd;            ///< S_g(Ω) of Eq. (31), Ω in rad/m, S_g in m³
  double v0_m_per_s = 20.0;   ///< forward speed
  double length_m = 100.0;    ///< l, length of the road segment; sets ΔΩ = 2π/l
  int harmonics = 200;        ///< N_f, number of harmonics (n = 1..N_f)

  /// Period of the road in time, l / v0, in s.
  double period_s() const { return length_m / v0_m_per_s; }
  /// ω0 = (2π / l) v0, rad/s: the fundamental temporal frequency.
  double base_omega_rad_s() const;
  /// psd valid, v0 and l finite and > 0, harmonics >= 1.
  bool IsValid(std::string* why) const;
};

/// The quantity a sampler returns.
enum class RoadQuantity {
  kElevation,  ///< z_r(t), m
  kVelocity,   ///< w(t) = ż_r(t), m/s
};

/// How the sampler evaluates the sum.
enum class SamplerMethod {
  kAuto,    ///< kFft when the spacing divides the period (relative tolerance 1e−9), else kPhasor
  kFft,     ///< inverse real FFT of one period, tiled; throws if the spacing does not divide the period
  kPhasor,  ///< rotate e^{j n ω0 t} by e^{j n ω0 h} per sample, re-anchored exactly every 256 samples
  kDirect,  ///< N_f cosines per sample (slow; the reference the others are tested against)
};
std::string ToString(SamplerMethod m);
/// Throws std::invalid_argument for an unknown name ("auto", "fft", "phasor", "direct").
SamplerMethod SamplerMethodFromString(const std::string& s);

/// s_n, n = 1..N_f, in m (Eq. 32). Independent of the phases. Throws on invalid params.
Eigen::VectorXd HarmonicAmplitudes(const HarmonicRoadParams& params);
/// n ω0, n = 1..N_f, in rad/s.
Eigen::VectorXd HarmonicFrequencies(const HarmonicRoadParams& params);
/// `count` phases uniform in [0, 2π), drawn from std::mt19937_64 seeded with `seed`
/// (φ = 2π · (53 high bits of one draw) · 2⁻⁵³, so the sequence is the same on every platform).
Eigen::VectorXd DrawPhases(int count, std::uint64_t seed);

/// One realisation of Eq. (32).
class HarmonicRoad {
 public:
  /// Phases drawn by DrawPhases(params.harmonics, seed). Throws std::invalid_argument on invalid
  /// params.
  HarmonicRoad(const HarmonicRoadParams& params, std::uint64_t seed);
  /// Given phases (rad), one per harmonic. Throws std::invalid_argument if the size differs from
  /// params.harmonics or a phase is not finite.
  HarmonicRoad(const HarmonicRoadParams& params, Eigen::VectorXd phases_rad);

  const HarmonicRoadParams& params() const { return params_; }
  /// s_n, m (n = 1..N_f in entries 0..N_f−1).
  const Eigen::VectorXd& amplitudes_m() const { return amplitudes_m_; }
  /// n ω0, rad/s.
  const Eigen::VectorXd& omegas_rad_s() const { return omegas_rad_s_; }
  /// φ_n, rad.
  const Eigen::VectorXd& phases_rad() const { return phases_rad_; }
  double period_s() const { return params_.period_s(); }

  /// z_r(t) by the direct sum, m. Defined for every t (the series is not switched on at t = 0).
  double zr_m(double t_s) const;
  /// w(t) = ż_r(t) by the direct sum, m/s.
  double w_m_per_s(double t_s) const;

  /// If the period is a whole number M of steps h (|period/h − M| <= 1e−9 · period/h), returns
  /// true and sets *M.
  bool PeriodInSteps(double h_s, long* M) const;
  /// One period sampled at M points, spacing period/M, starting at t = 0, by an inverse real FFT
  /// (exact up to rounding; harmonics above M/2 are folded, as sampling would alias them).
  /// Precondition M >= 1.
  Eigen::VectorXd SamplePeriod(RoadQuantity q, long M) const;
  /// out[k] = q(t0 + k h), k = 0..out.size()−1. Precondition h > 0. Throws std::invalid_argument
  /// for kFft when h does not divide the period.
  void Sample(RoadQuantity q, double t0_s, double h_s, Eigen::Ref<Eigen::VectorXd> out,
              SamplerMethod method = SamplerMethod::kAuto) const;
  /// Convenience: a new vector of `count` samples.
  Eigen::VectorXd Sample(RoadQuantity q, double t0_s, double h_s, long count,
                         SamplerMethod method = SamplerMethod::kAuto) const;

  /// Writes "t_s,zr_m,w_m_per_s" and one row per t = k dt, k = 0..round(duration/dt).
  /// Preconditions: dt > 0, duration >= 0.
  void WriteCsv(std::ostream& os, double duration_s, double dt_s) const;
  /// The same into a file, atomically (temp file + rename). Throws std::runtime_error on I/O
  /// failure.
  void WriteCsv(const std::string& path, double duration_s, double dt_s) const;

 private:
  void Init();
  // Amplitude and phase offset of harmonic n of q, as Σ a_n cos(n ω0 t + ψ_n).
  void Coefficients(RoadQuantity q, Eigen::VectorXd* a, Eigen::VectorXd* psi) const;

  HarmonicRoadParams params_;
  Eigen::VectorXd amplitudes_m_;
  Eigen::VectorXd omegas_rad_s_;
  Eigen::VectorXd phases_rad_;
};

}  // namespace tausynth::roads
