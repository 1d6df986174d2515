#include "modelling/polynomial_matrix.h"

#include <algorithm>
#include <stdexcept>

namespace tausynth::synth {
namespace {

bool VarsLess(const Monomial& a, const Monomial& b) {
  if (a.degree != b.degree) return a.degree < b.degree;
  for (int k = 0; k < a.degree; ++k)
    if (a.vars[k] != b.vars[k]) return a.vars[k] < b.vars[k];
  return false;
}
bool VarsEqual(const Monomial& a, const Monomial& b) {
  if (a.degree != b.degree) return false;
  for (int k = 0; k < a.degree; ++k)
    if (a.vars[k] != b.vars[k]) return false;
  return true;
}

Monomial Multiply(const Monomial& a, const Monomial& b) {
  if (a.degree + b.degree > kMaxMonomialDegree)
    throw std::invalid_argument("Polynomial product: degree exceeds kMaxMonomialDegree");
  Monomial r;
  r.coef = a.coef * b.coef;
  r.degree = a.degree + b.degree;
  // Merge two sorted lists.
  int i = 0, j = 0, k = 0;
  while (i < a.degree || j < b.degree) {
    if (j >= b.degree || (i < a.degree && a.vars[i] <= b.vars[j]))
      r.vars[k++] = a.vars[i++];
    else
      r.vars[k++] = b.vars[j++];
  }
  return r;
}

// Appends all products of a's and b's monomials to out (unsorted).
void AppendProduct(const Polynomial& a, const Polynomial& b, Polynomial* out) {
  for (const auto& ma : a.monomials())
    for (const auto& mb : b.monomials()) out->AppendUnsorted(Multiply(ma, mb));
}

}  // namespace

double Monomial::Evaluate(const double* x) const {
  double v = coef;
  for (int k = 0; k < degree; ++k) v *= x[vars[k]];
  return v;
}

Polynomial::Polynomial(double c) {
  if (c != 0.0) {
    Monomial m;
    m.coef = c;
    terms_.push_back(m);
  }
}

Polynomial Polynomial::Variable(int var, double coef) {
  if (var < 0) throw std::invalid_argument("Polynomial::Variable: negative index");
  Polynomial p;
  if (coef != 0.0) {
    Monomial m;
    m.coef = coef;
    m.degree = 1;
    m.vars[0] = var;
    p.terms_.push_back(m);
  }
  return p;
}

int Polynomial::Degree() const {
  int d = 0;
  for (const auto& m : terms_) d = std::max(d, m.degree);
  return d;
}

double Polynomial::Evaluate(const double* x) const {
  double v = 0.0;
  for (const auto& m : terms_) v += m.Evaluate(x);
  return v;
}

void Polynomial::Canonicalize() {
  if (terms_.empty()) return;
  std::sort(terms_.begin(), terms_.end(), VarsLess);
  size_t w = 0;
  for (size_t r = 0; r < terms_.size(); ++r) {
    if (w > 0 && VarsEqual(terms_[w - 1], terms_[r])) {
      terms_[w - 1].coef += terms_[r].coef;
    } else {
      terms_[w++] = terms_[r];
    }
  }
  terms_.resize(w);
  terms_.erase(std::remove_if(terms_.begin(), terms_.end(),
                              [](const Monomial& m) { return m.coef == 0.0; }),
               terms_.end());
}

Polynomial& Polynomial::operator+=(const Polynomial& o) {
  if (o.terms_.empty()) return *this;
  terms_.insert(terms_.end(), o.terms_.begin(), o.terms_.end());
  Canonicalize();
  return *this;
}

Polynomial& Polynomial::operator-=(const Polynomial& o) {
  if (o.terms_.empty()) return *this;
  for (auto m : o.terms_) {
    m.coef = -m.coef;
    terms_.push_back(m);
  }
  Canonicalize();
  return *this;
}

Polynomial& Polynomial::operator*=(double c) {
  if (c == 0.0) {
    terms_.clear();
  } else {
    for (auto& m : terms_) m.coef *= c;
  }
  return *this;
}

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  Polynomial r;
  AppendProduct(a, b, &r);
  r.Canonicalize();
  return r;
}

// ---------------------------------------------------------------------------------------------

PolyMatrix::PolyMatrix(int rows, int cols)
    : rows_(rows), cols_(cols), e_(static_cast<size_t>(rows) * cols) {
  if (rows < 0 || cols < 0) throw std::invalid_argument("PolyMatrix: negative size");
}

PolyMatrix PolyMatrix::Constant(const Eigen::MatrixXd& M) {
  PolyMatrix r(static_cast<int>(M.rows()), static_cast<int>(M.cols()));
  for (int i = 0; i < r.rows_; ++i)
    for (int j = 0; j < r.cols_; ++j) r(i, j) = Polynomial(M(i, j));
  return r;
}

PolyMatrix PolyMatrix::Identity(int n, double scale) {
  PolyMatrix r(n, n);
  for (int i = 0; i < n; ++i) r(i, i) = Polynomial(scale);
  return r;
}

PolyMatrix PolyMatrix::Transpose() const {
  PolyMatrix r(cols_, rows_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) r(j, i) = (*this)(i, j);
  return r;
}

