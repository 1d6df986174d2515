#include "backends/ipopt_adapter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

namespace tausynth::synth {

// The mirror enum must follow Ipopt's exactly.
static_assert(static_cast<int>(IpoptSolverReturn::kSuccess) == Ipopt::SUCCESS);
static_assert(static_cast<int>(IpoptSolverReturn::kMaxiterExceeded) == Ipopt::MAXITER_EXCEEDED);
static_assert(static_cast<int>(IpoptSolverReturn::kCputimeExceeded) == Ipopt::CPUTIME_EXCEEDED);
static_assert(static_cast<int>(IpoptSolverReturn::kStopAtTinyStep) == Ipopt::STOP_AT_TINY_STEP);
static_assert(static_cast<int>(IpoptSolverReturn::kStopAtAcceptablePoint) == Ipopt::STOP_AT_ACCEPTABLE_POINT);
static_assert(static_cast<int>(IpoptSolverReturn::kLocalInfeasibility) == Ipopt::LOCAL_INFEASIBILITY);
static_assert(static_cast<int>(IpoptSolverReturn::kUserRequestedStop) == Ipopt::USER_REQUESTED_STOP);
static_assert(static_cast<int>(IpoptSolverReturn::kFeasiblePointFound) == Ipopt::FEASIBLE_POINT_FOUND);
static_assert(static_cast<int>(IpoptSolverReturn::kDivergingIterates) == Ipopt::DIVERGING_ITERATES);
static_assert(static_cast<int>(IpoptSolverReturn::kRestorationFailure) == Ipopt::RESTORATION_FAILURE);
static_assert(static_cast<int>(IpoptSolverReturn::kErrorInStepComputation) == Ipopt::ERROR_IN_STEP_COMPUTATION);
static_assert(static_cast<int>(IpoptSolverReturn::kInvalidNumberDetected) == Ipopt::INVALID_NUMBER_DETECTED);
static_assert(static_cast<int>(IpoptSolverReturn::kTooFewDegreesOfFreedom) == Ipopt::TOO_FEW_DEGREES_OF_FREEDOM);
static_assert(static_cast<int>(IpoptSolverReturn::kInvalidOption) == Ipopt::INVALID_OPTION);
static_assert(static_cast<int>(IpoptSolverReturn::kOutOfMemory) == Ipopt::OUT_OF_MEMORY);
static_assert(static_cast<int>(IpoptSolverReturn::kInternalError) == Ipopt::INTERNAL_ERROR);
static_assert(static_cast<int>(IpoptSolverReturn::kUnassigned) == Ipopt::UNASSIGNED);

namespace {

bool AllFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// The TNLP over a PolynomialNlp. Every callback catches exceptions and returns false, so that
// Ipopt ends with a status instead of unwinding through its Fortran/C internals.
class PolynomialTnlp : public Ipopt::TNLP {
 public:
  PolynomialTnlp(const PolynomialNlp& nlp, const Eigen::VectorXd& x0, const StopToken& stop,
                 const ProgressSink& progress)
      : nlp_(nlp), x0_(x0), x_final_(x0), stop_(stop), progress_(progress) {}

