// P = C Cᵀ for the Ipopt backend (cholesky_factors.h).

#include "backends/cholesky_factors.h"

#include <map>
#include <stdexcept>

namespace tausynth::synth {
namespace {

// p with x[v] replaced by sub[v] for every v in sub.
Polynomial Substitute(const Polynomial& p, const std::map<int, Polynomial>& sub) {
  Polynomial out;
  for (const Monomial& m : p.monomials()) {
    Polynomial term(m.coef);
    for (int d = 0; d < m.degree; ++d) {
      const auto it = sub.find(m.vars[d]);
      term = term * (it != sub.end() ? it->second : Polynomial::Variable(m.vars[d]));
    }
    out += term;
  }
  return out;
}

PolyMatrix Substitute(const PolyMatrix& G, const std::map<int, Polynomial>& sub) {
  PolyMatrix out(G.rows(), G.cols());
  for (int i = 0; i < G.rows(); ++i)
    for (int j = 0; j < G.cols(); ++j) out(i, j) = Substitute(G(i, j), sub);
  return out;
}

}  // namespace

CholeskyFactors::CholeskyFactors(const LmiProblem& problem, double delta) : problem_(&problem), factored_(delta) {
  if (!problem.finalized()) throw std::invalid_argument("CholeskyFactors: the problem is not finalized");
  const VariableSet& pv = problem.variables();
  VariableSet& fv = factored_.variables();
  auto declared = [&](const MatrixVariable& v) {
    for (const MatrixVariable& d : problem.positive_definite())
      if (d.offset == v.offset) return true;
    return false;
  };
  std::map<std::string, MatrixVariable> by_name;
  for (const MatrixVariable& v : pv.variables()) {
    if (v.offset == problem.margin_variable().offset) continue;  // Finalize adds it again, last
    MatrixVariable w;
    switch (v.kind) {
      case VariableKind::kSymmetric:
        w = declared(v) ? fv.AddPositiveDefinite(v.name, v.rows) : fv.AddSymmetric(v.name, v.rows);
        break;
      case VariableKind::kPositiveDefinite: w = fv.AddPositiveDefinite(v.name, v.rows); break;
      case VariableKind::kFull: w = fv.AddFull(v.name, v.rows, v.cols); break;
      case VariableKind::kLowerTriangular:
        w = fv.AddLowerTriangular(v.name, v.rows, pv.lower_bounds()[v.offset]);
        break;
      case VariableKind::kScalar:
        w = fv.AddScalar(v.name, pv.lower_bounds()[v.offset], pv.upper_bounds()[v.offset]);
        break;
    }
    if (w.offset != v.offset || w.size != v.size) throw std::logic_error("CholeskyFactors: layout differs");
    by_name[v.name] = w;
    if (declared(v)) {
      original_.push_back(v);
      factor_.push_back(w);
    }
  }
  // Every entry of a declared P (lower storage, row by row) as its polynomial (C Cᵀ)_ij.
  std::map<int, Polynomial> sub;
  for (size_t k = 0; k < original_.size(); ++k) {
    const PolyMatrix CC = fv.Expression(factor_[k]);
    for (int i = 0; i < original_[k].rows; ++i)
      for (int j = 0; j <= i; ++j) sub[original_[k].offset + LowerIndex(i, j)] = CC(i, j);
  }
  for (int k = 0; k < problem.num_inequalities(); ++k)
    factored_.AddInequality(problem.inequality_name(k), Substitute(problem.inequality(k), sub));
  for (int i = 0; i < problem.num_scalar_constraints(); ++i)
    factored_.AddScalarConstraint(problem.scalar_constraint_name(i), Substitute(problem.scalar_constraint(i), sub),
                                  problem.scalar_lower(i), problem.scalar_upper(i));
  if (problem.maximizes_margin()) {
    factored_.MaximizeMargin(problem.margin_lower(), problem.margin_upper());
  } else {
    factored_.Minimize(Substitute(problem.objective(), sub), problem.margin_lower());
  }
  if (problem.prefers_free_slack_diagonals()) factored_.PreferFreeSlackDiagonals();
  if (problem.has_alternation_groups()) {
    std::vector<MatrixVariable> g[2];
    for (int h = 0; h < 2; ++h)
      for (const MatrixVariable& v : problem.alternation_group(h)) g[h].push_back(by_name.at(v.name));
    factored_.SetAlternationGroups(g[0], g[1]);
  }
  factored_.Finalize();
  if (factored_.margin_variable().offset != problem.margin_variable().offset)
    throw std::logic_error("CholeskyFactors: the margin moved");
}

Eigen::VectorXd CholeskyFactors::ToFactors(const Eigen::VectorXd& x) const {
  Eigen::VectorXd z = x;
  for (size_t k = 0; k < original_.size(); ++k)
    factored_.variables().SetValue(factor_[k], problem_->variables().Value(original_[k], x), &z);
  return z;
}

Eigen::VectorXd CholeskyFactors::FromFactors(const Eigen::VectorXd& z) const {
  Eigen::VectorXd x = z;
  for (size_t k = 0; k < original_.size(); ++k)
    problem_->variables().SetValue(original_[k], factored_.variables().Value(factor_[k], z), &x);
  return x;
}

}  // namespace tausynth::synth
