#pragma once
/// \file barrier_backend.h
/// A dense primal log-barrier (path-following Newton) method for the convex case of an
/// LmiProblem: every inequality G_k(x) and every scalar constraint affine in the variables that
/// are free (e.g. (27), (19) with K fixed and P, Z, Q free symmetric). It solves
///
///   max margin:  max t        s.t. −G_k(x) − t I ≻ 0,  lower < g(x) < upper,
///   min mode:    min f(x)     s.t. −G_k(x) − t_min I ≻ 0, … (f affine, e.g. γ²),
///
/// inside a large ball ‖y − y₀‖ < R (so that the barrier is bounded below when the feasible set
/// is not). Newton's method on s·cᵀy − Σ log det F_k(y) is affine-invariant, so it needs no
/// scaling of the blocks and has no spurious stationary points: unlike the slack-factor NLP it
/// finds the global optimum of the convex problem (to the barrier's tolerance). The returned
/// point is strictly feasible whenever the start was.
///
/// Variables may be held fixed at their start values (the `fixed` mask of SolveWith): the
/// blocks then only need to be affine in the others. That is one half-step of the alternation
/// (alternation_backend.h) on a bilinear problem.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/lmi_backend.h"
#include "tausynth/synth/lmi_problem.h"
#include "tausynth/synth/solver_types.h"

namespace tausynth::synth {

/// How the Hessian of a block's −log det F(y) is formed (both are exact; they differ in cost).
enum class BarrierHessian {
  kAutomatic,  ///< per block, the cheaper of the two by a count of multiply-adds
  kDense,      ///< ⟨Â_i, Â_j⟩ with Â_i = L⁻¹ F_i L⁻ᵀ dense: nv² m²/4
  kSparse,     ///< ⟨F_i, W F_j W⟩ with F_i by its nonzero entries: nnz · nv + m² · rank
};

/// Options of the barrier backend.
struct BarrierOptions {
  /// Cap on Newton steps over all centring phases. ≥ 1.
  int max_newton_steps = 300;
  /// Stop when the barrier's duality-gap bound (Σ m_k)/s is below this, relative to
  /// 1 + |objective| (the margin t, or γ² in min mode). > 0.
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
  /// Wall-clock limit of one solve in s, checked every Newton step (status kTimeLimit, the point
  /// so far returned); 0 = none. ≥ 0.
  double time_limit_s = 0.0;
  /// Max-margin mode: called after each centring with the current point (its margin entry
  /// set); returning true ends the solve as converged (the point is good enough for the caller,
  /// e.g. it passes a certificate with room to spare). Empty: solve to gap_tolerance.
  std::function<bool(const Eigen::VectorXd& x)> accept;
  /// Max-margin mode: end the solve (kLocallyInfeasible) as soon as the barrier's gap bound
  /// proves the largest margin negative: at a centred point the optimum is at most
  /// t + 2ν/s (ν = Σ block sizes + 1, the factor 2 for inexact centring).
  bool stop_when_infeasible = false;
  /// The Hessian's formation; kAutomatic except to compare the two.
  BarrierHessian hessian = BarrierHessian::kAutomatic;

  bool IsValid(std::string* why) const;
};

class BarrierBackend final : public LmiBackend {
 public:
  /// Throws std::invalid_argument (naming the field) for invalid options.
  explicit BarrierBackend(BarrierOptions options = {});
  Backend kind() const override { return Backend::kBarrier; }
  const BarrierOptions& options() const { return options_; }

  /// Solves the convex problem from x0, whose modelling variables must give a strictly feasible
  /// point: in max-margin mode any x0 is (t starts below −max λ_max(G_k)) provided the scalar
  /// constraints hold strictly; in min mode −G_k(x0) − t_min I ≻ 0 must hold (else the status is
  /// kLocallyInfeasible and *x = x0). Throws std::invalid_argument if a block is not affine.
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0,
                       Eigen::VectorXd* x) const override;

  /// Solve, with two extensions (either may be null):
  ///  - margin_weights (max-margin mode only): one positive vector per inequality, of its size;
  ///    the margin is measured as G_k ≺ −t diag(w_k) instead of −t I. With w_k = |diag G_k| of a
  ///    previous point this maximises the Jacobi-scaled margin that the certificate tests
  ///    (certificate.h). The returned margin is t · min_k min(w_k).
  ///  - fixed: one flag per variable of the problem; flagged variables stay at their x0 values
  ///    and the blocks need only be affine in the others.
  BackendSummary SolveWith(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                           const std::vector<Eigen::VectorXd>* margin_weights,
                           const std::vector<bool>* fixed) const;

 private:
  BarrierOptions options_;
};

}  // namespace tausynth::synth