  // Every iteration: the stop token (a wall-clock deadline or a cancellation; Debian's Ipopt
  // 3.11 has only a CPU-time limit of its own), and a progress event.
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj_value, Ipopt::Number inf_pr,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (progress_) {
      ProgressEvent ev;
      ev.kind = "iteration";
      char b[96];
      std::snprintf(b, sizeof b, "Ipopt iteration %d, objective %.6g, infeasibility %.2g", static_cast<int>(iter),
                    obj_value, inf_pr);
      ev.detail = b;
      ev.done = static_cast<int>(iter);
      progress_(ev);
    }
    return !stop_.StopRequested();
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac = nlp_.jacobian_nonzeros();
    nnz_h = nlp_.hessian_nonzeros();
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    // Ipopt treats ±1e19 as infinite (nlp_lower/upper_bound_inf).
    auto clip = [](double v) { return std::max(-1e19, std::min(1e19, v)); };
    for (int i = 0; i < n; ++i) {
      xl[i] = clip(nlp_.x_lower()[i]);
      xu[i] = clip(nlp_.x_upper()[i]);
    }
    for (int i = 0; i < m; ++i) {
      gl[i] = clip(nlp_.g_lower()[i]);
      gu[i] = clip(nlp_.g_upper()[i]);
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (init_z || init_lambda) return false;  // only primal starts are provided
    if (init_x) std::copy(x0_.data(), x0_.data() + n, x);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return Guard([&] {
      f = nlp_.Objective(x);
      return std::isfinite(f);
    });
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return Guard([&] {
      nlp_.ObjectiveGradient(x, g);
      return AllFinite(g, n);
    });
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    return Guard([&] {
      nlp_.Constraints(x, g);
      return AllFinite(g, m);
    });
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    return Guard([&] {
      if (values == nullptr) {
        std::copy(nlp_.jacobian_rows().begin(), nlp_.jacobian_rows().end(), iRow);
        std::copy(nlp_.jacobian_cols().begin(), nlp_.jacobian_cols().end(), jCol);
        return true;
      }
      nlp_.JacobianValues(x, values);
      return AllFinite(values, nele);
    });
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    return Guard([&] {
      if (values == nullptr) {
        std::copy(nlp_.hessian_rows().begin(), nlp_.hessian_rows().end(), iRow);
        std::copy(nlp_.hessian_cols().begin(), nlp_.hessian_cols().end(), jCol);
        return true;
      }
      nlp_.HessianValues(x, obj_factor, lambda, values);
      return AllFinite(values, nele);
    });
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = static_cast<IpoptSolverReturn>(status);
    finalized_ = true;
    if (x != nullptr && AllFinite(x, n)) x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  IpoptSolverReturn status() const { return status_; }
  bool finalized() const { return finalized_; }
  const Eigen::VectorXd& x_final() const { return x_final_; }
  const std::string& callback_error() const { return error_; }

 private:
  template <class F>
  bool Guard(F&& f) {
    try {
      return f();
    } catch (const std::exception& e) {
      error_ = e.what();
    } catch (...) {
      error_ = "unknown exception";
    }
    return false;
  }

  const PolynomialNlp& nlp_;
  Eigen::VectorXd x0_, x_final_;
  StopToken stop_;
  ProgressSink progress_;
  IpoptSolverReturn status_ = IpoptSolverReturn::kUnassigned;
  bool finalized_ = false;
  std::string error_;
};

SolveTermination TerminationFromApplicationStatus(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return SolveTermination::kConverged;
    case Ipopt::Solved_To_Acceptable_Level: return SolveTermination::kAcceptable;
    case Ipopt::Infeasible_Problem_Detected: return SolveTermination::kLocallyInfeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small: return SolveTermination::kNumericalFailure;
    case Ipopt::Diverging_Iterates: return SolveTermination::kDiverging;
    case Ipopt::User_Requested_Stop: return SolveTermination::kUserStop;
    case Ipopt::Feasible_Point_Found: return SolveTermination::kConverged;
    case Ipopt::Maximum_Iterations_Exceeded: return SolveTermination::kIterationLimit;
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected: return SolveTermination::kNumericalFailure;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolveTermination::kTimeLimit;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option: return SolveTermination::kInvalidProblem;
    default: return SolveTermination::kInternalError;
  }
}

}  // namespace

SolveTermination TerminationFromIpopt(IpoptSolverReturn r) {
  switch (r) {
    case IpoptSolverReturn::kSuccess: return SolveTermination::kConverged;
    // Ipopt reports this only when asked to stop at the first feasible point.
    case IpoptSolverReturn::kFeasiblePointFound: return SolveTermination::kConverged;
    case IpoptSolverReturn::kStopAtAcceptablePoint: return SolveTermination::kAcceptable;
    case IpoptSolverReturn::kMaxiterExceeded: return SolveTermination::kIterationLimit;
    case IpoptSolverReturn::kCputimeExceeded: return SolveTermination::kTimeLimit;
    case IpoptSolverReturn::kLocalInfeasibility: return SolveTermination::kLocallyInfeasible;
    case IpoptSolverReturn::kDivergingIterates: return SolveTermination::kDiverging;
    case IpoptSolverReturn::kStopAtTinyStep:
    case IpoptSolverReturn::kRestorationFailure:
    case IpoptSolverReturn::kErrorInStepComputation:
    case IpoptSolverReturn::kInvalidNumberDetected: return SolveTermination::kNumericalFailure;
    case IpoptSolverReturn::kUserRequestedStop: return SolveTermination::kUserStop;
    case IpoptSolverReturn::kTooFewDegreesOfFreedom:
    case IpoptSolverReturn::kInvalidOption: return SolveTermination::kInvalidProblem;
    case IpoptSolverReturn::kOutOfMemory:
    case IpoptSolverReturn::kInternalError:
    case IpoptSolverReturn::kUnassigned: return SolveTermination::kInternalError;
  }
  return SolveTermination::kInternalError;
}

bool IpoptOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_iterations < 0) return fail("ipopt.max_iterations must be >= 0");
  if (!(tolerance > 0.0)) return fail("ipopt.tolerance must be > 0");
  if (!(acceptable_tolerance > 0.0)) return fail("ipopt.acceptable_tolerance must be > 0");
  if (acceptable_iterations < 0) return fail("ipopt.acceptable_iterations must be >= 0");
  if (!(constraint_violation_tolerance > 0.0))
    return fail("ipopt.constraint_violation_tolerance must be > 0");
  if (!(max_cpu_time_s >= 0.0)) return fail("ipopt.max_cpu_time_s must be >= 0");
  if (print_level < 0 || print_level > 12) return fail("ipopt.print_level must be in [0, 12]");
  if (mu_strategy != "monotone" && mu_strategy != "adaptive")
    return fail("ipopt.mu_strategy must be \"monotone\" or \"adaptive\"");
  if (linear_solver.empty()) return fail("ipopt.linear_solver must not be empty");
  return true;
}

