#pragma once
/// \file ipopt_adapter.h
/// Solves a PolynomialNlp with Ipopt (exact Jacobian and exact Hessian of the Lagrangian): the
/// low-level adapter under the Ipopt backend (ipopt_backend.h). Ipopt's own headers stay private
/// to the library: its return code is mirrored in IpoptSolverReturn (solver_types.h), and one
/// tested function (TerminationFromIpopt) maps it to NlpTermination.

#include <string>

#include <Eigen/Dense>

#include "tausynth/synth/polynomial_nlp.h"
#include "tausynth/synth/solver_types.h"

namespace tausynth::synth {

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
