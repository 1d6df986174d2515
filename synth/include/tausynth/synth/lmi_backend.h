#pragma once
/// \file lmi_backend.h
/// One interface for every way of solving an LmiProblem (lmi_problem.h):
///
///  - BarrierBackend (barrier_backend.h): dense log-barrier Newton method; convex problems only
///    (every block affine), to their global optimum;
///  - IpoptBackend (ipopt_backend.h): the slack-factor NLP G_k + t I + S_k S_kᵀ = 0 over Cholesky
///    factors, solved by Ipopt with exact derivatives; any polynomial problem, locally;
///  - AlternationBackend (alternation_backend.h): bilinear problems (SetAlternationGroups) by
///    alternating the two convex halves, each by the barrier method.
///
/// A point x of the problem holds its modelling variables and the margin t; a backend returns
/// the point it ended at (x0 when it could not move) and a BackendSummary. A solve that ends
/// badly is a status in the summary; an invalid call (sizes, options, a problem the backend
/// cannot take) throws std::invalid_argument. No backend certifies anything: certificate.h does.

#include <memory>

#include <Eigen/Dense>

#include "tausynth/synth/lmi_problem.h"
#include "tausynth/synth/solver_types.h"

namespace tausynth::synth {

class LmiBackend {
 public:
  virtual ~LmiBackend() = default;
  /// Which backend this is.
  virtual Backend kind() const = 0;
  /// Solves `problem` (finalized) from x0 (size problem.variables().size()). *x receives the
  /// final point, with its margin entry set to the margin the backend can vouch for.
  virtual BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0,
                               Eigen::VectorXd* x) const = 0;
};

}  // namespace tausynth::synth
