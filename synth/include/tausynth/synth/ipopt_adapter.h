#pragma once
/// \file ipopt_adapter.h
/// Solves a PolynomialNlp with Ipopt (exact Jacobian and exact Hessian of the Lagrangian).
/// Ipopt's own headers stay private to the library: its return code is mirrored in
/// IpoptSolverReturn, and one tested function (TerminationFromIpopt) maps it to NlpTermination.

#include <string>

#include <Eigen/Dense>

#include "tausynth/synth/polynomial_nlp.h"

namespace tausynth::synth {

/// Mirror of Ipopt::SolverReturn (IpAlgTypes.hpp), same order and values.
enum class IpoptSolverReturn {
  kSuccess,
  kMaxiterExceeded,
  kCputimeExceeded,
  kStopAtTinyStep,
  kStopAtAcceptablePoint,
  kLocalInfeasibility,
  kUserRequestedStop,
  kFeasiblePointFound,
  kDivergingIterates,
  kRestorationFailure,
  kErrorInStepComputation,
  kInvalidNumberDetected,
  kTooFewDegreesOfFreedom,
  kInvalidOption,
  kOutOfMemory,
  kInternalError,
  kUnassigned,
};
/// Ipopt's own spelling, e.g. "SUCCESS", "MAXITER_EXCEEDED".
std::string ToString(IpoptSolverReturn r);
/// Throws std::invalid_argument for an unknown name.
IpoptSolverReturn IpoptSolverReturnFromString(const std::string& s);

/// How an NLP solve ended, backend-independent.
enum class NlpTermination {
  kNotRun,             ///< not solved yet
  kConverged,          ///< optimal to the requested tolerance
  kAcceptable,         ///< stopped at Ipopt's "acceptable" tolerance
  kIterationLimit,     ///< max_iterations reached
  kTimeLimit,          ///< max_cpu_time_s reached
  kLocallyInfeasible,  ///< the constraints could not be satisfied (locally)
  kDiverging,          ///< the iterates grew without bound
  kNumericalFailure,   ///< tiny step, restoration failure, step computation or NaN/Inf
  kCallbackError,      ///< an evaluation callback threw or produced a non-finite value
  kUserStop,           ///< stopped on request
  kInvalidProblem,     ///< too few degrees of freedom, invalid option or definition
  kInternalError,      ///< out of memory, Ipopt internal error, unknown code
};
std::string ToString(NlpTermination t);
/// Throws std::invalid_argument for an unknown name.
NlpTermination NlpTerminationFromString(const std::string& s);
/// The one mapping from Ipopt's solver return to ours.
NlpTermination TerminationFromIpopt(IpoptSolverReturn r);

/// Options of SolveWithIpopt.
struct IpoptOptions {
  /// Ipopt's max_iter. ≥ 0 (0 evaluates the start and stops).
  int max_iterations = 300;
  /// Ipopt's tol (relative KKT tolerance of the scaled problem). > 0.
  double tolerance = 1e-8;
  /// Ipopt's acceptable_tol: a point this good, held for acceptable_iterations, is accepted. > 0.
  double acceptable_tolerance = 1e-6;
  /// Ipopt's acceptable_iter. ≥ 0.
  int acceptable_iterations = 10;
  /// Ipopt's constr_viol_tol (absolute, unscaled). > 0.
  double constraint_violation_tolerance = 1e-9;
  /// Ipopt's max_cpu_time in s; 0 = no limit. ≥ 0.
  double max_cpu_time_s = 0.0;
  /// Ipopt's print_level, 0 (silent) to 12.
  int print_level = 0;
  /// Ipopt's mu_strategy: "monotone" or "adaptive".
  std::string mu_strategy = "adaptive";
  /// Ipopt's linear_solver ("mumps" is what the Debian build has).
  std::string linear_solver = "mumps";
  /// A warm start: the start is trusted (small bound_push/bound_frac and mu_init), so Ipopt
  /// does not move a good previous solution far from where it was.
  bool warm_start = false;

  bool IsValid(std::string* why) const;
};

/// Backend details of one Ipopt run.
struct IpoptDetails {
  IpoptSolverReturn solver_return = IpoptSolverReturn::kUnassigned;
  /// Ipopt::ApplicationReturnStatus of OptimizeTNLP, as its integer value.
  int application_status = 0;
  /// A callback's exception message, if one threw.
  std::string callback_error;
};

/// What one NLP solve did.
struct NlpSummary {
  NlpTermination termination = NlpTermination::kNotRun;
  std::string message;
  int iterations = 0;               ///< Ipopt iterations
  double wall_time_s = 0.0;         ///< wall-clock time of the whole solve
  double objective = 0.0;           ///< f at the returned point
  double constraint_violation = 0.0;  ///< max bound/constraint violation at the returned point
  IpoptDetails details;

  /// Converged or acceptable: the returned point is a (local) solution.
  bool IsUsable() const;
  /// One line: termination, iterations, time, objective.
  std::string BriefReport() const;
};

/// Solves nlp from x0. On return *x holds Ipopt's final point (x0 if Ipopt never produced one).
/// Throws std::invalid_argument for bad options or a wrong x0 size; every other failure is a
/// status in the summary.
NlpSummary SolveWithIpopt(const PolynomialNlp& nlp, const Eigen::VectorXd& x0,
                          const IpoptOptions& options, Eigen::VectorXd* x);

}  // namespace tausynth::synth
