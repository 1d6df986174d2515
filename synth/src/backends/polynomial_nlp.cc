#include "backends/polynomial_nlp.h"

#include <algorithm>
#include <stdexcept>

namespace tausynth::synth {
namespace {

// The position pairs (p, q), p < q, of a monomial of degree ≤ 4, in a fixed order.
constexpr int kPairP[6] = {0, 0, 0, 1, 1, 2};
constexpr int kPairQ[6] = {1, 2, 3, 2, 3, 3};
int NumPairs(int degree) { return degree * (degree - 1) / 2; }
// Pair k of a degree-d monomial, for k < NumPairs(d): the pairs of {0..d−1} come first in the
// order above only when we skip pairs with an index ≥ d.
void PairsOf(int degree, int* p, int* q) {
  int k = 0;
  for (int a = 0; a < 6; ++a)
    if (kPairQ[a] < degree) {
      p[k] = kPairP[a];
      q[k] = kPairQ[a];
      ++k;
    }
}

std::int64_t Key(int i, int j) { return (static_cast<std::int64_t>(i) << 32) | static_cast<std::uint32_t>(j); }

// Product of x[vars[k]] over k not in {skip1, skip2}.
inline double ProductExcept(const int* vars, int degree, const double* x, int skip1, int skip2) {
  double v = 1.0;
  for (int k = 0; k < degree; ++k)
    if (k != skip1 && k != skip2) v *= x[vars[k]];
  return v;
}

}  // namespace

PolynomialNlp::PolynomialNlp(int num_variables, std::vector<double> x_lower,
                             std::vector<double> x_upper, const Polynomial& objective,
                             const std::vector<Polynomial>& constraints,
                             std::vector<double> g_lower, std::vector<double> g_upper)
    : n_(num_variables), m_(static_cast<int>(constraints.size())), x_lower_(std::move(x_lower)),
      x_upper_(std::move(x_upper)), g_lower_(std::move(g_lower)), g_upper_(std::move(g_upper)) {
  if (n_ < 1) throw std::invalid_argument("PolynomialNlp: num_variables must be >= 1");
  if (static_cast<int>(x_lower_.size()) != n_ || static_cast<int>(x_upper_.size()) != n_)
    throw std::invalid_argument("PolynomialNlp: x bounds must have num_variables entries");
  if (static_cast<int>(g_lower_.size()) != m_ || static_cast<int>(g_upper_.size()) != m_)
    throw std::invalid_argument("PolynomialNlp: g bounds must have one entry per constraint");
  for (int i = 0; i < n_; ++i)
    if (!(x_lower_[i] <= x_upper_[i])) throw std::invalid_argument("PolynomialNlp: x_lower > x_upper");
  for (int i = 0; i < m_; ++i)
    if (!(g_lower_[i] <= g_upper_[i])) throw std::invalid_argument("PolynomialNlp: g_lower > g_upper");

  auto make_term = [&](const Monomial& mono, int row) {
    Term t{};
    t.coef = mono.coef;
    t.degree = mono.degree;
    t.row = row;
    for (int k = 0; k < mono.degree; ++k) {
      if (mono.vars[k] < 0 || mono.vars[k] >= n_)
        throw std::invalid_argument("PolynomialNlp: variable index out of range");
      t.vars[k] = mono.vars[k];
    }
    return t;
  };
  for (const auto& mono : objective.monomials()) obj_.push_back(make_term(mono, -1));
  for (int r = 0; r < m_; ++r)
    for (const auto& mono : constraints[r].monomials()) con_.push_back(make_term(mono, r));

  // Jacobian structure: the distinct variables of each row, sorted.
  row_start_.assign(m_ + 1, 0);
  {
    std::vector<std::vector<int>> row_vars(m_);
    for (const auto& t : con_)
      for (int k = 0; k < t.degree; ++k) row_vars[t.row].push_back(t.vars[k]);
    for (int r = 0; r < m_; ++r) {
      auto& v = row_vars[r];
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
      row_start_[r + 1] = row_start_[r] + static_cast<int>(v.size());
      for (int c : v) {
        jac_rows_.push_back(r);
        jac_cols_.push_back(c);
      }
    }
  }
  // Hessian structure: every pair of variables that appear together in a monomial.
  {
    std::vector<std::int64_t> keys;
    auto collect = [&](const Term& t) {
      int p[6], q[6];
      PairsOf(t.degree, p, q);
      for (int k = 0; k < NumPairs(t.degree); ++k) {
        const int a = std::max(t.vars[p[k]], t.vars[q[k]]);
        const int b = std::min(t.vars[p[k]], t.vars[q[k]]);
        keys.push_back(Key(a, b));
      }
    };
    for (const auto& t : obj_) collect(t);
    for (const auto& t : con_) collect(t);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    hess_keys_ = keys;
    for (auto key : keys) {
      hess_rows_.push_back(static_cast<int>(key >> 32));
      hess_cols_.push_back(static_cast<int>(key & 0xffffffff));
    }
  }
  for (auto& t : obj_) Compile(&t);
  for (auto& t : con_) Compile(&t);
}

int PolynomialNlp::JacIndex(int row, int var) const {
  const auto b = jac_cols_.begin() + row_start_[row];
  const auto e = jac_cols_.begin() + row_start_[row + 1];
  const auto it = std::lower_bound(b, e, var);
  return static_cast<int>(it - jac_cols_.begin());
}

int PolynomialNlp::HessIndex(int i, int j) const {
  const auto key = Key(std::max(i, j), std::min(i, j));
  const auto it = std::lower_bound(hess_keys_.begin(), hess_keys_.end(), key);
  return static_cast<int>(it - hess_keys_.begin());
}

void PolynomialNlp::Compile(Term* t) {
  for (int k = 0; k < t->degree; ++k) t->jac[k] = t->row >= 0 ? JacIndex(t->row, t->vars[k]) : -1;
  int p[6], q[6];
  PairsOf(t->degree, p, q);
  for (int k = 0; k < NumPairs(t->degree); ++k) {
    t->hess[k] = HessIndex(t->vars[p[k]], t->vars[q[k]]);
    // d²(x_a x_b)/dx_a dx_b = 1, d²(x_a²)/dx_a² = 2: both ordered pairs land on the diagonal.
    t->hfac[k] = t->vars[p[k]] == t->vars[q[k]] ? 2.0 : 1.0;
  }
}

double PolynomialNlp::Objective(const double* x) const {
  double f = 0.0;
  for (const auto& t : obj_) f += t.coef * ProductExcept(t.vars, t.degree, x, -1, -1);
  return f;
}

void PolynomialNlp::ObjectiveGradient(const double* x, double* grad) const {
  std::fill(grad, grad + n_, 0.0);
  for (const auto& t : obj_)
    for (int k = 0; k < t.degree; ++k) grad[t.vars[k]] += t.coef * ProductExcept(t.vars, t.degree, x, k, -1);
}

void PolynomialNlp::Constraints(const double* x, double* g) const {
  std::fill(g, g + m_, 0.0);
  for (const auto& t : con_) g[t.row] += t.coef * ProductExcept(t.vars, t.degree, x, -1, -1);
}

void PolynomialNlp::JacobianValues(const double* x, double* values) const {
  std::fill(values, values + jac_rows_.size(), 0.0);
  for (const auto& t : con_)
    for (int k = 0; k < t.degree; ++k) values[t.jac[k]] += t.coef * ProductExcept(t.vars, t.degree, x, k, -1);
}

void PolynomialNlp::HessianValues(const double* x, double obj_factor, const double* lambda,
                                  double* values) const {
  std::fill(values, values + hess_rows_.size(), 0.0);
  auto add = [&](const Term& t, double w) {
    if (t.degree < 2 || w == 0.0) return;
    int p[6], q[6];
    PairsOf(t.degree, p, q);
    for (int k = 0; k < NumPairs(t.degree); ++k)
      values[t.hess[k]] += w * t.coef * t.hfac[k] * ProductExcept(t.vars, t.degree, x, p[k], q[k]);
  };
  for (const auto& t : obj_) add(t, obj_factor);
  if (lambda != nullptr)
    for (const auto& t : con_) add(t, lambda[t.row]);
}

Eigen::MatrixXd PolynomialNlp::DenseJacobian(const Eigen::VectorXd& x) const {
  std::vector<double> v(jac_rows_.size());
  JacobianValues(x.data(), v.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m_, n_);
  for (size_t k = 0; k < v.size(); ++k) J(jac_rows_[k], jac_cols_[k]) += v[k];
  return J;
}

Eigen::MatrixXd PolynomialNlp::DenseHessian(const Eigen::VectorXd& x, double obj_factor,
                                            const Eigen::VectorXd& lambda) const {
  std::vector<double> v(hess_rows_.size());
  HessianValues(x.data(), obj_factor, lambda.size() ? lambda.data() : nullptr, v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_, n_);
  for (size_t k = 0; k < v.size(); ++k) {
    H(hess_rows_[k], hess_cols_[k]) += v[k];
    if (hess_rows_[k] != hess_cols_[k]) H(hess_cols_[k], hess_rows_[k]) += v[k];
  }
  return H;
}

}  // namespace tausynth::synth
