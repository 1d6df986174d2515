#pragma once
/// The modelling layer: matrix inequalities G_k(x) ≺ 0 over matrix variables (matrix_variable.h),
/// scalar constraints, one shared margin t and an objective. It says what is to be solved, not
/// how: a backend (lmi_backend.h) solves it.
///
/// The problem is always read as
///
///   max margin:  max t       s.t. G_k(x) ≼ −t I (every k), lower ≤ g(x) ≤ upper,
///   min mode:    min f(x)    s.t. G_k(x) ≼ −t_min I, …
///
/// so t > 0 at a point proves every G_k ≺ 0 there. How a backend represents the inequalities
/// (log-barrier terms, or the slack-factor equalities G_k + t I + S_k S_kᵀ = 0 of the Ipopt
/// backend) is its own business; a point x of the problem holds the modelling variables and t.
///
/// Bilinear problems (Theorem 1 with K free) declare two groups of variables such that every
/// block is affine in the others when either group is held fixed (SetAlternationGroups); the
/// alternation backend solves them by alternating the two convex halves.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "modelling/matrix_variable.h"
#include "modelling/polynomial_matrix.h"

namespace tausynth::synth {

class LmiProblem {
 public:
  /// cholesky_delta: lower bound on the diagonal of every Cholesky-factored variable (> 0).
  explicit LmiProblem(double cholesky_delta = 1e-6);

  /// The variables; add them before Finalize().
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

  /// Declares that the symmetric variable v must be positive definite, which the problem also
  /// states as one of its inequalities (−v ≺ 0, sharing the margin). A backend may instead
  /// parameterise v = C Cᵀ with diag(C) ≥ δ (the Ipopt backend's formulation); the problem itself
  /// is the same whichever backend solves it. Call before Finalize().
  void DeclarePositiveDefinite(const MatrixVariable& v);
  const std::vector<MatrixVariable>& positive_definite() const { return positive_definite_; }

  /// A hint for slack-factor formulations: this problem converges better with the slack
  /// factors' diagonals free (the BRL in (L, V), measured ~10× fewer Ipopt iterations) than
  /// bounded at 0 (better for Theorem 1, ipopt backend options).
  void PreferFreeSlackDiagonals() { free_slack_diagonals_ = true; }
  bool prefers_free_slack_diagonals() const { return free_slack_diagonals_; }

  /// Declares the problem bilinear in (first, second): every block and constraint is affine in
  /// the remaining variables when the variables of either group are fixed. Call before Finalize().
  void SetAlternationGroups(std::vector<MatrixVariable> first, std::vector<MatrixVariable> second);
  bool has_alternation_groups() const { return !groups_[0].empty(); }
  /// Group h (0 or 1): the variables fixed in that half of the alternation.
  const std::vector<MatrixVariable>& alternation_group(int h) const { return groups_.at(h); }

  /// Adds the margin variable t and freezes the problem. Call once, after all variables,
  /// inequalities and the objective.
  void Finalize();
  bool finalized() const { return finalized_; }

  int num_inequalities() const { return static_cast<int>(ineq_.size()); }
  const std::string& inequality_name(int k) const { return ineq_[k].name; }
  const PolyMatrix& inequality(int k) const { return ineq_[k].G; }
  /// G_k at x.
  Eigen::MatrixXd InequalityValue(int k, const Eigen::VectorXd& x) const;
  const MatrixVariable& margin_variable() const { return t_; }
  double Margin(const Eigen::VectorXd& x) const { return x[t_.offset]; }
  /// min_k(−λ_max(G_k(x))): the margin the blocks have at x, whatever t is.
  double BlockMargin(const Eigen::VectorXd& x) const;
  /// max over k of max |entry of G_k(x)|: the size of the blocks, for a relative margin.
  double BlockScale(const Eigen::VectorXd& x) const;

  /// Completes a start: with the modelling variables set in *x, sets t to
  /// min_k(−λ_max(G_k)) − pad · (1 + |min_k λ_max(G_k)|) (pad ≥ 0), clipped to its bounds.
  void CompleteStart(Eigen::VectorXd* x, double pad = 0.05) const;

  /// The scalar constraints lower ≤ g(x) ≤ upper.
  int num_scalar_constraints() const { return static_cast<int>(scalar_.size()); }
  const std::string& scalar_constraint_name(int i) const { return scalar_.at(i).name; }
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
  };
  struct ScalarConstraint {
    std::string name;
    Polynomial g;
    double lower, upper;
  };
  VariableSet vars_;
  std::vector<Inequality> ineq_;
  std::vector<ScalarConstraint> scalar_;
  std::array<std::vector<MatrixVariable>, 2> groups_;
  std::vector<MatrixVariable> positive_definite_;
  bool free_slack_diagonals_ = false;
  bool maximize_margin_ = true;
  double t_lower_ = -std::numeric_limits<double>::infinity();
  double t_upper_ = std::numeric_limits<double>::infinity();
  Polynomial objective_;
  MatrixVariable t_;
  bool finalized_ = false;
};

}  // namespace tausynth::synth
