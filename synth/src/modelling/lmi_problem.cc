#include "modelling/lmi_problem.h"
#include "tausynth/sim/spectra.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tausynth::synth {

LmiProblem::LmiProblem(double cholesky_delta) : vars_(cholesky_delta) {}

int LmiProblem::AddInequality(const std::string& name, PolyMatrix G) {
  if (finalized_) throw std::invalid_argument("LmiProblem::AddInequality after Finalize");
  if (G.rows() < 1 || G.rows() != G.cols())
    throw std::invalid_argument("LmiProblem::AddInequality: " + name + " must be square, size >= 1");
  ineq_.push_back({name, std::move(G)});
  return static_cast<int>(ineq_.size()) - 1;
}

void LmiProblem::AddScalarConstraint(const std::string& name, Polynomial g, double lower,
                                     double upper) {
  if (finalized_) throw std::invalid_argument("LmiProblem::AddScalarConstraint after Finalize");
  if (!(lower <= upper)) throw std::invalid_argument("LmiProblem: " + name + " has lower > upper");
  scalar_.push_back({name, std::move(g), lower, upper});
}

void LmiProblem::MaximizeMargin(double margin_lower, double margin_upper) {
  if (!(margin_lower <= margin_upper)) throw std::invalid_argument("LmiProblem::MaximizeMargin: lower > upper");
  maximize_margin_ = true;
  t_lower_ = margin_lower;
  t_upper_ = margin_upper;
}

void LmiProblem::Minimize(Polynomial f, double t_min) {
  maximize_margin_ = false;
  objective_ = std::move(f);
  t_lower_ = t_min;
  t_upper_ = std::numeric_limits<double>::infinity();
}

void LmiProblem::SetAlternationGroups(std::vector<MatrixVariable> first, std::vector<MatrixVariable> second) {
  if (finalized_) throw std::invalid_argument("LmiProblem::SetAlternationGroups after Finalize");
  if (first.empty() || second.empty()) throw std::invalid_argument("LmiProblem::SetAlternationGroups: empty group");
  groups_[0] = std::move(first);
  groups_[1] = std::move(second);
}

void LmiProblem::DeclarePositiveDefinite(const MatrixVariable& v) {
  if (finalized_) throw std::invalid_argument("LmiProblem::DeclarePositiveDefinite after Finalize");
  if (v.kind != VariableKind::kSymmetric)
    throw std::invalid_argument("LmiProblem::DeclarePositiveDefinite: " + v.name + " is not a free symmetric variable");
  positive_definite_.push_back(v);
}

void LmiProblem::Finalize() {
  if (finalized_) throw std::invalid_argument("LmiProblem::Finalize called twice");
  if (ineq_.empty()) throw std::invalid_argument("LmiProblem::Finalize: no inequality");
  t_ = vars_.AddScalar("margin", t_lower_, t_upper_);
  finalized_ = true;
}

Eigen::MatrixXd LmiProblem::InequalityValue(int k, const Eigen::VectorXd& x) const {
  return ineq_.at(k).G.Evaluate(x);
}

double LmiProblem::BlockScale(const Eigen::VectorXd& x) const {
  double s = 0.0;
  for (int k = 0; k < num_inequalities(); ++k)
    s = std::max(s, InequalityValue(k, x).cwiseAbs().maxCoeff());
  return s;
}

double LmiProblem::BlockMargin(const Eigen::VectorXd& x) const {
  if (x.size() != vars_.size()) throw std::invalid_argument("LmiProblem::BlockMargin: x size");
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < num_inequalities(); ++k) {
    worst = std::max(worst, sim::SymmetricEigenvalues(InequalityValue(k, x)).maxCoeff());
  }
  return -worst;
}

void LmiProblem::CompleteStart(Eigen::VectorXd* x, double pad) const {
  if (!finalized_) throw std::invalid_argument("LmiProblem::CompleteStart before Finalize");
  if (x->size() != vars_.size()) throw std::invalid_argument("LmiProblem::CompleteStart: x size");
  const double worst = -BlockMargin(*x);
  double t = -worst - pad * (1.0 + std::abs(worst));
  t = std::clamp(t, std::max(t_lower_, -1e20), std::min(t_upper_, 1e20));
  (*x)[t_.offset] = t;
}

}  // namespace tausynth::synth