bool NlpSummary::IsUsable() const {
  return termination == SolveTermination::kConverged || termination == SolveTermination::kAcceptable;
}

std::string NlpSummary::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "Ipopt: %s (%s), %d iterations, %.2f ms, f = %.6g, viol = %.2g",
                ToString(termination).c_str(), ToString(details.solver_return).c_str(), iterations,
                1e3 * wall_time_s, objective, constraint_violation);
  return buf;
}

NlpSummary SolveWithIpopt(const PolynomialNlp& nlp, const Eigen::VectorXd& x0, const IpoptOptions& options,
                          Eigen::VectorXd* x, const StopToken& stop, const ProgressSink& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (x0.size() != nlp.num_variables())
    throw std::invalid_argument("SolveWithIpopt: x0 has the wrong size");
  if (x == nullptr) throw std::invalid_argument("SolveWithIpopt: x must not be null");
  const auto t0 = std::chrono::steady_clock::now();
  NlpSummary s;
  *x = x0;

  Ipopt::SmartPtr<PolynomialTnlp> tnlp = new PolynomialTnlp(nlp, x0, stop, progress);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(false);
  auto* o = Ipopt::GetRawPtr(app->Options());
  o->SetIntegerValue("print_level", options.print_level);
  o->SetStringValue("sb", "yes");  // no banner
  o->SetIntegerValue("max_iter", options.max_iterations);
  o->SetNumericValue("tol", options.tolerance);
  o->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  o->SetIntegerValue("acceptable_iter", options.acceptable_iterations);
  o->SetNumericValue("constr_viol_tol", options.constraint_violation_tolerance);
  if (options.max_cpu_time_s > 0.0) o->SetNumericValue("max_cpu_time", options.max_cpu_time_s);
  o->SetStringValue("mu_strategy", options.mu_strategy);
  o->SetStringValue("linear_solver", options.linear_solver);
  o->SetStringValue("hessian_approximation", "exact");
  if (options.warm_start) {
    o->SetNumericValue("bound_push", 1e-8);
    o->SetNumericValue("bound_frac", 1e-8);
    o->SetNumericValue("mu_init", 1e-4);
  }
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  if (status != Ipopt::Solve_Succeeded) {
    s.termination = SolveTermination::kInvalidProblem;
    s.details.application_status = static_cast<int>(status);
    s.message = "Ipopt could not be initialised (invalid option?)";
  } else {
    try {
      status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
      s.details.application_status = static_cast<int>(status);
      s.details.callback_error = tnlp->callback_error();
      if (tnlp->finalized()) {
        s.details.solver_return = tnlp->status();
        s.termination = TerminationFromIpopt(tnlp->status());
      } else {
        s.termination = TerminationFromApplicationStatus(status);
      }
      if (!s.details.callback_error.empty()) s.termination = SolveTermination::kCallbackError;
      // A stop through the intermediate callback: a deadline is a time limit, not a user's stop.
      if (s.termination == SolveTermination::kUserStop && stop.reason() == StopReason::kDeadline)
        s.termination = SolveTermination::kTimeLimit;
      if (Ipopt::IsValid(app->Statistics())) s.iterations = app->Statistics()->IterationCount();
      *x = tnlp->x_final();
    } catch (const std::exception& e) {
      s.termination = SolveTermination::kInternalError;
      s.message = std::string("Ipopt threw: ") + e.what();
    } catch (...) {
      s.termination = SolveTermination::kInternalError;
      s.message = "Ipopt threw an unknown exception";
    }
  }
  if (x->size() == nlp.num_variables() && x->allFinite()) {
    s.objective = nlp.Objective(x->data());
    std::vector<double> g(nlp.num_constraints());
    nlp.Constraints(x->data(), g.data());
    double viol = 0.0;
    for (int i = 0; i < nlp.num_constraints(); ++i)
      viol = std::max({viol, nlp.g_lower()[i] - g[i], g[i] - nlp.g_upper()[i]});
    for (int i = 0; i < nlp.num_variables(); ++i)
      viol = std::max({viol, nlp.x_lower()[i] - (*x)[i], (*x)[i] - nlp.x_upper()[i]});
    s.constraint_violation = viol;
  }
  if (s.message.empty()) {
    s.message = "Ipopt: " + ToString(s.details.solver_return);
    if (!s.details.callback_error.empty()) s.message += "; callback error: " + s.details.callback_error;
  }
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace tausynth::synth
