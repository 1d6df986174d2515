#pragma once
/// \file alternation_backend.h
/// Bilinear matrix inequalities by alternating convex problems. The problem declares two groups
/// of variables (LmiProblem::SetAlternationGroups) such that the blocks are affine in the rest
/// when either group is fixed: for Theorem 1 in the variables of (27), (19), {K} and {P, Z}
/// (with K fixed the conditions are the fixed-gain LMI in (P, X, Y, Z, Q); with P and Z fixed
/// they are affine in (K, X, Y, Q)). Each half-step holds one group fixed and solves the convex
/// rest to its global optimum by the barrier method (barrier_backend.h), starting from the
/// previous point, so the objective (the margin t, or f in min mode) improves monotonically and
/// every iterate is exactly feasible. This replaces the slack-factor NLP's spurious stationary
/// points (t ≈ 0 with Z → 0) by a method whose only weakness is slow progress near a local
/// optimum of the bilinear problem; the start decides which local optimum.

#include <string>

#include "tausynth/synth/barrier_backend.h"
#include "tausynth/synth/lmi_backend.h"

namespace tausynth::synth {

/// Options of the alternation backend.
struct AlternationOptions {
  /// The barrier method of each half-step. Its gap_tolerance is the floor of every step's.
  BarrierOptions barrier;
  /// Rounds (each two half-steps). ≥ 1.
  int max_rounds = 30;
  /// Max-margin mode: stop when a round improves the margin t by less than this, relative to
  /// |t| (plus 10⁻³ of |t| after the first round: t may pass through 0). Relative to t itself
  /// because near the edge of feasibility t is orders of magnitude below its size elsewhere and
  /// still improves by a large fraction each round. > 0.
  double margin_tolerance = 1e-2;
  /// Min mode: the same test on the objective f (γ² for min γ: 2·10⁻³ on γ² is 10⁻³ on γ). > 0.
  double objective_tolerance = 2e-3;
  /// Barrier gap tolerance of each half-step (the larger of this and barrier.gap_tolerance):
  /// coarser steps are cheaper and the next step starts from them. > 0.
  double step_gap_tolerance = 1e-5;
  /// Warm half-steps start at the previous margin less this fraction of (1 + |margin|), with the
  /// barrier weight fitted to that point (BarrierOptions::fit_initial_weight). > 0.
  double warm_backoff = 1e-4;
  /// Wall-clock limit of the whole alternation in s (each half-step gets what is left; status
  /// kTimeLimit with the best point so far); 0 = none. ≥ 0.
  double time_limit_s = 0.0;

  bool IsValid(std::string* why) const;
};

class AlternationBackend final : public LmiBackend {
 public:
  /// Throws std::invalid_argument (naming the field) for invalid options.
  explicit AlternationBackend(AlternationOptions options = {});
  Backend kind() const override { return Backend::kAlternation; }
  const AlternationOptions& options() const { return options_; }

  /// Alternates from x0 (group 0 fixed first). The problem must have alternation groups. The
  /// returned point is the best iterate; iterations counts the Newton steps of every half-step
  /// and convex_solves the half-steps. If the first half-step fails (an infeasible start in min
  /// mode) the status is that step's and *x = x0.
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0,
                       Eigen::VectorXd* x) const override;

 private:
  AlternationOptions options_;
};

}  // namespace tausynth::synth
