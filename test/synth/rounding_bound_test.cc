// The floating-point proof behind every certificate check (synth/src/bounded_matrix.h): the
// rounding bounds of the assembly enclose the exact result (checked in long double), the proof
// never accepts a matrix whose exact largest eigenvalue is 0 (integer rank-deficient matrices,
// exact in double), and it accepts well-conditioned definite matrices however badly their
// coordinates are scaled, which the former relative floor rejected.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "certificate/bounded_matrix.h"
#include "tausynth/synth/certificate.h"

namespace {

using Eigen::MatrixXd;
using tausynth::synth::BoundedMatrix;
using tausynth::synth::CertificateOptions;
using tausynth::synth::CheckNegativeDefinite;
using tausynth::synth::ProveNegativeDefinite;
using tausynth::synth::SpdInverseEnclosure;
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

MatrixXd Random(std::mt19937& rng, int r, int c, double scale_decades) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-scale_decades, scale_decades);
  MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = u(rng) * std::pow(10.0, e(rng));
  return M;
}

TEST(RoundingBound, ProductsSumsAndScalingsEncloseTheExactResult) {
  std::mt19937 rng(7);
  int checked = 0, expected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 9, k = 1 + trial % 13;
    expected += n * n;
    const MatrixXd A = Random(rng, n, k, 6), B = Random(rng, k, n, 6), C = Random(rng, n, n, 6);
    const double s = std::ldexp(1.0, trial % 7) * 1.1;
    // (A B + s C − Cᵀ) (A B)ᵀ, with cancellation: C close to A B in half of the trials.
    const MatrixXd Cc = trial % 2 ? MatrixXd(A * B + 1e-9 * C) : C;
    const BoundedMatrix AB = BoundedMatrix(A) * BoundedMatrix(B);
    const BoundedMatrix G = (AB + s * BoundedMatrix(Cc) - BoundedMatrix(MatrixXd(Cc.transpose()))) * AB.transpose();
    const LMat Al = A.cast<long double>(), Bl = B.cast<long double>(), Cl = Cc.cast<long double>();
    const LMat ABl = Al * Bl;
    const LMat Gl = (ABl + static_cast<long double>(s) * Cl - Cl.transpose()) * ABl.transpose();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        // long double (64-bit mantissa) is 2048 times finer than the bound's unit: its own error
        // is far inside the radius.
        const long double err = std::abs(static_cast<long double>(G.value()(i, j)) - Gl(i, j));
        EXPECT_LE(err, static_cast<long double>(G.radius()(i, j)) * 1.0001L + 1e-300L)
            << "trial " << trial << " entry " << i << "," << j;
        ++checked;
      }
  }
  EXPECT_EQ(checked, expected);
}

TEST(RoundingBound, InverseEnclosureHoldsAndFailsOpenWhenSingular) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 7;
    const MatrixXd M = Random(rng, n, n, 2);
    const MatrixXd S = M * M.transpose() + 1e-3 * MatrixXd::Identity(n, n);
    const BoundedMatrix X = SpdInverseEnclosure(BoundedMatrix(S));
    const LMat Xl = S.cast<long double>().inverse();
    ASSERT_TRUE(std::isfinite(X.radius()(0, 0)));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        EXPECT_LE(std::abs(static_cast<long double>(X.value()(i, j)) - Xl(i, j)), static_cast<long double>(X.radius()(i, j)))
            << "trial " << trial;
  }
  MatrixXd singular = MatrixXd::Ones(3, 3);
  EXPECT_FALSE(std::isfinite(SpdInverseEnclosure(BoundedMatrix(singular)).radius()(0, 0)));
}

TEST(RoundingBound, NeverProvesAMatrixWhoseExactLargestEigenvalueIsZero) {
  // G = −Vᵀ V with V integer r×n, r < n: G is exact in double and singular, λ_max(G) = 0. Some
  // of these have a computed λ_max below −1e-16 by round-off; none may be proven.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> entry(-40, 40);
  int computed_negative = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 12, r = 1 + (trial % (n - 1));
    MatrixXd V(r, n);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < n; ++j) V(i, j) = entry(rng);
    // Integer entries up to 40² · 12 < 2⁵³: the product is exact.
    const MatrixXd G = -(V.transpose() * V);
    double bound = 0.0;
    EXPECT_FALSE(ProveNegativeDefinite(BoundedMatrix(G), &bound)) << "trial " << trial;
    const CertificateOptions o;
    EXPECT_FALSE(CheckNegativeDefinite("G", G, o).passed);
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(G, Eigen::EigenvaluesOnly);
    computed_negative += es.eigenvalues().maxCoeff() < 0.0;
  }
  // The eigenvalue alone would have been fooled on some of them (not asserted: it depends on the
  // LAPACK-free Eigen solver's rounding), the proof on none.
  RecordProperty("computed_negative", computed_negative);
}

TEST(RoundingBound, ProvesBadlyScaledDefiniteMatricesTheRelativeFloorRejected) {
  // G = D (−I − 0.5 S) D with ‖S‖ ≤ 1 symmetric, D spanning 16 decades: λ_max(D⁻¹ G D⁻¹) ≤ −0.5,
  // while λ_max(G) / max|G_ij| is about 1e−16: below any relative floor.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 14;
    MatrixXd S = Random(rng, n, n, 0);
    S = 0.5 * (S + S.transpose());
    S /= S.norm();
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) d[i] = std::pow(10.0, -8.0 + 16.0 * i / (n - 1));
    const MatrixXd G = d.asDiagonal() * (-MatrixXd::Identity(n, n) - 0.5 * S) * d.asDiagonal();
    const auto c = CheckNegativeDefinite("G", G, CertificateOptions());
    EXPECT_TRUE(c.proven) << "trial " << trial << " bound " << c.rounding_bound;
    EXPECT_TRUE(c.passed);
    EXPECT_LT(c.max_eig_scaled, -0.4);
    EXPECT_GT(c.max_eig_relative, -1e-13) << "the former floor would have rejected it";
    EXPECT_LT(c.rounding_bound, 1e-12);
  }
}

