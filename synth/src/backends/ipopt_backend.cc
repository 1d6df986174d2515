#include "backends/ipopt_backend.h"

#include "backends/cholesky_factors.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace tausynth::synth {

bool IpoptBackendOptions::IsValid(std::string* why) const {
  std::string sub;
  if (!ipopt.IsValid(&sub)) {
    if (why) *why = sub;
    return false;
  }
  if (std::isnan(slack_diagonal_lower) || slack_diagonal_lower == std::numeric_limits<double>::infinity()) {
    if (why) *why = "slack_diagonal_lower must be a number or -infinity";
    return false;
  }
  if (!(cholesky_delta > 0.0) || !std::isfinite(cholesky_delta)) {
    if (why) *why = "cholesky_delta must be > 0";
    return false;
  }
  return true;
}

SlackFactorNlp::SlackFactorNlp(const LmiProblem& problem, double slack_diagonal_lower)
    : problem_(&problem), num_problem_(problem.variables().size()), all_(problem.variables()) {
  if (!problem.finalized()) throw std::invalid_argument("SlackFactorNlp: LmiProblem not finalized");
  for (int k = 0; k < problem.num_inequalities(); ++k)
    slack_.push_back(all_.AddLowerTriangular("slack_" + problem.inequality_name(k), problem.inequality(k).rows(),
                                             slack_diagonal_lower));
  const int t = problem.margin_variable().offset;
  std::vector<Polynomial> g;
  std::vector<double> gl, gu;
  for (int k = 0; k < problem.num_inequalities(); ++k) {
    const PolyMatrix& G = problem.inequality(k);
    const int m = G.rows();
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j) {
        // G_ij + t δ_ij + Σ_{l ≤ j} S_il S_jl = 0.
        Polynomial c = G(i, j);
        if (i == j) c += Polynomial::Variable(t);
        for (int l = 0; l <= j; ++l) {
          Monomial mono;
          mono.coef = 1.0;
          mono.degree = 2;
          const int a = slack_[k].offset + LowerIndex(i, l), b = slack_[k].offset + LowerIndex(j, l);
          mono.vars[0] = std::min(a, b);
          mono.vars[1] = std::max(a, b);
          c.AppendUnsorted(mono);
        }
        c.Canonicalize();
        g.push_back(std::move(c));
        gl.push_back(0.0);
        gu.push_back(0.0);
      }
  }
  for (int i = 0; i < problem.num_scalar_constraints(); ++i) {
    g.push_back(problem.scalar_constraint(i));
    gl.push_back(problem.scalar_lower(i));
    gu.push_back(problem.scalar_upper(i));
  }
  const Polynomial f = problem.maximizes_margin() ? Polynomial::Variable(t, -1.0) : problem.objective();
  nlp_ = PolynomialNlp(all_.size(), all_.lower_bounds(), all_.upper_bounds(), f, g, gl, gu);
}

Eigen::VectorXd SlackFactorNlp::Extend(const Eigen::VectorXd& x) const {
  if (x.size() != num_problem_) throw std::invalid_argument("SlackFactorNlp::Extend: x size");
  Eigen::VectorXd z = Eigen::VectorXd::Zero(all_.size());
  z.head(num_problem_) = x;
  const double t = problem_->Margin(x);
  for (int k = 0; k < problem_->num_inequalities(); ++k) {
    const Eigen::MatrixXd G = problem_->InequalityValue(k, x);
    const int m = static_cast<int>(G.rows());
    // The slack diagonal may be bounded below by 0 or free; any factor works. A tiny floor keeps
    // it defined when −G − t I is indefinite.
    all_.SetValue(slack_[k], CholeskyFactor(-G - t * Eigen::MatrixXd::Identity(m, m), 1e-12), &z);
  }
  return z;
}

IpoptBackend::IpoptBackend(IpoptBackendOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("IpoptBackendOptions: " + why);
}

BackendSummary IpoptBackend::Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                                   const SolveRequest& request) const {
  if (x == nullptr) throw std::invalid_argument("ipopt backend: x is null");
  if (x0.size() != problem.variables().size()) throw std::invalid_argument("ipopt backend: x0 size");
  if (request.margin_weights || request.fixed || request.accept || request.stop_when_infeasible)
    throw std::invalid_argument("ipopt backend: margin weights, fixed variables and acceptance tests are not supported");
  // The formulation: the declared positive-definite variables as Cholesky factors (DESIGN.md).
  const bool factor = options_.cholesky_factors && !problem.positive_definite().empty();
  std::unique_ptr<CholeskyFactors> cf;
  if (factor) cf = std::make_unique<CholeskyFactors>(problem, options_.cholesky_delta);
  const LmiProblem& solved = factor ? cf->problem() : problem;
  const double slack_lower = problem.prefers_free_slack_diagonals() ? -std::numeric_limits<double>::infinity()
                                                                    : options_.slack_diagonal_lower;
  const SlackFactorNlp nlp(solved, slack_lower);
  IpoptOptions io = options_.ipopt;
  io.warm_start = io.warm_start || request.warm;
  Eigen::VectorXd z;
  const NlpSummary ns =
      SolveWithIpopt(nlp.nlp(), nlp.Extend(factor ? cf->ToFactors(x0) : x0), io, &z, request.stop, request.progress);
  BackendSummary s;
  s.backend = Backend::kIpopt;
  s.solver = "ipopt";
  s.termination = ns.termination;
  s.message = ns.message;
  s.iterations = ns.iterations;
  s.wall_time_s = ns.wall_time_s;
  s.objective = ns.objective;
  s.ipopt = ns.details;
  if (z.allFinite()) {
    const Eigen::VectorXd zr = nlp.Restrict(z);
    *x = factor ? cf->FromFactors(zr) : zr;
  } else {
    *x = x0;
  }
  // Ipopt's t is a margin only where the equalities G_k + tI + S_k S_kᵀ = 0 hold.
  const int t = problem.margin_variable().offset;
  if (x->allFinite()) (*x)[t] = std::min((*x)[t], problem.BlockMargin(*x));
  s.margin = (*x)[t];
  return s;
}

}  // namespace tausynth::synth
