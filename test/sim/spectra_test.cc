// The dense eigenvalue and SVD kernels (spectra.h), each checked by the identity that defines it
// on seeded random matrices of several sizes: residuals of the decompositions, the trace and
// determinant for eigenvalues, det(P − λQ) = 0 for the pencil.

#include "tausynth/sim/spectra.h"

#include <complex>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace tausynth::sim {
namespace {

using Cd = std::complex<double>;

Eigen::MatrixXd Random(int r, int c, std::mt19937* g) {
  std::normal_distribution<double> d(0.0, 1.0);
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = d(*g);
  return M;
}

TEST(Spectra, EigenvaluesMatchTraceAndDeterminant) {
  std::mt19937 g(7);
  for (int n : {1, 2, 5, 9, 16}) {
    const Eigen::MatrixXd A = Random(n, n, &g);
    const Eigen::VectorXcd l = Eigenvalues(A);
    ASSERT_EQ(l.size(), n);
    const double scale = 1.0 + A.norm();
    EXPECT_NEAR(l.sum().real(), A.trace(), 1e-10 * scale * n);
    EXPECT_NEAR(l.sum().imag(), 0.0, 1e-10 * scale * n);
    const Cd det = l.prod();
    EXPECT_NEAR(det.real(), A.determinant(), 1e-8 * std::pow(scale, n));
    // Each eigenvalue makes A − λI singular.
    for (int i = 0; i < n; ++i) {
      const Eigen::MatrixXcd M = A.cast<Cd>() - l(i) * Eigen::MatrixXcd::Identity(n, n);
      EXPECT_LT(SingularValues(M)(n - 1), 1e-9 * scale) << "n = " << n << ", eigenvalue " << i;
    }
    EXPECT_NEAR(SpectralRadius(A), l.cwiseAbs().maxCoeff(), 0.0);
    // The complex solver agrees with the real one on a real matrix, as a set.
    const Eigen::VectorXcd lc = Eigenvalues(Eigen::MatrixXcd(A.cast<Cd>()));
    for (int i = 0; i < n; ++i) EXPECT_LT((lc.array() - l(i)).abs().minCoeff(), 1e-8 * scale);
  }
  EXPECT_EQ(Eigenvalues(Eigen::MatrixXd(0, 0)).size(), 0);
  EXPECT_EQ(SpectralRadius(Eigen::MatrixXd(0, 0)), 0.0);
}

TEST(Spectra, PencilEigenvaluesMakeThePencilSingular) {
  std::mt19937 g(11);
  for (int n : {2, 4, 8}) {
    const Eigen::MatrixXd P = Random(n, n, &g), Q = Random(n, n, &g);
    const PencilEigenvalues pe = GeneralizedEigenvalues(P, Q);
    ASSERT_EQ(pe.alphas.size(), n);
    for (int i = 0; i < n; ++i) {
      ASSERT_GT(std::abs(pe.betas(i)), 1e-12);
      const Cd lambda = pe.alphas(i) / pe.betas(i);
      const Eigen::MatrixXcd M = P.cast<Cd>() - lambda * Q.cast<Cd>();
      EXPECT_LT(SingularValues(M)(n - 1), 1e-9 * (P.norm() + std::abs(lambda) * Q.norm()));
    }
  }
}

TEST(Spectra, SymmetricDecompositionReconstructsTheMatrix) {
  std::mt19937 g(3);
  for (int n : {1, 3, 10}) {
    const Eigen::MatrixXd R = Random(n, n, &g), S = R + R.transpose();
    const SymmetricEigen e = SymmetricEigendecomposition(S);
    ASSERT_TRUE(e.ok);
    EXPECT_LT((e.vectors * e.values.asDiagonal() * e.vectors.transpose() - S).norm(), 1e-12 * S.norm() * n);
    EXPECT_LT((e.vectors.transpose() * e.vectors - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-12 * n);
    for (int i = 1; i < n; ++i) EXPECT_LE(e.values(i - 1), e.values(i));
    EXPECT_LT((SymmetricEigenvalues(S) - e.values).norm(), 1e-12 * S.norm());
  }
}

TEST(Spectra, SingularValueDecompositionsReconstructTheMatrix) {
  std::mt19937 g(5);
  for (auto [r, c] : {std::pair{3, 3}, std::pair{2, 5}, std::pair{6, 4}}) {
    const Eigen::MatrixXcd M = Random(r, c, &g).cast<Cd>() + Cd(0.0, 1.0) * Random(r, c, &g).cast<Cd>();
    const ComplexSvd svd = FullSvd(M);
    const int k = std::min(r, c);
    ASSERT_EQ(svd.s.size(), k);
    Eigen::MatrixXcd S = Eigen::MatrixXcd::Zero(r, c);
    for (int i = 0; i < k; ++i) S(i, i) = svd.s(i);
    EXPECT_LT((svd.U * S * svd.V.adjoint() - M).norm(), 1e-12 * M.norm() * k);
    EXPECT_LT((SingularValues(M) - svd.s).norm(), 1e-12 * M.norm());
    for (int i = 1; i < k; ++i) EXPECT_GE(svd.s(i - 1), svd.s(i));
    // The largest singular value of a real matrix is its spectral norm: ‖M x‖ ≤ σ_max ‖x‖.
    const Eigen::MatrixXd Mr = M.real();
    const double smax = SingularValues(Mr)(0);
    EXPECT_NEAR(smax * smax, SymmetricEigenvalues(Mr.transpose() * Mr).maxCoeff(), 1e-10 * smax * smax);
  }
}

}  // namespace
}  // namespace tausynth::sim
