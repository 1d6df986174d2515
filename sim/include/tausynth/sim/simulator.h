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
///
/// Stiff loops. RK4 resolves a mode λ only while dt |λ| is well inside its stability region
/// (|dt λ| < 2.8 on the real axis). The fastest rate ρ = max |λ| over the eigenvalues of A and
/// of A + B2 K is computed first, and dt ρ is compared with kRk4ResolvedLimit:
///  - without delay (τ = 0, or K = 0) the loop ẋ = M x + B1 w is linear and time-invariant, and a
///    loop beyond the limit is stepped exactly instead: x_{k+1} = e^{M dt} x_k + Γ0 B1 w_k +
///    Γ½ B1 w_{k+½} + Γ1 B1 w_{k+1}, the Γ from one matrix exponential (Van Loan's block form),
///    exact for the linear part and for a w that is quadratic over the step (the three samples
///    RK4 uses); no step-size limit from the loop's speed;
///  - with a delay the delayed input stays explicit, so a loop beyond the limit cannot be
///    trusted at this dt: the run reports kUnresolved, unless it diverged and the exact
///    delay-margin analysis says that the loop is unstable at τ (then kDiverged is the truth).
/// The choice is reported (SimulationResult::integrator, fastest_rate_per_s).

#include <cstdint>
#include <limits>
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
  /// Wall-clock limit of the run, s: past it the run stops with kTimeLimit (checked every 4096
  /// steps). Must be >= 0; +infinity (the default) is no limit.
  double wall_limit_s = std::numeric_limits<double>::infinity();

  /// Every field in range; names the first bad field.
  bool IsValid(std::string* why) const;
};

/// RK4 is trusted while dt ρ <= this (ρ the fastest rate of A and A + B2 K, 1/s): a mode at the
/// limit is damped by RK4 within 2% of its exact factor e^{−1} per step, and it lies well
/// inside the stability region (2.8). The paper's loops at dt = 1 ms are far below it.
inline constexpr double kRk4ResolvedLimit = 1.0;

/// How a simulation ended.
enum class SimulationTermination {
  kNotRun,      ///< not started
  kCompleted,   ///< reached the end
  kDiverged,    ///< the state became non-finite or exceeded divergence_bound, and the loop is
                ///< unstable (or the step resolves it, so the growth is the loop's); results up to then
  kUnresolved,  ///< the step does not resolve the loop (dt ρ > kRk4ResolvedLimit with a delay, and
                ///< the loop is not known to be unstable at τ): the run cannot be trusted at this dt
  kTimeLimit,   ///< stopped by SimulatorOptions::wall_limit_s; results up to then
};

/// Which integrator stepped the run.
enum class SimulationIntegrator {
  kRk4,          ///< classical RK4 with the Hermite history (simulator.h, "Method")
  kExponential,  ///< exact discretisation of ẋ = M x + B1 w (no delay), w quadratic per step
};
std::string ToString(SimulationIntegrator i);
std::string ToString(SimulationTermination t);
/// Throws std::invalid_argument for an unknown name.
SimulationTermination SimulationTerminationFromString(const std::string& s);

/// What Simulate returns.
struct SimulationResult {
  SimulationTermination termination = SimulationTermination::kNotRun;
  std::string message;
  SimulationIntegrator integrator = SimulationIntegrator::kRk4;  ///< the integrator used
  /// ρ: the largest |λ| over the eigenvalues of A and A + B2 K, 1/s; dt ρ is what decides.
  double fastest_rate_per_s = 0.0;
  /// The largest step RK4 resolves, kRk4ResolvedLimit / ρ, s (+infinity when ρ = 0).
  double rk4_step_limit_s = 0.0;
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
/// Divergence and an unresolved loop are statuses, not exceptions.
SimulationResult Simulate(const DelayedPlant& plant, const PlantOutputs& outputs,
                          const Eigen::MatrixXd& K, double tau_s, const Disturbance& w,
                          const SimulatorOptions& options);

}  // namespace tausynth::sim
