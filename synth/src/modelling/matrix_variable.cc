#include "modelling/matrix_variable.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"

namespace tausynth::synth {

std::string ToString(VariableKind k) {
  switch (k) {
    case VariableKind::kPositiveDefinite: return "positive_definite";
    case VariableKind::kSymmetric: return "symmetric";
    case VariableKind::kFull: return "full";
    case VariableKind::kLowerTriangular: return "lower_triangular";
    case VariableKind::kScalar: return "scalar";
  }
  return "unknown";
}

VariableKind VariableKindFromString(const std::string& s) {
  return roads::EnumFromString(s, {VariableKind::kPositiveDefinite, VariableKind::kSymmetric, VariableKind::kFull,
                         VariableKind::kLowerTriangular, VariableKind::kScalar}, ToString, "VariableKind");
}

VariableSet::VariableSet(double cholesky_delta) : delta_(cholesky_delta) {
  if (!(cholesky_delta > 0.0) || !std::isfinite(cholesky_delta))
    throw std::invalid_argument("VariableSet: cholesky_delta must be > 0 and finite");
}

MatrixVariable VariableSet::Add(const std::string& name, VariableKind kind, int rows, int cols,
                                int size) {
  if (rows < 0 || cols < 0) throw std::invalid_argument("VariableSet: negative size for " + name);
  MatrixVariable v{name, kind, rows, cols, this->size(), size};
  const double inf = std::numeric_limits<double>::infinity();
  lower_.resize(lower_.size() + size, -inf);
  upper_.resize(upper_.size() + size, inf);
  vars_.push_back(v);
  return v;
}

MatrixVariable VariableSet::AddPositiveDefinite(const std::string& name, int n) {
  if (n < 1) throw std::invalid_argument("VariableSet: positive-definite " + name + " needs n >= 1");
  MatrixVariable v = Add(name, VariableKind::kPositiveDefinite, n, n, n * (n + 1) / 2);
  for (int i = 0; i < n; ++i) lower_[v.offset + LowerIndex(i, i)] = delta_;
  return v;
}

MatrixVariable VariableSet::AddSymmetric(const std::string& name, int n) {
  return Add(name, VariableKind::kSymmetric, n, n, n * (n + 1) / 2);
}

MatrixVariable VariableSet::AddFull(const std::string& name, int rows, int cols) {
  return Add(name, VariableKind::kFull, rows, cols, rows * cols);
}

MatrixVariable VariableSet::AddLowerTriangular(const std::string& name, int n, double diag_lower) {
  MatrixVariable v = Add(name, VariableKind::kLowerTriangular, n, n, n * (n + 1) / 2);
  for (int i = 0; i < n; ++i) lower_[v.offset + LowerIndex(i, i)] = diag_lower;
  return v;
}

MatrixVariable VariableSet::AddScalar(const std::string& name, double lower, double upper) {
  if (!(lower <= upper)) throw std::invalid_argument("VariableSet: scalar " + name + " has lower > upper");
  MatrixVariable v = Add(name, VariableKind::kScalar, 1, 1, 1);
  lower_[v.offset] = lower;
  upper_[v.offset] = upper;
  return v;
}

PolyMatrix VariableSet::Factor(const MatrixVariable& v) const {
  if (v.kind != VariableKind::kPositiveDefinite && v.kind != VariableKind::kLowerTriangular)
    throw std::invalid_argument("VariableSet::Factor: " + v.name + " has no factor");
  PolyMatrix C(v.rows, v.rows);
  for (int i = 0; i < v.rows; ++i)
    for (int j = 0; j <= i; ++j) C(i, j) = Polynomial::Variable(v.offset + LowerIndex(i, j));
  return C;
}

PolyMatrix VariableSet::Expression(const MatrixVariable& v) const {
  switch (v.kind) {
    case VariableKind::kPositiveDefinite: {
      const PolyMatrix C = Factor(v);
      return C * C.Transpose();
    }
    case VariableKind::kLowerTriangular: return Factor(v);
    case VariableKind::kSymmetric: {
      PolyMatrix S(v.rows, v.rows);
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j <= i; ++j) {
          S(i, j) = Polynomial::Variable(v.offset + LowerIndex(i, j));
          S(j, i) = S(i, j);
        }
      return S;
    }
    case VariableKind::kFull: {
      PolyMatrix F(v.rows, v.cols);
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j < v.cols; ++j) F(i, j) = Polynomial::Variable(v.offset + i * v.cols + j);
      return F;
    }
    case VariableKind::kScalar: {
      PolyMatrix s(1, 1);
      s(0, 0) = Polynomial::Variable(v.offset);
      return s;
    }
  }
  return PolyMatrix();
}

