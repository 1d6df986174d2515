#pragma once
// Bilinear matrix inequalities by alternating convex problems. The problem declares two groups
// of variables (LmiProblem::SetAlternationGroups) such that the blocks are affine in the rest
// when either group is fixed: for Theorem 1 in the variables of (27), (19), {K} and {P, Z}
// (with K fixed the conditions are the fixed-gain LMI in (P, X, Y, Z, Q); with P and Z fixed
// they are affine in (K, X, Y, Q)). Each half-step holds one group fixed and solves the convex
// rest to its global optimum by the barrier method (barrier_backend.h), starting from the
// previous point, so the objective (the margin t, or f in min mode) improves monotonically and
// every iterate is exactly feasible. This replaces the slack-factor NLP's spurious stationary
// points (t ≈ 0 with Z → 0) by a method whose only weakness is slow progress near a local
// optimum of the bilinear problem; the start decides which local optimum.

#include <string>

#include "backends/lmi_backend.h"

namespace tausynth::synth {

class BilinearAlternation final : public LmiBackend {
 public:
  // convex: the backend of the half-steps (its barrier options are the base of each step's).
  // Throws std::invalid_argument (naming the field) for invalid options.
  explicit BilinearAlternation(AlternationOptions options = {}, BackendSettings convex = {});
  Backend kind() const override { return convex_.backend; }
  BackendCapabilities capabilities() const override { return {true, false, false, false}; }
  const AlternationOptions& options() const { return options_; }

  // Alternates from x0 (group 0 fixed first). The problem must have alternation groups. The
  // returned point is the best iterate; iterations counts the Newton steps of every half-step
  // and convex_solves the half-steps. If the first half-step fails (an infeasible start in min
  // mode) the status is that step's and *x = x0.
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                       const SolveRequest& request = {}) const override;

 private:
  AlternationOptions options_;
  BackendSettings convex_;
};

}  // namespace tausynth::synth
