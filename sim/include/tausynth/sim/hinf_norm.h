#pragma once
/// \file hinf_norm.h
/// The true H∞ norm from w to z of the delayed closed loop
///   ẋ = A x + B1 w + B2 K x(t − τ),   z = C x + D K x(t − τ) + E w
/// at a given τ: sup_ω σ_max(H(jω)), H from closed_loop_response.h. It is finite, and the
/// quantity that Theorem 1's γ bounds (Eq. 9 of the paper), only where the loop is asymptotically
/// stable; elsewhere the result says "unstable". The supremum is taken over a dense log grid,
/// a linear grid that resolves the e^{−jωτ} ripple, extra points around the rightmost roots,
/// ω = 0 (the DC gain) and ω → ∞ (σ_max(E)); every local maximum of the grid is refined by
/// golden-section search. At τ = 0 the Hamiltonian level-set iteration (Bruinsma and Steinbuch)
/// then settles the supremum to 1e-10 relative, whatever peak the grid missed.
///
/// Every norm that tausynth reports (analyze, design's validation and true figures, check,
/// sweep, search) comes from DelayedHinfNormAssumingStable with the default options and the
/// crossing frequencies of the delay-margin analysis as hints, and every maximum over [0, τ̄] from
/// HinfNormOverDelays; coarser options are for inner search loops only.
///
/// An independent delay-free check: at τ = 0 the norm of (A + B2K, B1, C + DK, E) by bisection
/// on γ with the Hamiltonian test (γ is a singular value of H(jω) iff jω is an eigenvalue of the
/// Hamiltonian matrix built for γ), each "below the norm" confirmed by a frequency where σ_max
/// reaches γ.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/sim/characteristic_roots.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/delayed_plant.h"

namespace tausynth::sim {

/// How an H∞-norm computation ended.
enum class HinfNormTermination {
  kNotRun,          ///< not computed yet
  kSuccess,         ///< stable, norm computed
  kUnstable,        ///< the loop is not asymptotically stable at this τ: no finite norm
  kStabilityUnknown,  ///< the stability test itself was not usable (roots not polished)
  kNotConverged,    ///< Hamiltonian bisection: iteration limit reached before the tolerance
};
std::string ToString(HinfNormTermination t);
/// Throws std::invalid_argument for an unknown name.
HinfNormTermination HinfNormTerminationFromString(const std::string& s);

/// Options of DelayedHinfNorm and HinfNormOverDelays.
struct HinfNormOptions {
  /// Log-spaced points of the base ω grid. >= 50.
  int grid_points = 1500;
  /// Points added around each mode of A, A + B2K and each rightmost root (resonance peaks are a
  /// few damping ratios wide). >= 0.
  int points_per_mode = 40;
  /// ω range of the log grid, rad/s. 0 = automatic: from 10⁻⁴ times the smallest to 10³ times the
  /// largest mode magnitude of A, A + B2K and the rightmost roots. If both are set, min < max.
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  /// With τ > 0, H(jω) ripples with period 2π/τ in ω; a linear grid of this many points per
  /// period is added up to 20 times the largest mode magnitude (capped at max_linear_points). >= 2.
  int points_per_delay_period = 12;
  /// Cap on the linear ripple grid. >= 0.
  int max_linear_points = 20000;
  /// Relative ω tolerance of the golden-section refinement of each local maximum. In (0, 1e-3].
  double refine_tolerance = 1e-10;
  /// Options of the rightmost-root computation used as the stability test at τ > 0 (DelayedHinfNorm).
  CharacteristicRootsOptions roots;
  /// Options of the delay-margin computation used as the stability test by HinfNormOverDelays
  /// (its tau_max_s is overwritten with τ̄).
  DelayMarginOptions margin;

  /// True if every field is in range; otherwise false with the field named in *why.
  bool IsValid(std::string* why) const;
};

/// Diagnostics.
struct HinfNormSummary {
  HinfNormTermination termination = HinfNormTermination::kNotRun;
  std::string message;
  int grid_points = 0;       ///< ω grid size (frequency sweep) or 0 (Hamiltonian)
  int evaluations = 0;       ///< evaluations of σ_max(H(jω)) in total
  int refined_maxima = 0;    ///< local maxima refined
  int iterations = 0;        ///< bisection iterations (Hamiltonian)
  double wall_s = 0.0;

