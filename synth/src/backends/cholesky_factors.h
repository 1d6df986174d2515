#pragma once
// The Ipopt backend's formulation of positive-definite variables (DESIGN.md, "Formulation of
// the NLP"): every variable an LmiProblem declares positive definite (LmiProblem::
// DeclarePositiveDefinite; a free symmetric P whose −P ≺ 0 is one of the inequalities) becomes
// P = C Cᵀ with C lower-triangular and diag(C) ≥ δ, a simple bound. The substituted problem has
// the same variable layout (C takes the n(n+1)/2 entries of P, row by row), the same
// inequalities with every entry of P replaced by its polynomial in C (affine terms in P become
// quadratic, P B2 K cubic), and the same objective; only its formulation differs.

#include <Eigen/Dense>

#include "modelling/lmi_problem.h"

namespace tausynth::synth {

class CholeskyFactors {
 public:
  // Throws std::invalid_argument for a problem that is not finalized, or if a substituted entry
  // would exceed kMaxMonomialDegree.
  CholeskyFactors(const LmiProblem& problem, double delta);

  // The problem in the factors (finalized).
  const LmiProblem& problem() const { return factored_; }
  // Whether the problem declares any positive-definite variable (otherwise problem() is a copy).
  bool substitutes() const { return !problem_->positive_definite().empty(); }

  // A point of the original problem in the factors: C = chol(P) (shifted as CholeskyFactor
  // does, so that diag(C) ≥ δ); every other entry as it is.
  Eigen::VectorXd ToFactors(const Eigen::VectorXd& x) const;
  // A point of the factored problem back: P = C Cᵀ.
  Eigen::VectorXd FromFactors(const Eigen::VectorXd& z) const;

 private:
  const LmiProblem* problem_;
  LmiProblem factored_;
  std::vector<MatrixVariable> original_, factor_;  // the declared variables, and theirs in factored_
};

}  // namespace tausynth::synth
