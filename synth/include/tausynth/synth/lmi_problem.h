#pragma once
/// \file lmi_problem.h
/// Matrix inequalities G_k(x) ≺ 0 over matrix variables, transcribed into one polynomial NLP.
///
/// Each inequality of size m becomes the m(m+1)/2 polynomial equalities
///
///   G_k(x) + t·I + S_k S_kᵀ = 0      (lower triangle),
///
/// with S_k a lower-triangular slack factor (diag(S_k) ≥ 0 by default) and t the margin, shared by all
/// inequalities: at a solution G_k = −t I − S_k S_kᵀ ≼ −t I, so t > 0 proves every G_k ≺ 0. The
/// objective is either −t (the most feasible point: the margin) or a user polynomial f (e.g. γ²)
/// subject to t ≥ t_min.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/matrix_variable.h"
#include "tausynth/synth/polynomial_matrix.h"
#include "tausynth/synth/polynomial_nlp.h"

namespace tausynth::synth {

class LmiProblem {
 public:
  /// cholesky_delta: lower bound on the diagonal of every Cholesky factor (> 0).
  explicit LmiProblem(double cholesky_delta = 1e-6);

  /// The variables; add them before Transcribe().
  VariableSet& variables() { return vars_; }
  const VariableSet& variables() const { return vars_; }

  /// Adds G(x) ≺ 0. G must be square (size ≥ 1); only its lower triangle is used.
  int AddInequality(const std::string& name, PolyMatrix G);
  /// Adds lower ≤ g(x) ≤ upper (e.g. a trace normalisation).
  void AddScalarConstraint(const std::string& name, Polynomial g, double lower, double upper);

  /// Objective −t (maximise the margin), t ∈ [margin_lower, margin_upper].
  void MaximizeMargin(double margin_lower = -std::numeric_limits<double>::infinity(),
                      double margin_upper = std::numeric_limits<double>::infinity());
  /// Objective f(x) subject to t ≥ t_min.
  void Minimize(Polynomial f, double t_min);

  /// Lower bound on diag(S_k) of every slack factor: 0 (default) removes the sign symmetry of
  /// the columns of S_k; −∞ leaves the diagonal free. Call before Transcribe().
  void set_slack_diagonal_lower(double v) { slack_diag_lower_ = v; }

  /// Adds the margin and the slack factors and builds the NLP. Call once, after all variables,
  /// inequalities and the objective.
  void Transcribe();
  bool transcribed() const { return transcribed_; }
  const PolynomialNlp& nlp() const { return nlp_; }

  int num_inequalities() const { return static_cast<int>(ineq_.size()); }
  const std::string& inequality_name(int k) const { return ineq_[k].name; }
  const PolyMatrix& inequality(int k) const { return ineq_[k].G; }
  /// G_k at x.
  Eigen::MatrixXd InequalityValue(int k, const Eigen::VectorXd& x) const;
  const MatrixVariable& margin_variable() const { return t_; }
  double Margin(const Eigen::VectorXd& x) const { return x[t_.offset]; }
  /// min_k(−λ_max(G_k(x))): the margin the blocks have at x, whatever t and the slacks are. It
  /// is ≥ Margin(x) wherever the equalities G_k + tI + S_k S_kᵀ = 0 hold.
  double BlockMargin(const Eigen::VectorXd& x) const;
  /// max over k of max |entry of G_k(x)|: the size of the blocks, for a relative margin.
  double BlockScale(const Eigen::VectorXd& x) const;

  /// Completes a start: with the modelling variables set in *x, sets t to
  /// min_k(−λ_max(G_k)) − pad (clipped to its bounds) and every S_k to the Cholesky factor of
  /// −G_k − t I, so that the equalities hold exactly whenever t was not clipped. pad ≥ 0 is
  /// relative: pad · (1 + |min_k λ_max(G_k)|).
  void CompleteStart(Eigen::VectorXd* x, double pad = 0.05) const;
  /// Sets the margin to t and every S_k to the Cholesky factor of −G_k − t I (a tiny floor on
  /// the diagonal where that is not positive definite), leaving the other variables as they are.
  void SetMarginAndSlacks(double t, Eigen::VectorXd* x) const;

  /// The scalar constraints lower ≤ g(x) ≤ upper.
  int num_scalar_constraints() const { return static_cast<int>(scalar_.size()); }
  const Polynomial& scalar_constraint(int i) const { return scalar_.at(i).g; }
  double scalar_lower(int i) const { return scalar_.at(i).lower; }
  double scalar_upper(int i) const { return scalar_.at(i).upper; }
  /// True for the objective −t; false for Minimize(f, t_min).
  bool maximizes_margin() const { return maximize_margin_; }
  /// f of Minimize (zero polynomial in max-margin mode).
  const Polynomial& objective() const { return objective_; }
  /// Bounds of the margin t (t_min in min mode).
  double margin_lower() const { return t_lower_; }
  double margin_upper() const { return t_upper_; }

 private:
  struct Inequality {
    std::string name;
    PolyMatrix G;
    MatrixVariable S;
  };
  struct ScalarConstraint {
    std::string name;
    Polynomial g;
    double lower, upper;
  };
  VariableSet vars_;
  std::vector<Inequality> ineq_;
  std::vector<ScalarConstraint> scalar_;
  bool maximize_margin_ = true;
  double t_lower_ = -std::numeric_limits<double>::infinity();
  double t_upper_ = std::numeric_limits<double>::infinity();
  Polynomial objective_;
  MatrixVariable t_;
  bool transcribed_ = false;
  double slack_diag_lower_ = 0.0;
  PolynomialNlp nlp_;
};

}  // namespace tausynth::synth
