#pragma once
/// \file gain_validation.h
/// What "validated" means for a gain K at a delay bound τ̄ and an H∞ level γ, decided in the
/// simulator alone, independent of how K was obtained (DESIGN.md, "Validation"):
///  - the exact delay margin of u(t) = K x(t − τ) exceeds τ̄ (and the loop is stable at τ = 0);
///  - the true H∞ norm of the delayed loop from w to the performance output z is <= γ at every τ
///    of a grid over [0, τ̄], every grid point being stable;
///  - the response to the bump of Eq. (30) at τ = τ̄ completes and decays. That run must resolve
///    the loop (simulator.h, "Stiff loops"): without delay a stiff loop is stepped exactly; with
///    a delay the step follows the fastest rate. A run that cannot resolve the loop is reported
///    as such (bump_resolved = false), which says nothing against the gain.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/sim/delayed_plant.h"
#include "tausynth/sim/hinf_norm.h"

namespace tausynth::sim {

/// Options of ValidateGain.
struct GainValidationOptions {
  /// Delays of the H∞ grid: equally spaced over [0, τ̄], both ends included (only τ = 0 when
  /// τ̄ = 0). Must be >= 2. 21, as synth's true figures (EvaluateTrueNorm), so that a design
  /// reports one max norm: both are HinfNormOverDelays over the same grid.
  int grid_points = 21;
  /// Length of the bump-response run at τ = τ̄, s; the bump of Eq. (30) lasts 0.16 s at the
  /// paper's speed, so the default leaves the loop several seconds to settle. Must be finite
  /// and > 0.
  double bump_duration_s = 5.0;
  /// Relative slack on norm <= γ: the accuracy of the frequency grid and its refinement, so that a
  /// design certified at exactly γ is not rejected by rounding. Must be finite and >= 0.
  double hinf_tolerance = 1e-6;
  /// Wall-clock limit of the bump run, s (SimulatorOptions::wall_limit_s): a run stopped by it
  /// decides nothing (bump_resolved = false, bump_termination "time_limit"). Must be >= 0;
  /// +infinity (the default) is no limit.
  double bump_wall_limit_s = std::numeric_limits<double>::infinity();

  /// Every field in range; names the first bad field.
  bool IsValid(std::string* why) const;
};

/// What ValidateGain returns.
struct GainValidation {
  double delay_margin_s = 0.0;          ///< exact delay margin, s; +infinity if stable for every delay
  bool margin_exceeds_tau_bar = false;  ///< stable at τ = 0 and delay_margin_s > τ̄
  double max_hinf_norm = 0.0;           ///< over the grid; +infinity if a point is unstable; 0 without z
  bool stable_on_grid = false;          ///< every grid point stable (without z: the margin test)
  bool hinf_within_gamma = false;       ///< max norm <= γ (1 + hinf_tolerance); true without z
  bool bump_bounded = false;            ///< bump response at τ = τ̄ completed and decays
  /// The bump run decided: it resolved the loop (its termination is not "unresolved") and was
  /// not stopped by bump_wall_limit_s (not "time_limit"); true without a run.
  bool bump_resolved = true;
  std::string bump_termination = "not_run";  ///< SimulationTermination of the bump run
  std::string bump_integrator;               ///< SimulationIntegrator of the bump run ("" without)
  double bump_dt_s = 0.0;                    ///< its step, s (0 without a run)
  double bump_fastest_rate_per_s = 0.0;      ///< ρ of the loop (simulator.h), 1/s
  std::vector<HinfDelayPoint> grid;     ///< the H∞ grid (empty without z)

  /// Every criterion holds.
  bool passed() const { return margin_exceeds_tau_bar && stable_on_grid && hinf_within_gamma && bump_bounded; }
  /// Every criterion that could be decided holds, and one could not (the bump run did not
  /// resolve the loop, or its time ran out): the validation is inconclusive, not failed.
  bool inconclusive() const { return !bump_resolved && margin_exceeds_tau_bar && stable_on_grid && hinf_within_gamma; }
};

/// Validates the gain K (m x n) of the loop ẋ = A x + B1 w + B2 u(t − τ), u = K x, at the delay
/// bound tau_bar_s (s, finite, >= 0) and the level gamma (>= 0; +infinity accepts any finite norm).
/// `performance` is the H∞ output z (q = 0: none, then only stability and the bump count);
/// `physical` are the outputs of the bump run. The bump drives the first disturbance (w = ż_r),
/// the others are zero; without a disturbance input (B1 = 0) the margin decides the bump test.
/// Throws std::invalid_argument (naming the argument) if the plant or outputs are invalid, K is
/// not m x n or not finite, tau_bar_s or gamma is out of range, or the options are invalid.
GainValidation ValidateGain(const DelayedPlant& dynamics, const PlantOutputs& performance,
                            const PlantOutputs& physical, const Eigen::MatrixXd& K, double tau_bar_s,
                            double gamma, const GainValidationOptions& options = GainValidationOptions());

}  // namespace tausynth::sim
