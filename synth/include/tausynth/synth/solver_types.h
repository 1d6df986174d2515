#pragma once
/// \file solver_types.h
/// The backend-neutral vocabulary of every LMI solve: how a solve ended (SolveTermination), which
/// backend the user chose (Backend), and what a solve reports (BackendSummary, with a typed
/// details struct for Ipopt). Nothing here includes a solver's own headers.

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tausynth::synth {

/// How a solve ended, whichever backend ran it.
enum class SolveTermination {
  kNotRun,             ///< not solved yet
  kConverged,          ///< optimal to the requested tolerance
  kAcceptable,         ///< stopped at Ipopt's "acceptable" tolerance
  kIterationLimit,     ///< max iterations (Ipopt) or Newton steps (barrier) reached
  kTimeLimit,          ///< the time limit was reached
  kLocallyInfeasible,  ///< the constraints could not be satisfied (locally), or an infeasible start
  kDiverging,          ///< the iterates grew without bound
  kNumericalFailure,   ///< tiny step, restoration failure, step computation or NaN/Inf
  kCallbackError,      ///< an evaluation callback threw or produced a non-finite value
  kUserStop,           ///< stopped on request
  kInvalidProblem,     ///< too few degrees of freedom, invalid option or definition
  kInternalError,      ///< out of memory, Ipopt internal error, unknown code
};
/// "not_run", "converged", … (snake_case of the enumerator).
std::string ToString(SolveTermination t);
/// Throws std::invalid_argument for an unknown name.
SolveTermination SolveTerminationFromString(const std::string& s);

/// The backends a user can choose (DesignOptions::backend). A factory builds the solver of each
/// problem from this choice and what the problem needs: a convex problem goes to the chosen
/// backend; a bilinear one (Theorem 1 with K free) to the chosen backend's own NLP if it takes
/// one (Ipopt), else to the alternation of its convex halves, each solved by the chosen backend.
enum class Backend {
  kBarrier,  ///< "barrier": dense log-barrier Newton method on the LMIs (the default)
  kIpopt,    ///< "ipopt": the slack-factor NLP over Cholesky factors, solved by Ipopt
  kCsdp,     ///< "csdp": the convex LMIs as a block SDP, solved by CSDP (libsdp, optional)
  kDsdp,     ///< "dsdp": the same SDP solved by DSDP 5 (libdsdp, optional)
  kSdpa,     ///< "sdpa": the same SDP solved by SDPA 7 (libsdpa, optional)
};
std::string ToString(Backend b);
/// Throws std::invalid_argument for an unknown name.
Backend BackendFromString(const std::string& s);
/// Every backend, in the order of the enum.
const std::vector<Backend>& AllBackends();
/// "barrier, ipopt, csdp, dsdp, sdpa": the names for help texts and messages.
std::string BackendNames();
/// Whether this build has the backend (the SDP solvers are optional dependencies, found by CMake).
bool BackendAvailable(Backend b);
/// A backend that solves a convex problem to its global optimum from any start (the barrier and
/// the SDP solvers; not Ipopt's local NLP).
bool IsGlobalConvexBackend(Backend b);

/// Mirror of Ipopt::SolverReturn (IpAlgTypes.hpp), same order and values (checked by
/// static_assert in the adapter, which is the only file that includes Ipopt).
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

/// Backend details of one Ipopt run.
struct IpoptDetails {
  IpoptSolverReturn solver_return = IpoptSolverReturn::kUnassigned;
  /// Ipopt::ApplicationReturnStatus of OptimizeTNLP, as its integer value.
  int application_status = 0;
  /// A callback's exception message, if one threw.
  std::string callback_error;
};

/// What one backend solve did (LmiBackend::Solve).
struct BackendSummary {
  Backend backend = Backend::kBarrier;                   ///< the backend that did the work
  /// The solver that ran, for reports and files: "barrier", "ipopt", "csdp", "dsdp", "sdpa", or
  /// "alternation" (a bilinear problem by alternating convex solves of `backend`).
  std::string solver = "barrier";
  SolveTermination termination = SolveTermination::kNotRun;  ///< how it ended
  std::string message;
  /// Iterations of the backend's own kind: Newton steps (barrier; alternation: over all of its
  /// convex solves), Ipopt iterations or the SDP solver's interior-point iterations.
  int iterations = 0;
  /// Convex solves inside the call: 1 for the barrier or an SDP solver, one per half-step for the
  /// alternation, 0 for Ipopt.
  int convex_solves = 0;
  /// −t (max margin) or f(x) (min mode) at the returned point.
  double objective = std::numeric_limits<double>::quiet_NaN();
  /// The margin t at the returned point (for Ipopt: the smaller of t and the margin the blocks
  /// have, since its t is a margin only where the slack equalities hold).
  double margin = std::numeric_limits<double>::quiet_NaN();
  double wall_time_s = 0.0;
  /// Set when Ipopt ran.
  std::optional<IpoptDetails> ipopt;

  /// Converged or acceptable: the returned point is a (local) optimum.
  bool IsUsable() const;
  /// One line: backend, termination, iterations, margin, time.
  std::string BriefReport() const;
};

}  // namespace tausynth::synth
