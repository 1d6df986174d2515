#pragma once
/// \file simulator.h
/// Time-domain simulation of the delayed loop of Eq. (4) with the memoryless gain of Eq. (6):
///   ẋ(t) = A x(t) + B1 w(t) + B2 u(t − τ),   u(t) = K x(t),
///   y(t) = C x(t) + D u(t − τ) + E w(t),
/// with zero history (x(t) = 0 for t <= 0, so u(t − τ) = 0 for t <= τ). Open loop is K = 0.
///
/// Method. Classical RK4 on the fixed grid t_k = k dt. The delayed input u(s − τ) at a stage
/// time s is the cubic Hermite interpolant of the stored u_j = K x_j and u̇_j = K ẋ_j (the same
/// as interpolating x and applying K, because the interpolant is linear; storing m numbers per
/// node instead of n is cheaper). Cubic Hermite is O(dt⁴), consistent with RK4.
///  - τ need not be a whole number of steps.
///  - When τ < dt the delayed point lies inside the current step: the step is iterated to a fixed
///    point, the current step's own Hermite polynomial supplying u(s − τ).
///  - Zero history makes ẋ jump at t = 0; the jump propagates as a kink in ẍ at t = τ and in x⃛
///    at t = 2τ (and so on, smoothing by one order per τ). A step that straddles such a point
///    loses RK4's order, so the first `breakpoint_count` points jτ are stepped onto exactly
///    (sub-steps) and kept as history nodes. Samples of w between grid points, needed only
///    there, are cubic (4-point Lagrange) interpolants.
/// After the last breakpoint a tight loop with fixed-size Eigen types (n <= 8) and no allocation
/// takes over.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/sim/delayed_plant.h"
#include "tausynth/sim/disturbance.h"
#include "tausynth/sim/metrics.h"

namespace tausynth::sim {

/// Options of Simulate.
struct SimulatorOptions {
  /// Fixed step, s. The default 1 ms changes the RMS values of Tables 1–3 by less than 0.01%
  /// when halved (paper_tables_test); it resolves the quarter car's 60 rad/s tyre mode and the
  /// 251 rad/s top harmonic of Eq. (32) with RK4 comfortably. Must be finite and > 0.
  double dt_s = 1e-3;
  /// Length of the run, s. The run takes ceil(duration/dt) steps (to within 1e−9 steps); the
  /// time actually reached is reported as t_end_s. Must be finite and >= 0.
  double duration_s = 10.0;
  /// Store y at every output_stride-th step (columns of SimulationResult::y).
  bool store_outputs = true;
  /// Also store x at the same steps (SimulationResult::x).
  bool store_states = false;
  /// Store every k-th step (k >= 1); metrics always use every step.
  int output_stride = 1;
  /// Metrics average over [metrics_start_s, end]; 0 gives Eqs. (33)–(35). Must be >= 0.
  double metrics_start_s = 0.0;
  /// How many of the derivative breakpoints τ, 2τ, … are stepped onto exactly. 3 keeps fourth
  /// order (the jump at 3τ is in x⁗). Must be >= 0; 0 turns the treatment off.
  int breakpoint_count = 3;
  /// Fixed-point passes per step when τ < dt (the delayed point lies in the current step). A
  /// whole step's fixed point is solved directly (its map is affine) and confirmed by one more
  /// pass; further passes run only if that confirmation fails. Must be >= 1.
  int max_delay_iterations = 30;
  /// Relative change of the step's end value at which that iteration stops. Must be > 0.
  double delay_iteration_tol = 1e-14;
  /// The state is declared diverged when a component exceeds this in magnitude or is not finite.
  /// Must be > 0 (infinity allowed: only non-finite values count).
  double divergence_bound = 1e150;

  /// Every field in range; names the first bad field.
  bool IsValid(std::string* why) const;
};

/// How a simulation ended.
enum class SimulationTermination {
  kNotRun,     ///< not started
  kCompleted,  ///< reached the end
  kDiverged,   ///< the state became non-finite or exceeded divergence_bound; results up to then
};
std::string ToString(SimulationTermination t);
/// Throws std::invalid_argument for an unknown name.
SimulationTermination SimulationTerminationFromString(const std::string& s);

/// What Simulate returns.
struct SimulationResult {
  SimulationTermination termination = SimulationTermination::kNotRun;
  std::string message;
  long steps = 0;             ///< grid steps taken
  long substeps = 0;          ///< extra sub-steps at derivative breakpoints
  long delay_iterations = 0;  ///< fixed-point passes for τ < dt (0 when τ >= dt)
  double t_end_s = 0.0;       ///< time reached
  double wall_s = 0.0;        ///< wall-clock time of the run
  Eigen::VectorXd t_s;        ///< times of the stored columns
  Eigen::MatrixXd y;          ///< q x K stored outputs (empty unless store_outputs)
  Eigen::MatrixXd x;          ///< n x K stored states (empty unless store_states)
  /// Metrics of every output over [metrics_start_s, t_end_s], every step. Names from outputs.
  OutputMetrics metrics;

  bool IsUsable() const { return termination == SimulationTermination::kCompleted; }
  std::string BriefReport() const;
};

/// Runs the simulation. Throws std::invalid_argument (naming the argument or field) if the plant
/// or outputs are invalid, K is not m x n or not finite, τ < 0 or not finite, w has the wrong
/// size p, the options are invalid, or sampled w does not fit the step (spacing, coverage).
/// Divergence is a status, not an exception.
SimulationResult Simulate(const DelayedPlant& plant, const PlantOutputs& outputs,
                          const Eigen::MatrixXd& K, double tau_s, const Disturbance& w,
                          const SimulatorOptions& options);

}  // namespace tausynth::sim
