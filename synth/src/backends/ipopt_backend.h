#pragma once
/// The Ipopt backend: the NLP over Cholesky factors of DESIGN.md. Each inequality G_k(x) ≺ 0 of
/// size m becomes the m(m+1)/2 polynomial equalities
///
///   G_k(x) + t·I + S_k S_kᵀ = 0      (lower triangle),
///
/// with S_k a lower-triangular slack factor and t the problem's margin: at a solution
/// G_k = −t I − S_k S_kᵀ ≼ −t I, so t > 0 proves every G_k ≺ 0. The objective is −t (max margin)
/// or the problem's f subject to t ≥ t_min. Ipopt gets exact first and second derivatives
/// (polynomial_nlp.h). The slack factors are this backend's own variables: they are appended
/// after the problem's, completed from the start (S_k = chol(−G_k − t I)) and dropped on return.
///
/// Ipopt finishing is not a margin: the returned t is replaced by min(t, BlockMargin(x)), since
/// t bounds the blocks only where the slack equalities hold (a point at the iteration limit or
/// after a restoration failure may violate them).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "backends/ipopt_adapter.h"
#include "backends/lmi_backend.h"
#include "backends/polynomial_nlp.h"

namespace tausynth::synth {

/// The slack-factor NLP of one LmiProblem.
class SlackFactorNlp {
 public:
  SlackFactorNlp(const LmiProblem& problem, double slack_diagonal_lower);
  const PolynomialNlp& nlp() const { return nlp_; }
  /// Variables of the problem (the first ones of the NLP).
  int num_problem_variables() const { return num_problem_; }
  /// The NLP point of a problem point: the slack factors S_k = chol(−G_k − t I) (a tiny floor on
  /// the diagonal where that is not positive definite), so the equalities hold wherever it is.
  Eigen::VectorXd Extend(const Eigen::VectorXd& x) const;
  /// The problem's part of an NLP point.
  Eigen::VectorXd Restrict(const Eigen::VectorXd& z) const { return z.head(num_problem_); }

 private:
  const LmiProblem* problem_;
  int num_problem_ = 0;
  std::vector<MatrixVariable> slack_;
  VariableSet all_;
  PolynomialNlp nlp_;
};

class IpoptBackend final : public LmiBackend {
 public:
  /// Throws std::invalid_argument (naming the field) for invalid options.
  explicit IpoptBackend(IpoptBackendOptions options = {});
  Backend kind() const override { return Backend::kIpopt; }
  BackendCapabilities capabilities() const override { return {true, false, false, false}; }
  const IpoptBackendOptions& options() const { return options_; }

  /// The variables the problem declares positive definite are solved as Cholesky factors
  /// (options.cholesky_factors, cholesky_factors.h); the returned point is in the problem's own
  /// variables. request.warm trusts the start (IpoptOptions::warm_start); its stop token is
  /// checked in every Ipopt iteration.
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                       const SolveRequest& request = {}) const override;

 private:
  IpoptBackendOptions options_;
};

}  // namespace tausynth::synth
