// Property tests of the Cholesky parameterisation X = C Cᵀ.
#include <random>

#include <gtest/gtest.h>

#include "modelling/matrix_variable.h"

namespace tausynth::synth {
namespace {

TEST(MatrixVariable, CholeskyProductIsPositiveDefiniteWhenDiagonalAtLeastDelta) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 6;
    const double delta = 1e-3;
    VariableSet v(delta);
    const auto X = v.AddPositiveDefinite("X", n);
    Eigen::VectorXd x(v.size());
    for (int i = 0; i < x.size(); ++i) x[i] = 5.0 * N(rng);
    for (int i = 0; i < n; ++i) x[X.offset + LowerIndex(i, i)] = delta + U(rng);  // feasible for the bound
    for (int i = 0; i < v.size(); ++i) ASSERT_GE(x[i], v.lower_bounds()[i]);
    const Eigen::MatrixXd M = v.Value(X, x);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * (1 + M.norm()));
    Eigen::LLT<Eigen::MatrixXd> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success);
    // det(C Cᵀ) = Π C_ii² ≥ δ^{2n} > 0.
    double det = 1.0;
    for (int i = 0; i < n; ++i) det *= x[X.offset + LowerIndex(i, i)] * x[X.offset + LowerIndex(i, i)];
    EXPECT_NEAR(M.determinant(), det, 1e-8 * std::max(1.0, det) * std::pow(1 + M.norm(), n));
    // The expression evaluates to the same matrix.
    EXPECT_LT((v.Expression(X).Evaluate(x) - M).norm(), 1e-12 * (1 + M.norm()));
  }
}

TEST(MatrixVariable, FactorRoundTrip) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 7;
    Eigen::MatrixXd G(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) G(i, j) = N(rng);
    const Eigen::MatrixXd X = G * G.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    VariableSet v(1e-9);
    const auto var = v.AddPositiveDefinite("X", n);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(v.size());
    v.SetValue(var, X, &x);
    EXPECT_LT((v.Value(var, x) - X).norm(), 1e-10 * X.norm());
    const Eigen::MatrixXd C = CholeskyFactor(X, 1e-9);
    EXPECT_TRUE(C.isLowerTriangular());
    EXPECT_GE(C.diagonal().minCoeff(), 1e-9);
  }
}

TEST(MatrixVariable, IndefiniteInputIsShiftedToAValidFactor) {
  Eigen::MatrixXd X(2, 2);
  X << 1.0, 0.0, 0.0, -1.0;
  const Eigen::MatrixXd C = CholeskyFactor(X, 1e-3);
  EXPECT_GE(C.diagonal().minCoeff(), 1e-3);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(C * C.transpose()).info(), Eigen::Success);
}

TEST(MatrixVariable, KindNamesRoundTrip) {
  for (auto k : {VariableKind::kPositiveDefinite, VariableKind::kSymmetric, VariableKind::kFull,
                 VariableKind::kLowerTriangular, VariableKind::kScalar})
    EXPECT_EQ(VariableKindFromString(ToString(k)), k);
  EXPECT_THROW(VariableKindFromString("nope"), std::invalid_argument);
  EXPECT_THROW(VariableSet(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
