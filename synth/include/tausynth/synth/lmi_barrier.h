#pragma once
/// \file lmi_barrier.h
/// A dense primal log-barrier (path-following Newton) method for the convex case of an
/// LmiProblem: every inequality G_k(x) and every scalar constraint affine in the modelling
/// variables (e.g. (27), (19) with K fixed and P, Z, Q free symmetric). It solves
///
///   max margin:  max t        s.t. −G_k(x) − t I ≻ 0,  lower < g(x) < upper,
///   min mode:    min f(x)     s.t. −G_k(x) − t_min I ≻ 0, … (f affine, e.g. γ²),
///
/// inside a large ball ‖y − y₀‖ < R (so that the barrier is bounded below when the feasible set
/// is not). Newton's method on s·cᵀy − Σ log det F_k(y) is affine-invariant, so it needs no
/// scaling of the blocks and has no spurious stationary points: unlike the slack-factor NLP it
/// finds the global optimum of the convex problem (to the barrier's tolerance). The returned
/// x is strictly feasible whenever the start was; its slacks S_k are set to the Cholesky factors
/// of −G_k − t I, so it is also an exactly consistent start for the NLP of the same LmiProblem.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/ipopt_adapter.h"
#include "tausynth/synth/lmi_problem.h"

namespace tausynth::synth {

/// Options of SolveLmiBarrier.
struct LmiBarrierOptions {
  /// Cap on Newton steps over all centring phases. ≥ 1.
  int max_newton_steps = 300;
  /// Stop when the barrier's duality-gap bound (Σ m_k)/s is below this (absolute, in the units
  /// of the objective: the margin t, or γ² in min mode). > 0.
  double gap_tolerance = 1e-8;
  /// Factor by which the barrier weight s grows after each centring. > 1.
  double weight_growth = 20.0;
  /// Ball radius R = ball_radius_factor · (1 + ‖y₀‖). > 1.
  double ball_radius_factor = 1e4;
  /// A centring ends when the Newton decrement λ²/2 is below this. > 0.
  double centring_tolerance = 1e-6;
  /// Max-margin mode: the margin starts at t₀ = −w − start_backoff·(1 + |w|), w the largest
  /// λ_max(G_k) at x0. A small value keeps a warm start near its margin. > 0.
  double start_backoff = 0.1;
  /// Start the barrier weight where x0 is closest to the central path (instead of the weight
  /// that balances objective and barrier): for warm starts near a previous optimum, which then
  /// skip the centrings from the analytic centre.
  bool fit_initial_weight = false;

  bool IsValid(std::string* why) const;
};

/// What one barrier solve did.
struct LmiBarrierSummary {
  NlpTermination termination = NlpTermination::kNotRun;
  std::string message;
  int newton_steps = 0;
  int centrings = 0;
  double objective = 0.0;  ///< −t (max margin) or f(x) (min mode) at the returned point
  double margin = 0.0;     ///< t at the returned point
  double wall_time_s = 0.0;

  bool IsUsable() const;
  std::string BriefReport() const;
};

/// Solves the convex problem of `lmi` (transcribed; its objective −t or an affine f) from x0,
/// whose modelling variables must give a strictly feasible point: in max-margin mode any x0 is
/// (t starts below −max λ_max(G_k)) provided the scalar constraints hold strictly; in min mode
/// −G_k(x0) − t_min I ≻ 0 must hold. On return *x is the final point (x0's modelling variables
/// if the start was infeasible), with t and the slack factors set consistently. Throws
/// std::invalid_argument if a block is not affine, for bad options or sizes.
///
/// margin_weights (may be null; max-margin mode only): one positive vector per inequality, of its
/// size; the margin is then measured as G_k ≺ −t diag(w_k) instead of −t I. With w_k = |diag
/// G_k| of a previous point this maximises the Jacobi-scaled margin that the certificate tests
/// (certificate.h), which matters when the blocks differ in size by orders of magnitude. The
/// returned x then has its NLP margin and slacks set for t · min_k min(w_k).
LmiBarrierSummary SolveLmiBarrier(const LmiProblem& lmi, const Eigen::VectorXd& x0,
                                  const LmiBarrierOptions& options, Eigen::VectorXd* x,
                                  const std::vector<Eigen::VectorXd>* margin_weights = nullptr);

}  // namespace tausynth::synth