Eigen::MatrixXd VariableSet::Value(const MatrixVariable& v, const Eigen::VectorXd& x) const {
  if (x.size() < v.offset + v.size) throw std::invalid_argument("VariableSet::Value: x too short");
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(v.rows, v.cols);
  switch (v.kind) {
    case VariableKind::kPositiveDefinite:
    case VariableKind::kLowerTriangular:
    case VariableKind::kSymmetric:
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j <= i; ++j) M(i, j) = x[v.offset + LowerIndex(i, j)];
      if (v.kind == VariableKind::kPositiveDefinite) return M * M.transpose();
      if (v.kind == VariableKind::kSymmetric) M.triangularView<Eigen::StrictlyUpper>() = M.transpose();
      return M;
    case VariableKind::kFull:
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j < v.cols; ++j) M(i, j) = x[v.offset + i * v.cols + j];
      return M;
    case VariableKind::kScalar: M(0, 0) = x[v.offset]; return M;
  }
  return M;
}

void VariableSet::SetValue(const MatrixVariable& v, const Eigen::MatrixXd& value,
                           Eigen::VectorXd* x) const {
  if (x->size() < v.offset + v.size) throw std::invalid_argument("VariableSet::SetValue: x too short");
  if (value.rows() != v.rows || value.cols() != v.cols)
    throw std::invalid_argument("VariableSet::SetValue: wrong size for " + v.name);
  switch (v.kind) {
    case VariableKind::kPositiveDefinite: {
      const Eigen::MatrixXd C = CholeskyFactor(value, delta_);
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j <= i; ++j) (*x)[v.offset + LowerIndex(i, j)] = C(i, j);
      return;
    }
    case VariableKind::kSymmetric:
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j <= i; ++j)
          (*x)[v.offset + LowerIndex(i, j)] = 0.5 * (value(i, j) + value(j, i));
      return;
    case VariableKind::kLowerTriangular:
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j <= i; ++j) (*x)[v.offset + LowerIndex(i, j)] = value(i, j);
      return;
    case VariableKind::kFull:
      for (int i = 0; i < v.rows; ++i)
        for (int j = 0; j < v.cols; ++j) (*x)[v.offset + i * v.cols + j] = value(i, j);
      return;
    case VariableKind::kScalar: (*x)[v.offset] = value(0, 0); return;
  }
}

Eigen::MatrixXd CholeskyFactor(const Eigen::MatrixXd& X, double delta) {
  if (X.rows() != X.cols()) throw std::invalid_argument("CholeskyFactor: X must be square");
  const Eigen::MatrixXd S = 0.5 * (X + X.transpose());
  const int n = static_cast<int>(S.rows());
  const double norm = S.cwiseAbs().maxCoeff();
  double shift = 0.0;
  for (int attempt = 0; attempt < 200; ++attempt) {
    Eigen::LLT<Eigen::MatrixXd> llt(S + shift * Eigen::MatrixXd::Identity(n, n));
    if (llt.info() == Eigen::Success) {
      Eigen::MatrixXd C = llt.matrixL();
      if (C.diagonal().minCoeff() >= delta) return C;
    }
    shift = (shift == 0.0) ? (delta * delta + 1e-12 * norm) : 2.0 * shift;
  }
  throw std::invalid_argument("CholeskyFactor: X could not be factored (non-finite entries?)");
}

}  // namespace tausynth::synth
