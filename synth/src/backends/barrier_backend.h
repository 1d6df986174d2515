#pragma once
// A dense primal log-barrier (path-following Newton) method for the convex case of an
// LmiProblem: every inequality G_k(x) and every scalar constraint affine in the variables that
// are free (e.g. (27), (19) with K fixed and P, Z, Q free symmetric). It solves
//
//   max margin:  max t        s.t. −G_k(x) − t I ≻ 0,  lower < g(x) < upper,
//   min mode:    min f(x)     s.t. −G_k(x) − t_min I ≻ 0, … (f affine, e.g. γ²),
//
// inside a large ball ‖y − y₀‖ < R (so that the barrier is bounded below when the feasible set
// is not). Newton's method on s·cᵀy − Σ log det F_k(y) is affine-invariant, so it needs no
// scaling of the blocks and has no spurious stationary points: unlike the slack-factor NLP it
// finds the global optimum of the convex problem (to the barrier's tolerance). The returned
// point is strictly feasible whenever the start was.
//
// Variables may be held fixed at their start values (SolveRequest::fixed): the
// blocks then only need to be affine in the others. That is one half-step of the alternation
// (bilinear_alternation.h) on a bilinear problem.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "backends/lmi_backend.h"

namespace tausynth::synth {

class BarrierBackend final : public LmiBackend {
 public:
  // Throws std::invalid_argument (naming the field) for invalid options.
  explicit BarrierBackend(BarrierOptions options = {});
  Backend kind() const override { return Backend::kBarrier; }
  const BarrierOptions& options() const { return options_; }

  BackendCapabilities capabilities() const override { return {false, true, true, true}; }

  // Solves the convex problem from x0, whose modelling variables must give a strictly feasible
  // point: in max-margin mode any x0 is (t starts below −max λ_max(G_k)) provided the scalar
  // constraints hold strictly; in min mode −G_k(x0) − t_min I ≻ 0 must hold (else the status is
  // kLocallyInfeasible and *x = x0). Takes every extension of SolveRequest (margin weights in
  // max-margin mode only; with fixed variables the blocks need only be affine in the others).
  // Throws std::invalid_argument if a block is not affine in the free variables.
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                       const SolveRequest& request = {}) const override;

 private:
  BarrierOptions options_;
};

}  // namespace tausynth::synth