Eigen::MatrixXd PolyMatrix::Evaluate(const Eigen::VectorXd& x) const {
  Eigen::MatrixXd M(rows_, cols_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) M(i, j) = (*this)(i, j).Evaluate(x.data());
  return M;
}

int PolyMatrix::Degree() const {
  int d = 0;
  for (const auto& p : e_) d = std::max(d, p.Degree());
  return d;
}

PolyMatrix& PolyMatrix::operator+=(const PolyMatrix& o) {
  if (o.rows_ != rows_ || o.cols_ != cols_) throw std::invalid_argument("PolyMatrix +: sizes");
  for (size_t k = 0; k < e_.size(); ++k) e_[k] += o.e_[k];
  return *this;
}

PolyMatrix& PolyMatrix::operator-=(const PolyMatrix& o) {
  if (o.rows_ != rows_ || o.cols_ != cols_) throw std::invalid_argument("PolyMatrix -: sizes");
  for (size_t k = 0; k < e_.size(); ++k) e_[k] -= o.e_[k];
  return *this;
}

PolyMatrix& PolyMatrix::operator*=(double c) {
  for (auto& p : e_) p *= c;
  return *this;
}

PolyMatrix operator*(const PolyMatrix& a, const PolyMatrix& b) {
  if (a.cols() != b.rows()) throw std::invalid_argument("PolyMatrix *: inner sizes differ");
  PolyMatrix r(a.rows(), b.cols());
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j) {
      Polynomial& out = r(i, j);
      for (int k = 0; k < a.cols(); ++k) AppendProduct(a(i, k), b(k, j), &out);
      out.Canonicalize();
    }
  return r;
}

PolyMatrix operator*(const Eigen::MatrixXd& a, const PolyMatrix& b) {
  if (a.cols() != b.rows()) throw std::invalid_argument("Matrix * PolyMatrix: inner sizes differ");
  PolyMatrix r(static_cast<int>(a.rows()), b.cols());
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j) {
      Polynomial& out = r(i, j);
      for (int k = 0; k < a.cols(); ++k) {
        const double c = a(i, k);
        if (c == 0.0) continue;
        for (auto m : b(k, j).monomials()) {
          m.coef *= c;
          out.AppendUnsorted(m);
        }
      }
      out.Canonicalize();
    }
  return r;
}

PolyMatrix operator*(const PolyMatrix& a, const Eigen::MatrixXd& b) {
  if (a.cols() != b.rows()) throw std::invalid_argument("PolyMatrix * Matrix: inner sizes differ");
  PolyMatrix r(a.rows(), static_cast<int>(b.cols()));
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j) {
      Polynomial& out = r(i, j);
      for (int k = 0; k < a.cols(); ++k) {
        const double c = b(k, j);
        if (c == 0.0) continue;
        for (auto m : a(i, k).monomials()) {
          m.coef *= c;
          out.AppendUnsorted(m);
        }
      }
      out.Canonicalize();
    }
  return r;
}

// ---------------------------------------------------------------------------------------------

SymmetricBlockBuilder::SymmetricBlockBuilder(std::vector<int> sizes)
    : sizes_(std::move(sizes)), scale_(sizes_.size(), 1.0),
      blocks_(sizes_.size(), std::vector<PolyMatrix>(sizes_.size())) {
  for (int s : sizes_)
    if (s < 0) throw std::invalid_argument("SymmetricBlockBuilder: negative block size");
}

void SymmetricBlockBuilder::Add(int i, int j, const PolyMatrix& block) {
  const int nb = static_cast<int>(sizes_.size());
  if (i < 0 || j < i || j >= nb) throw std::invalid_argument("SymmetricBlockBuilder::Add: need i <= j");
  if (block.rows() != sizes_[i] || block.cols() != sizes_[j])
    throw std::invalid_argument("SymmetricBlockBuilder::Add: block (" + std::to_string(i) + "," +
                                std::to_string(j) + ") has the wrong size");
  if (blocks_[i][j].rows() == 0 && blocks_[i][j].cols() == 0)
    blocks_[i][j] = block;
  else
    blocks_[i][j] += block;
}

void SymmetricBlockBuilder::ScaleBlock(int i, double d) { scale_.at(i) *= d; }

PolyMatrix SymmetricBlockBuilder::Build() const {
  const int nb = static_cast<int>(sizes_.size());
  std::vector<int> off(nb + 1, 0);
  for (int b = 0; b < nb; ++b) off[b + 1] = off[b] + sizes_[b];
  PolyMatrix G(off[nb], off[nb]);
  for (int bi = 0; bi < nb; ++bi)
    for (int bj = bi; bj < nb; ++bj) {
      const PolyMatrix& B = blocks_[bi][bj];
      if (B.rows() == 0 || B.cols() == 0) continue;
      const double s = scale_[bi] * scale_[bj];
      for (int i = 0; i < B.rows(); ++i)
        for (int j = 0; j < B.cols(); ++j) {
          Polynomial v = B(i, j);
          v *= s;
          if (bi == bj && j < i) continue;  // take the upper triangle of diagonal blocks
          G(off[bi] + i, off[bj] + j) = v;
          G(off[bj] + j, off[bi] + i) = v;
        }
    }
  return G;
}

}  // namespace tausynth::synth