// The congruence of the Lyapunov coordinates (certificate.h): Sᵀ G S ≺ 0 proves G ≺ 0 for any
// square S, so no S may make a singular or indefinite G pass, a singular S proves nothing, and
// a well-chosen S recovers a definite G that is thin along a direction no diagonal scaling
// reaches.
TEST(RoundingBound, CongruenceNeverProvesASingularOrIndefiniteMatrix) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> entry(-40, 40);
  const CertificateOptions o;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 10, r = 1 + (trial % (n - 1));
    MatrixXd V(r, n);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < n; ++j) V(i, j) = entry(rng);
    const MatrixXd singular = -(V.transpose() * V);  // exact, λ_max = 0
    MatrixXd indefinite = -MatrixXd::Identity(n, n);
    indefinite(n - 1, n - 1) = 1e-3;                   // one positive eigenvalue
    // S: random, the inverse Cholesky factor of a random SPD matrix (what the certificate
    // uses), and one that aligns with G's own eigenvectors.
    const MatrixXd R = Random(rng, n, n, 3);
    const MatrixXd spd = R * R.transpose() + 1e-3 * MatrixXd::Identity(n, n);
    const MatrixXd C = Eigen::LLT<MatrixXd>(spd).matrixL();
    const MatrixXd Ci = C.inverse().transpose();
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(singular);
    for (const MatrixXd& S : {R, Ci, MatrixXd(es.eigenvectors())}) {
      const auto a = tausynth::synth::CheckNegativeDefiniteBounded("singular", BoundedMatrix(singular), o, &S);
      const auto b = tausynth::synth::CheckNegativeDefiniteBounded("indefinite", BoundedMatrix(indefinite), o, &S);
      EXPECT_FALSE(a.passed) << "trial " << trial << " " << a.coordinates;
      EXPECT_FALSE(a.proven) << "trial " << trial;
      EXPECT_FALSE(b.passed) << "trial " << trial << " " << b.coordinates;
      EXPECT_FALSE(b.proven) << "trial " << trial;
    }
    // A singular S: Sᵀ G S is singular, so even a definite G is not proven through it.
    MatrixXd Ssing = R;
    Ssing.col(0) = Ssing.col(1);
    const MatrixXd Gneg = -MatrixXd::Identity(n, n) - 0.1 * (R * R.transpose()) / (R * R.transpose()).norm();
    const auto c = tausynth::synth::CheckNegativeDefiniteBounded("G", BoundedMatrix(Gneg), o, &Ssing);
    EXPECT_TRUE(c.passed) << "trial " << trial;                 // by the state test
    EXPECT_EQ(c.coordinates, "state") << "trial " << trial;     // not through the singular S
  }
  // Thin along a rotated direction: G = −Q diag(1, …, 1, 1e-12) Qᵀ with Q a random rotation.
  // Its Jacobi-scaled margin is ~1e-12; with S = Q diag(1, …, 1e6) the margin is ~1.
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 6;
    const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(Random(rng, n, n, 0)).householderQ();
    Eigen::VectorXd lam = Eigen::VectorXd::Ones(n);
    lam[n - 1] = 1e-12;
    const MatrixXd G = -(Q * lam.asDiagonal() * Q.transpose());
    Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
    s[n - 1] = 1e6;
    const MatrixXd S = Q * s.asDiagonal();
    CertificateOptions state_only;
    state_only.lyapunov_coordinates = false;
    const auto a = tausynth::synth::CheckNegativeDefiniteBounded("G", BoundedMatrix(G), state_only, &S);
    const auto b = tausynth::synth::CheckNegativeDefiniteBounded("G", BoundedMatrix(G), o, &S);
    EXPECT_FALSE(a.passed) << "trial " << trial;
    EXPECT_GT(a.max_eig_scaled, -1e-9) << "trial " << trial;
    EXPECT_TRUE(b.passed) << "trial " << trial;
    EXPECT_EQ(b.coordinates, "lyapunov");
    EXPECT_LT(b.max_eig_scaled, -0.5) << "trial " << trial;
  }
}

TEST(RoundingBound, ResolutionIsNearTheUnitRoundoff) {
  // A definite matrix with λ_max = −1e-12 in unit scale is proven; one with λ_max = +1e-12 is not.
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 4 + trial % 10;
    const MatrixXd M = Random(rng, n, n, 0);
    const Eigen::HouseholderQR<MatrixXd> qr(M);
    const MatrixXd Q = qr.householderQ();
    Eigen::VectorXd lam = -Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
    lam[0] = -1e-10;
    double bound = 0.0;
    EXPECT_TRUE(ProveNegativeDefinite(BoundedMatrix(MatrixXd(Q * lam.asDiagonal() * Q.transpose())), &bound))
        << "trial " << trial << " bound " << bound;
    lam[0] = +1e-10;
    EXPECT_FALSE(ProveNegativeDefinite(BoundedMatrix(MatrixXd(Q * lam.asDiagonal() * Q.transpose())), &bound));
  }
}

}  // namespace
