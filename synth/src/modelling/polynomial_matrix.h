#pragma once
/// \file polynomial_matrix.h
/// Matrices whose entries are low-degree polynomials in the scalar decision variables x ∈ Rᴺ of
/// an NLP. They are the expressions from which the matrix inequalities of Theorem 1 (Eqs. 7, 8,
/// 19, 27) and of the bounded real lemma are assembled: with X = C Cᵀ (C a Cholesky factor of
/// variables) a term such as P B2 K is a polynomial of degree 3 in the entries of C and K.
///
/// Polynomials are kept in a canonical form (monomials sorted, like monomials merged), so that
/// two equal expressions compare equal and derivatives are exact.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::synth {

/// Largest total degree of a monomial. Theorem 1 in the variables of (27) needs 3 (P B2 K with
/// P = C Cᵀ); 4 leaves room for products of two Cholesky-factored variables.
inline constexpr int kMaxMonomialDegree = 4;

/// coef · x[vars[0]] · … · x[vars[degree−1]], vars sorted ascending (repeats allowed: x₃² has
/// vars = {3, 3}).
struct Monomial {
  double coef = 0.0;
  int degree = 0;
  std::array<int, kMaxMonomialDegree> vars{{-1, -1, -1, -1}};

  /// Value at x (x must hold every index in vars).
  double Evaluate(const double* x) const;
};

/// A sparse polynomial: a sum of monomials in canonical form.
class Polynomial {
 public:
  Polynomial() = default;
  /// The constant c (the zero polynomial when c == 0).
  explicit Polynomial(double c);
  /// The polynomial coef · x[var].
  static Polynomial Variable(int var, double coef = 1.0);

  const std::vector<Monomial>& monomials() const { return terms_; }
  bool IsZero() const { return terms_.empty(); }
  int Degree() const;
  double Evaluate(const double* x) const;
  double Evaluate(const Eigen::VectorXd& x) const { return Evaluate(x.data()); }

  Polynomial& operator+=(const Polynomial& o);
  Polynomial& operator-=(const Polynomial& o);
  Polynomial& operator*=(double c);
  /// Appends coef·x[vars...] without re-sorting; call Canonicalize() afterwards. For builders
  /// that add many terms to one entry.
  void AppendUnsorted(const Monomial& m) { terms_.push_back(m); }
  /// Sorts monomials and merges like terms; drops exact zeros.
  void Canonicalize();

  friend Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
  friend Polynomial operator-(Polynomial a, const Polynomial& b) { return a -= b; }
  friend Polynomial operator*(double c, Polynomial a) { return a *= c; }
  /// Product; throws std::invalid_argument if the degree would exceed kMaxMonomialDegree.
  friend Polynomial operator*(const Polynomial& a, const Polynomial& b);

 private:
  std::vector<Monomial> terms_;
};

/// A dense rows×cols matrix of Polynomials (row-major storage).
class PolyMatrix {
 public:
  PolyMatrix() = default;
  /// rows×cols zero matrix.
  PolyMatrix(int rows, int cols);
  /// The constant matrix M.
  static PolyMatrix Constant(const Eigen::MatrixXd& M);
  static PolyMatrix Identity(int n, double scale = 1.0);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  Polynomial& operator()(int i, int j) { return e_[static_cast<size_t>(i) * cols_ + j]; }
  const Polynomial& operator()(int i, int j) const { return e_[static_cast<size_t>(i) * cols_ + j]; }

  PolyMatrix Transpose() const;
  /// Value at x.
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& x) const;
  /// Largest degree of any entry (0 for a constant matrix).
  int Degree() const;

  PolyMatrix& operator+=(const PolyMatrix& o);
  PolyMatrix& operator-=(const PolyMatrix& o);
  PolyMatrix& operator*=(double c);
  friend PolyMatrix operator+(PolyMatrix a, const PolyMatrix& b) { return a += b; }
  friend PolyMatrix operator-(PolyMatrix a, const PolyMatrix& b) { return a -= b; }
  friend PolyMatrix operator-(PolyMatrix a) { return a *= -1.0; }
  friend PolyMatrix operator*(double c, PolyMatrix a) { return a *= c; }
  /// Products; sizes must agree (throws std::invalid_argument otherwise).
  friend PolyMatrix operator*(const PolyMatrix& a, const PolyMatrix& b);
  friend PolyMatrix operator*(const Eigen::MatrixXd& a, const PolyMatrix& b);
  friend PolyMatrix operator*(const PolyMatrix& a, const Eigen::MatrixXd& b);

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<Polynomial> e_;
};

/// Assembles a symmetric block matrix from its upper blocks. sizes[i] is the size of block row i;
/// upper[(i, j)] for i ≤ j is block (i, j) (sizes[i]×sizes[j]); blocks not given are zero; the
/// lower blocks are the transposes. Of a diagonal block only the upper triangle is used (the
/// caller passes a symmetric expression such as Aᵀ P + P A).
class SymmetricBlockBuilder {
 public:
  explicit SymmetricBlockBuilder(std::vector<int> sizes);
  /// Sets block (i, j), i ≤ j. Adds to what is there.
  void Add(int i, int j, const PolyMatrix& block);
  /// Multiplies block row and column i by d (a congruence with diag(…, d I, …)).
  void ScaleBlock(int i, double d);
  PolyMatrix Build() const;
  const std::vector<int>& sizes() const { return sizes_; }

 private:
  std::vector<int> sizes_;
  std::vector<double> scale_;
  std::vector<std::vector<PolyMatrix>> blocks_;  // upper blocks, empty = zero
};

}  // namespace tausynth::synth
