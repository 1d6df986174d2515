#pragma once
// Solves a PolynomialNlp with Ipopt (exact Jacobian and exact Hessian of the Lagrangian): the
// low-level adapter under the Ipopt backend (ipopt_backend.h). Ipopt's own headers stay private
// to the library: its return code is mirrored in IpoptSolverReturn (solver_types.h), and one
// tested function (TerminationFromIpopt) maps it to SolveTermination.

#include <string>

#include <Eigen/Dense>

#include "backends/polynomial_nlp.h"
#include "tausynth/synth/backend_options.h"
#include "tausynth/synth/solver_types.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// The one mapping from Ipopt's solver return to ours.
SolveTermination TerminationFromIpopt(IpoptSolverReturn r);

// What one NLP solve did.
struct NlpSummary {
  SolveTermination termination = SolveTermination::kNotRun;
  std::string message;
  int iterations = 0;               //< Ipopt iterations
  double wall_time_s = 0.0;         //< wall-clock time of the whole solve
  double objective = 0.0;           //< f at the returned point
  double constraint_violation = 0.0;  //< max bound/constraint violation at the returned point
  IpoptDetails details;

  // Converged or acceptable: the returned point is a (local) solution.
  bool IsUsable() const;
  // One line: termination, iterations, time, objective.
  std::string BriefReport() const;
};

// Solves nlp from x0. On return *x holds Ipopt's final point (x0 if Ipopt never produced one).
// Throws std::invalid_argument for bad options or a wrong x0 size; every other failure is a
// status in the summary.
// Ipopt's intermediate callback checks `stop` every iteration (a deadline ends the solve as
// kTimeLimit, a cancellation as kUserStop) and sends `progress` an "iteration" event.
NlpSummary SolveWithIpopt(const PolynomialNlp& nlp, const Eigen::VectorXd& x0, const IpoptOptions& options,
                          Eigen::VectorXd* x, const StopToken& stop = {}, const ProgressSink& progress = {});

}  // namespace tausynth::synth