  std::string BriefReport() const;
  std::string FullReport() const;
  bool IsUsable() const;  ///< kSuccess or kUnstable (both are definite answers)
};

/// The norm at one τ.
struct HinfNormResult {
  double tau_s = 0.0;
  bool stable = false;
  /// sup_ω σ_max(H(jω)); +infinity if not stable.
  double norm = std::numeric_limits<double>::infinity();
  /// Where the sup is attained, rad/s: 0 for the DC gain, +infinity for the high-frequency limit.
  double peak_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  double dc_gain = std::numeric_limits<double>::quiet_NaN();  ///< σ_max(H(0)) (stable loops)
  double high_frequency_gain = 0.0;                           ///< σ_max(E), the ω → ∞ limit
  /// Largest real part of the characteristic roots used for the stability decision (1/s);
  /// NaN when the decision came from the delay-margin intervals.
  double spectral_abscissa = std::numeric_limits<double>::quiet_NaN();
  /// Hamiltonian bisection only: the final bracket lower <= norm <= upper.
  double lower_bound = 0.0, upper_bound = std::numeric_limits<double>::infinity();
  HinfNormSummary summary;
};

/// σ_max(H(jω)) of the delayed loop at one frequency (ω >= 0).
double ClosedLoopGain(const DelayedPlant& plant, const PlantOutputs& out, const Eigen::MatrixXd& K, double tau_s,
                      double omega_rad_s);

/// H∞ norm of the delayed loop at tau_s, with stability decided by the rightmost characteristic
/// roots (eigenvalues of A + B2K at τ = 0). Preconditions: plant.IsValid, out.IsValid(plant),
/// K m x n finite, tau_s >= 0 finite, options.IsValid; else std::invalid_argument.
HinfNormResult DelayedHinfNorm(const DelayedPlant& plant, const PlantOutputs& out, const Eigen::MatrixXd& K,
                               double tau_s, const HinfNormOptions& options = HinfNormOptions());

/// The frequency sup alone, with no stability test: valid only if the caller knows the loop is
/// stable at tau_s. `hint_omegas_rad_s` are frequencies around which the grid is densified
/// (for example the imaginary parts of near-axis roots).
HinfNormResult DelayedHinfNormAssumingStable(const DelayedPlant& plant, const PlantOutputs& out,
                                             const Eigen::MatrixXd& K, double tau_s,
                                             const HinfNormOptions& options = HinfNormOptions(),
                                             const std::vector<double>& hint_omegas_rad_s = {});

/// One point of a τ grid (the `hinf` entries of the `analyze` JSON: tau_s, stable, norm).
struct HinfDelayPoint {
  double tau_s = 0.0;
  bool stable = false;
  double norm = std::numeric_limits<double>::infinity();  ///< +infinity when not stable
  double peak_omega_rad_s = std::numeric_limits<double>::quiet_NaN();
};

/// The norm over a τ grid.
struct HinfDelaySweep {
  std::vector<HinfDelayPoint> points;
  /// Max norm over [0, τ̄]: over the grid, the worst point refined by golden section in τ
  /// between its neighbours (to 1e-5 τ̄); +infinity if some grid point is unstable.
  double max_norm = std::numeric_limits<double>::infinity();
  double tau_at_max_s = 0.0;  ///< where max_norm is attained (between grid points after refinement)
  bool stable_on_grid = false;  ///< every grid point stable
  DelayMarginResult margin;     ///< the stability analysis used, over [0, τ̄]
  double wall_s = 0.0;
};

/// The norm at `points` equally spaced delays over [0, tau_bar_s] (points >= 2, or 1 for τ = 0
/// alone), stability from the delay-margin intervals (one analysis for the whole grid).
/// Preconditions as DelayedHinfNorm, tau_bar_s >= 0, points >= 1.
HinfDelaySweep HinfNormOverDelays(const DelayedPlant& plant, const PlantOutputs& out, const Eigen::MatrixXd& K,
                                  double tau_bar_s, int points, const HinfNormOptions& options = HinfNormOptions());

/// Options of the delay-free Hamiltonian bisection.
struct HamiltonianHinfOptions {
  /// Stop when upper − lower <= relative_tolerance · lower. In (0, 0.1).
  double relative_tolerance = 1e-9;
  /// Bisection steps allowed. >= 1.
  int max_iterations = 200;
  /// An eigenvalue λ of the Hamiltonian counts as imaginary if |Re λ| <= axis_tolerance · ‖H‖_F
  /// (of the balanced realization); γ counts as below the norm only with a witness, σ_max(H(jω))
  /// >= γ at such an ω or between two of them. In (0, 1e-2).
  double axis_tolerance = 1e-9;
  bool IsValid(std::string* why) const;
};

/// H∞ norm of the delay-free closed loop (A + B2K, B1, C + DK, E) by γ bisection with the
/// Hamiltonian imaginary-eigenvalue test; independent of the frequency sweep. Unstable A + B2K
/// gives kUnstable. Preconditions as DelayedHinfNorm.
HinfNormResult DelayFreeHinfNormHamiltonian(const DelayedPlant& plant, const PlantOutputs& out,
                                            const Eigen::MatrixXd& K,
                                            const HamiltonianHinfOptions& options = HamiltonianHinfOptions());

}  // namespace tausynth::sim
