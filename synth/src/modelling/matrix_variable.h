#pragma once
/// \file matrix_variable.h
/// Matrix-valued decision variables of an NLP, laid out in one flat vector x.
///
/// A positive-definite variable is X = C Cᵀ with C lower-triangular and diag(C) ≥ δ > 0 (a
/// simple bound handed to Ipopt), so X ≻ 0 holds at every iterate without a constraint. Free
/// symmetric and full matrices and scalars stay as they are.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "modelling/polynomial_matrix.h"

namespace tausynth::synth {

/// The kind of a matrix variable.
enum class VariableKind {
  kPositiveDefinite,  ///< X = C Cᵀ, C lower-triangular, diag(C) ≥ δ; n(n+1)/2 scalars
  kSymmetric,         ///< free symmetric; n(n+1)/2 scalars
  kFull,              ///< free rows×cols; rows·cols scalars
  kLowerTriangular,   ///< free lower-triangular S (the slack factors); n(n+1)/2 scalars
  kScalar,            ///< one scalar, with optional bounds
};
std::string ToString(VariableKind k);
/// Throws std::invalid_argument for an unknown name.
VariableKind VariableKindFromString(const std::string& s);

/// A handle to a block of x. Lower-triangular and symmetric storage is row by row:
/// (0,0), (1,0), (1,1), (2,0), …
struct MatrixVariable {
  std::string name;
  VariableKind kind = VariableKind::kScalar;
  int rows = 0;
  int cols = 0;
  int offset = 0;  ///< index of the first scalar in x
  int size = 0;    ///< number of scalars
};

/// Index of entry (i, j), i ≥ j, of an n×n lower triangle stored row by row.
inline int LowerIndex(int i, int j) { return i * (i + 1) / 2 + j; }

/// The variables of one NLP, their bounds and their expressions.
class VariableSet {
 public:
  /// delta: lower bound on the diagonal of every Cholesky factor (> 0).
  explicit VariableSet(double cholesky_delta = 1e-6);

  /// X = C Cᵀ ≻ 0 of size n (n ≥ 1).
  MatrixVariable AddPositiveDefinite(const std::string& name, int n);
  MatrixVariable AddSymmetric(const std::string& name, int n);
  MatrixVariable AddFull(const std::string& name, int rows, int cols);
  /// S lower-triangular with diag(S) ≥ diag_lower (−∞ for a free diagonal).
  MatrixVariable AddLowerTriangular(const std::string& name, int n,
                                    double diag_lower = -std::numeric_limits<double>::infinity());
  /// A scalar in [lower, upper] (±infinity allowed).
  MatrixVariable AddScalar(const std::string& name, double lower, double upper);

  /// The expression of the variable: C Cᵀ (degree 2) for kPositiveDefinite, the entries
  /// themselves (degree 1) otherwise; kLowerTriangular gives S itself, a 1×1 for kScalar.
  PolyMatrix Expression(const MatrixVariable& v) const;
  /// The factor C of a kPositiveDefinite variable (or S of a kLowerTriangular one).
  PolyMatrix Factor(const MatrixVariable& v) const;

  /// The matrix value of v at x (C Cᵀ for kPositiveDefinite).
  Eigen::MatrixXd Value(const MatrixVariable& v, const Eigen::VectorXd& x) const;
  /// Writes a value into x: for kPositiveDefinite, the Cholesky factor of value (symmetrised,
  /// shifted if needed so that the factor exists and its diagonal is ≥ δ); for kSymmetric the
  /// lower triangle of (value + valueᵀ)/2; for kLowerTriangular the lower triangle of value.
  void SetValue(const MatrixVariable& v, const Eigen::MatrixXd& value, Eigen::VectorXd* x) const;

  int size() const { return static_cast<int>(lower_.size()); }
  double cholesky_delta() const { return delta_; }
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }
  const std::vector<MatrixVariable>& variables() const { return vars_; }

 private:
  MatrixVariable Add(const std::string& name, VariableKind kind, int rows, int cols, int size);
  double delta_;
  std::vector<double> lower_, upper_;
  std::vector<MatrixVariable> vars_;
};

/// The lower-triangular factor C of a symmetric positive-definite X (X = C Cᵀ) with diag(C) ≥
/// delta. If X is not positive definite enough for that, X + s I is factored with the smallest
/// s of the form 2^k · (delta² + 1e-12 ‖X‖) that works (s = 0 when X itself works).
Eigen::MatrixXd CholeskyFactor(const Eigen::MatrixXd& X, double delta);

}  // namespace tausynth::synth
