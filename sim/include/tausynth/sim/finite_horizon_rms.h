#pragma once
/// \file finite_horizon_rms.h
/// The exact expectation of Eqs. (33)–(35) over a FINITE horizon T from zero state (zero history),
/// for the harmonic road of Eq. (32):
///   J_y(T) = E_φ[ (1/T) ∫_0^T y(t)² dt ],
/// the expectation over independent phases φ_n uniform in [0, 2π). This is what a Monte Carlo
/// over T (monte_carlo.h) estimates; exact_rms.h gives its limit T → ∞ (the periodic steady state).
///
/// Why it is computable without drawing phases. The disturbance is w(t) = Σ_n a_n cos(ω_n t + φ_n)
/// (for Eq. 32: a_n = s_n n ω0, ω_n = n ω0, since w = ż_r). The loop is linear and starts at rest,
/// so y = Σ_n a_n (c_n(t) cos φ_n − s_n(t) sin φ_n), where c_n and s_n are the zero-state
/// responses to cos(ω_n t) and sin(ω_n t) in the disturbance channel. With independent uniform
/// phases, E[cos φ_n cos φ_m] = δ_nm / 2, E[sin φ_n sin φ_m] = δ_nm / 2 and E[cos φ_n sin φ_m] = 0,
/// so every cross term vanishes in expectation at every t and
///   J_y(T) = Σ_n (a_n² / 2) (1/T) ∫_0^T (c_n(t)² + s_n(t)²) dt.
/// c_n and s_n come from the time-domain simulator (simulator.h), two runs of T per harmonic,
/// with the disturbance sampled at every half step exactly as RunMonteCarlo samples the road, and
/// the integral is the simulator's trapezoidal metric over [0, T]. The result is therefore exactly
/// the expectation of RunMonteCarlo's estimator at the same step (up to rounding), with no
/// sampling error; the only error is the integrator's (O(dt⁴)).
///
/// Unlike the steady state this depends on T, through the start-up transient (the loop at rest
/// while the road is already moving), and the transient can lower or raise the mean square.
/// Measured for the quarter car (finite_horizon_rms_test): with Controller I at τ = 20 ms the RMS
/// over T = l/v0 = 5 s (one period of Eq. 32, the "temporal measurement period" defined under
/// Eq. 35) is 0.4–0.8 % below the steady state, and 0.02–0.05 % below at T = 100 s; the passive
/// loop's lightly damped sprung-mass mode rings instead: +1.3 to +2.9 % at 5 s, +0.16 to +0.33 % at
/// 100 s.
///
/// The value is well defined for an unstable loop too (it is finite over a finite T); the steady
/// state returned alongside for comparison is then meaningless (see exact_rms.h).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/delayed_plant.h"
#include "tausynth/sim/exact_rms.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::sim {

/// Options of FiniteHorizonRms.
struct FiniteHorizonRmsOptions {
  /// T of Eqs. (33)–(35), s. The paper defines T = l/v0 (5 s) under Eq. (35) and states 100 s in
  /// Section 5.2; the default matches MonteCarloOptions::duration_s. Must be finite and > 0.
  double horizon_s = 100.0;
  /// Step and integrator settings. duration_s is set to horizon_s, outputs and states are not
  /// stored (streaming metrics), metrics_start_s is 0. The rest must be valid.
  SimulatorOptions simulator;
  /// Worker threads (std::thread) over the harmonics; 0 = std::thread::hardware_concurrency().
  /// The harmonics are reduced in index order, so the result is bit-identical for any count.
  /// Must be >= 0.
  int threads = 0;
  /// Which disturbance channel carries w; the others are zero. Must be in [0, p).
  int disturbance_index = 0;

  /// Every field in range; names the first bad field.
  bool IsValid(std::string* why) const;
};

/// How a finite-horizon evaluation ended.
enum class FiniteHorizonTermination {
  kNotRun,     ///< not started
  kCompleted,  ///< every harmonic's two runs completed
  kDiverged,   ///< some run diverged (the loop grows past SimulatorOptions::divergence_bound);
               ///< mean_square is NaN
};
std::string ToString(FiniteHorizonTermination t);  ///< "not_run", "completed", "diverged"
/// Throws std::invalid_argument for an unknown name.
FiniteHorizonTermination FiniteHorizonTerminationFromString(const std::string& s);

/// Per-output finite-horizon expectation, and the steady state for comparison.
struct FiniteHorizonRmsResult {
  FiniteHorizonTermination termination = FiniteHorizonTermination::kNotRun;
  std::string message;
  std::vector<std::string> names;  ///< output names (from PlantOutputs)
  double horizon_s = 0.0;          ///< T actually reached by the runs (a whole number of steps)
  Eigen::VectorXd mean_square;     ///< J_y(T), (unit of y)²
  Eigen::VectorXd rms;             ///< sqrt(J_y(T)), unit of y
  /// q x N: column n is (1/2)(1/T)∫(c_n² + s_n²) dt for a UNIT amplitude a_n = 1, i.e. the mean
  /// square contributed per unit a_n². mean_square = unit_mean_square · (a_n²). Lets a caller
  /// rescale to other amplitudes at the same frequencies (another S_g(Ω0)) without simulating.
  Eigen::MatrixXd unit_mean_square;
  /// The T → ∞ limit (exact_rms.h) for the same loop and road.
  ExactRmsResult steady_state;
  int harmonics = 0;     ///< N
  int simulations = 0;   ///< runs done (2 N when completed)
  int diverged = 0;      ///< runs that diverged
  long steps = 0;        ///< grid steps of one run
  int threads_used = 0;
  double wall_s = 0.0;

  bool IsUsable() const { return termination == FiniteHorizonTermination::kCompleted; }
  /// Row of output `name`, or −1.
  int Index(const std::string& name) const;
  std::string BriefReport() const;
};

/// General form: the channel `options.disturbance_index` carries w(t) = Σ_n a_n cos(ω_n t + φ_n)
/// (a_n amplitudes of w in its unit, ω_n > 0 in rad/s, need not be harmonics of one period), the
/// other channels are zero. K = 0 gives the open loop. Throws std::invalid_argument (naming the
/// argument or field) on an invalid plant, outputs or options, K not m x n or not finite, τ < 0 or
/// not finite, sizes of a and ω differing or empty, a or ω not finite, or some ω_n <= 0.
/// Divergence is a status, not an exception.
FiniteHorizonRmsResult FiniteHorizonRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                        const Eigen::MatrixXd& K, double tau_s,
                                        const Eigen::VectorXd& w_amplitudes,
                                        const Eigen::VectorXd& omegas_rad_s,
                                        const FiniteHorizonRmsOptions& options);

/// The road of Eq. (32): a_n = s_n n ω0, ω_n = n ω0. When dt/2 divides the period l/v0 the
/// inputs are sampled over one period and wrapped (as RunMonteCarlo does). Also throws on an
/// invalid road.
FiniteHorizonRmsResult FiniteHorizonRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                        const Eigen::MatrixXd& K, double tau_s,
                                        const roads::HarmonicRoadParams& road,
                                        const FiniteHorizonRmsOptions& options);

/// Convenience: the road of Eq. (32) over horizon_s with the given simulator settings and threads
/// (0 = hardware concurrency), disturbance channel 0.
FiniteHorizonRmsResult FiniteHorizonRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                        const Eigen::MatrixXd& K, double tau_s,
                                        const roads::HarmonicRoadParams& road, double horizon_s,
                                        const SimulatorOptions& simulator = {}, int threads = 0);

}  // namespace tausynth::sim
