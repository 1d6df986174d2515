#include "tausynth/synth/solver_types.h"

#include <cstdio>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"

namespace tausynth::synth {

std::string ToString(SolveTermination t) {
  switch (t) {
    case SolveTermination::kNotRun: return "not_run";
    case SolveTermination::kConverged: return "converged";
    case SolveTermination::kAcceptable: return "acceptable";
    case SolveTermination::kIterationLimit: return "iteration_limit";
    case SolveTermination::kTimeLimit: return "time_limit";
    case SolveTermination::kLocallyInfeasible: return "locally_infeasible";
    case SolveTermination::kDiverging: return "diverging";
    case SolveTermination::kNumericalFailure: return "numerical_failure";
    case SolveTermination::kCallbackError: return "callback_error";
    case SolveTermination::kUserStop: return "user_stop";
    case SolveTermination::kInvalidProblem: return "invalid_problem";
    case SolveTermination::kInternalError: return "internal_error";
  }
  return "internal_error";
}

SolveTermination SolveTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s, {SolveTermination::kNotRun, SolveTermination::kConverged, SolveTermination::kAcceptable,
       SolveTermination::kIterationLimit, SolveTermination::kTimeLimit, SolveTermination::kLocallyInfeasible,
       SolveTermination::kDiverging, SolveTermination::kNumericalFailure, SolveTermination::kCallbackError,
       SolveTermination::kUserStop, SolveTermination::kInvalidProblem, SolveTermination::kInternalError}, ToString, "termination");
}

std::string ToString(Backend b) {
  switch (b) {
    case Backend::kBarrier: return "barrier";
    case Backend::kIpopt: return "ipopt";
    case Backend::kCsdp: return "csdp";
    case Backend::kDsdp: return "dsdp";
    case Backend::kSdpa: return "sdpa";
  }
  return "barrier";
}

const std::vector<Backend>& AllBackends() {
  static const std::vector<Backend> all = {Backend::kBarrier, Backend::kIpopt, Backend::kCsdp, Backend::kDsdp,
                                           Backend::kSdpa};
  return all;
}

Backend BackendFromString(const std::string& s) {
  return roads::EnumFromString(s, {Backend::kBarrier, Backend::kIpopt, Backend::kCsdp, Backend::kDsdp, Backend::kSdpa},
                               ToString, "backend");
}

std::string BackendNames() {
  std::string out;
  for (Backend b : AllBackends()) out += (out.empty() ? "" : ", ") + ToString(b);
  return out;
}

bool BackendAvailable(Backend b) {
  switch (b) {
    case Backend::kBarrier:
    case Backend::kIpopt: return true;
    case Backend::kCsdp:
#ifdef TAUSYNTH_HAVE_CSDP
      return true;
#else
      return false;
#endif
    case Backend::kDsdp:
#ifdef TAUSYNTH_HAVE_DSDP
      return true;
#else
      return false;
#endif
    case Backend::kSdpa:
#ifdef TAUSYNTH_HAVE_SDPA
      return true;
#else
      return false;
#endif
  }
  return false;
}

bool IsGlobalConvexBackend(Backend b) { return b != Backend::kIpopt; }

std::string ToString(IpoptSolverReturn r) {
  switch (r) {
    case IpoptSolverReturn::kSuccess: return "SUCCESS";
    case IpoptSolverReturn::kMaxiterExceeded: return "MAXITER_EXCEEDED";
    case IpoptSolverReturn::kCputimeExceeded: return "CPUTIME_EXCEEDED";
    case IpoptSolverReturn::kStopAtTinyStep: return "STOP_AT_TINY_STEP";
    case IpoptSolverReturn::kStopAtAcceptablePoint: return "STOP_AT_ACCEPTABLE_POINT";
    case IpoptSolverReturn::kLocalInfeasibility: return "LOCAL_INFEASIBILITY";
    case IpoptSolverReturn::kUserRequestedStop: return "USER_REQUESTED_STOP";
    case IpoptSolverReturn::kFeasiblePointFound: return "FEASIBLE_POINT_FOUND";
    case IpoptSolverReturn::kDivergingIterates: return "DIVERGING_ITERATES";
    case IpoptSolverReturn::kRestorationFailure: return "RESTORATION_FAILURE";
    case IpoptSolverReturn::kErrorInStepComputation: return "ERROR_IN_STEP_COMPUTATION";
    case IpoptSolverReturn::kInvalidNumberDetected: return "INVALID_NUMBER_DETECTED";
    case IpoptSolverReturn::kTooFewDegreesOfFreedom: return "TOO_FEW_DEGREES_OF_FREEDOM";
    case IpoptSolverReturn::kInvalidOption: return "INVALID_OPTION";
    case IpoptSolverReturn::kOutOfMemory: return "OUT_OF_MEMORY";
    case IpoptSolverReturn::kInternalError: return "INTERNAL_ERROR";
    case IpoptSolverReturn::kUnassigned: return "UNASSIGNED";
  }
  return "UNASSIGNED";
}

IpoptSolverReturn IpoptSolverReturnFromString(const std::string& s) {
  using R = IpoptSolverReturn;
  return roads::EnumFromString(s, {R::kSuccess, R::kMaxiterExceeded, R::kCputimeExceeded, R::kStopAtTinyStep, R::kStopAtAcceptablePoint,
       R::kLocalInfeasibility, R::kUserRequestedStop, R::kFeasiblePointFound, R::kDivergingIterates,
       R::kRestorationFailure, R::kErrorInStepComputation, R::kInvalidNumberDetected,
       R::kTooFewDegreesOfFreedom, R::kInvalidOption, R::kOutOfMemory, R::kInternalError, R::kUnassigned}, ToString, "IpoptSolverReturn");
}

bool BackendSummary::IsUsable() const {
  return termination == SolveTermination::kConverged || termination == SolveTermination::kAcceptable;
}

std::string BackendSummary::BriefReport() const {
  char buf[320];
  const char* unit = backend == Backend::kBarrier ? "Newton steps" : "iterations";
  std::snprintf(buf, sizeof buf, "%s: %s%s%s, %d %s, margin %.6g, %.1f ms", solver.c_str(),
                ToString(termination).c_str(), ipopt ? " " : "",
                ipopt ? ("(" + ToString(ipopt->solver_return) + ")").c_str() : "", iterations, unit, margin,
                1e3 * wall_time_s);
  return buf;
}

}  // namespace tausynth::synth
