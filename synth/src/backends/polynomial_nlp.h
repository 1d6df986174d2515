#pragma once
/// \file polynomial_nlp.h
/// An NLP whose objective and constraints are polynomials of low degree in x:
///
///   min f(x)  subject to  g_lower ≤ g(x) ≤ g_upper,  x_lower ≤ x ≤ x_upper,
///
/// with exact first derivatives and exact Hessians of the Lagrangian. The sparsity structures of
/// the Jacobian and of the Hessian are built once, in the constructor; every evaluation then
/// walks a flat list of compiled monomials.

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "modelling/polynomial_matrix.h"

namespace tausynth::synth {

class PolynomialNlp {
 public:
  PolynomialNlp() = default;
  /// Preconditions (throws std::invalid_argument): bounds of size num_variables and of size
  /// constraints.size(), lower ≤ upper, every variable index < num_variables.
  PolynomialNlp(int num_variables, std::vector<double> x_lower, std::vector<double> x_upper,
                const Polynomial& objective, const std::vector<Polynomial>& constraints,
                std::vector<double> g_lower, std::vector<double> g_upper);

  int num_variables() const { return n_; }
  int num_constraints() const { return m_; }
  int jacobian_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  int hessian_nonzeros() const { return static_cast<int>(hess_rows_.size()); }
  const std::vector<double>& x_lower() const { return x_lower_; }
  const std::vector<double>& x_upper() const { return x_upper_; }
  const std::vector<double>& g_lower() const { return g_lower_; }
  const std::vector<double>& g_upper() const { return g_upper_; }
  /// Number of compiled monomials over the objective and all constraints.
  int num_monomials() const { return static_cast<int>(obj_.size() + con_.size()); }

  double Objective(const double* x) const;
  /// grad has num_variables entries.
  void ObjectiveGradient(const double* x, double* grad) const;
  /// g has num_constraints entries.
  void Constraints(const double* x, double* g) const;
  /// Triplet structure (row, column) of the constraint Jacobian.
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  void JacobianValues(const double* x, double* values) const;
  /// Triplet structure of the lower triangle (row ≥ col) of the Hessian of the Lagrangian.
  const std::vector<int>& hessian_rows() const { return hess_rows_; }
  const std::vector<int>& hessian_cols() const { return hess_cols_; }
  /// values = lower triangle of obj_factor ∇²f + Σ_i lambda[i] ∇²g_i.
  void HessianValues(const double* x, double obj_factor, const double* lambda,
                     double* values) const;

  /// Dense helpers (tests, diagnostics).
  Eigen::MatrixXd DenseJacobian(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd DenseHessian(const Eigen::VectorXd& x, double obj_factor,
                               const Eigen::VectorXd& lambda) const;

 private:
  struct Term {
    double coef;
    int degree;
    int row;  // constraint row, −1 for the objective
    int vars[kMaxMonomialDegree];
    int jac[kMaxMonomialDegree];  // index into the Jacobian values (constraints) per position
    int hess[6];                  // index into the Hessian values per position pair
    double hfac[6];               // 2 for a pair of equal variables, 1 otherwise
  };
  void Compile(Term* t);
  int JacIndex(int row, int var) const;
  int HessIndex(int i, int j) const;

  int n_ = 0, m_ = 0;
  std::vector<double> x_lower_, x_upper_, g_lower_, g_upper_;
  std::vector<Term> obj_, con_;
  std::vector<int> jac_rows_, jac_cols_, row_start_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<std::int64_t> hess_keys_;
};

}  // namespace tausynth::synth
