// Exact derivatives of the transcribed NLP against central finite differences, for every
// constraint (Jacobian) and for the Hessian of the Lagrangian with random multipliers.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "backends/ipopt_backend.h"
#include "modelling/lmi_problem.h"
#include "backends/polynomial_nlp.h"

namespace tausynth::synth {
namespace {

// A Theorem-1-like problem: P = C Cᵀ, K full, Z = D Dᵀ, with products P B K (degree 3).
LmiProblem MakeProblem(std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 3, m = 2;
  Eigen::MatrixXd A(n, n), B(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = N(*rng);
    for (int j = 0; j < m; ++j) B(i, j) = N(*rng);
  }
  LmiProblem lmi(1e-6);
  auto& v = lmi.variables();
  const auto P = v.AddPositiveDefinite("P", n), Z = v.AddPositiveDefinite("Z", n);
  const auto K = v.AddFull("K", m, n);
  const auto g = v.AddScalar("g", 0.0, 1e3);
  const PolyMatrix Pe = v.Expression(P), Ze = v.Expression(Z), Ke = v.Expression(K);
  SymmetricBlockBuilder b({n, n});
  b.Add(0, 0, A.transpose() * Pe + Pe * A);
  b.Add(0, 1, Pe * (B * Ke) + 0.5 * (A.transpose() * Ze));
  b.Add(1, 1, -Ze + (Ke.Transpose() * Ke));
  lmi.AddInequality("G", b.Build());
  lmi.AddInequality("-Z", -Ze);
  Polynomial tr;
  for (int i = 0; i < n; ++i) tr += Pe(i, i);
  lmi.AddScalarConstraint("trace", tr, -1e9, 10.0);
  lmi.Minimize(Polynomial::Variable(g.offset) * Polynomial::Variable(g.offset), 1e-3);
  lmi.Finalize();
  return lmi;
}

TEST(PolynomialNlp, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  const LmiProblem lmi = MakeProblem(&rng);
  const SlackFactorNlp slack(lmi, 0.0);
  const PolynomialNlp& nlp = slack.nlp();
  const int nv = nlp.num_variables(), nc = nlp.num_constraints();
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd x(nv), lambda(nc);
    for (int i = 0; i < nv; ++i) x[i] = N(rng);
    for (int i = 0; i < nc; ++i) lambda[i] = N(rng);
    const double h = 1e-6;
    const Eigen::MatrixXd J = nlp.DenseJacobian(x);
    const Eigen::MatrixXd H = nlp.DenseHessian(x, 0.7, lambda);
    Eigen::VectorXd grad(nv);
    nlp.ObjectiveGradient(x.data(), grad.data());
    // Lagrangian gradient for the Hessian check.
    auto lag_grad = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd gf(nv);
      nlp.ObjectiveGradient(y.data(), gf.data());
      return Eigen::VectorXd(0.7 * gf + nlp.DenseJacobian(y).transpose() * lambda);
    };
    for (int j = 0; j < nv; ++j) {
      Eigen::VectorXd xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      Eigen::VectorXd gp(nc), gm(nc);
      nlp.Constraints(xp.data(), gp.data());
      nlp.Constraints(xm.data(), gm.data());
      const Eigen::VectorXd fd = (gp - gm) / (2 * h);
      EXPECT_LT((fd - J.col(j)).cwiseAbs().maxCoeff(), 1e-6 * (1 + J.col(j).cwiseAbs().maxCoeff()))
          << "Jacobian column " << j;
      const double fdf = (nlp.Objective(xp.data()) - nlp.Objective(xm.data())) / (2 * h);
      EXPECT_NEAR(fdf, grad[j], 1e-6 * (1 + std::abs(grad[j])));
      const Eigen::VectorXd fdh = (lag_grad(xp) - lag_grad(xm)) / (2 * h);
      EXPECT_LT((fdh - H.col(j)).cwiseAbs().maxCoeff(), 1e-5 * (1 + H.col(j).cwiseAbs().maxCoeff()))
          << "Hessian column " << j;
    }
  }
}

// The constraint values of MakeProblem's slack-factor NLP, computed here from x by the layout of
// matrix_variable.h, lmi_problem.h and ipopt_backend.h alone (no polynomial is evaluated):
// P = C Cᵀ, Z = D Dᵀ with C, D lower-triangular stored row by row, K full row-major, then g, the
// margin t, and after the problem's variables the slack factors S_G, S_-Z; each inequality gives the lower triangle of G + t I + S Sᵀ, row by row,
// followed by the scalar constraint trace P.
struct Layout {
  int P = -1, Z = -1, K = -1, t = -1, S_G = -1, S_Z = -1;
  bool Complete() const { return P >= 0 && Z >= 0 && K >= 0 && t >= 0 && S_G >= 0 && S_Z >= 0; }
};

Layout FindLayout(const LmiProblem& lmi) {
  Layout l;
  for (const MatrixVariable& v : lmi.variables().variables()) {
    if (v.name == "P") l.P = v.offset;
    if (v.name == "Z") l.Z = v.offset;
    if (v.name == "K") l.K = v.offset;
    if (v.name == "margin") l.t = v.offset;
  }
  // The Ipopt backend appends one lower-triangular slack factor per inequality, in order.
  l.S_G = lmi.variables().size();
  l.S_Z = l.S_G + lmi.inequality(0).rows() * (lmi.inequality(0).rows() + 1) / 2;
  return l;
}

Eigen::MatrixXd LowerFromX(const Eigen::VectorXd& x, int offset, int n) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  int k = offset;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) C(i, j) = x[k++];
  return C;
}

void AppendLowerTriangle(const Eigen::MatrixXd& M, std::vector<double>* g) {
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j <= i; ++j) g->push_back(M(i, j));
}

std::vector<double> ConstraintsByHand(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Layout& l, const Eigen::VectorXd& x) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  const Eigen::MatrixXd C = LowerFromX(x, l.P, n), D = LowerFromX(x, l.Z, n);
  const Eigen::MatrixXd P = C * C.transpose(), Z = D * D.transpose();
  Eigen::MatrixXd K(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) K(i, j) = x[l.K + i * n + j];
  const double t = x[l.t];
  Eigen::MatrixXd G(2 * n, 2 * n);
  G.topLeftCorner(n, n) = A.transpose() * P + P * A;
  G.topRightCorner(n, n) = P * B * K + 0.5 * A.transpose() * Z;
  G.bottomLeftCorner(n, n) = G.topRightCorner(n, n).transpose();
  G.bottomRightCorner(n, n) = -Z + K.transpose() * K;
  const Eigen::MatrixXd SG = LowerFromX(x, l.S_G, 2 * n), SZ = LowerFromX(x, l.S_Z, n);
  std::vector<double> g;
  AppendLowerTriangle(G + t * Eigen::MatrixXd::Identity(2 * n, 2 * n) + SG * SG.transpose(), &g);
  AppendLowerTriangle(-Z + t * Eigen::MatrixXd::Identity(n, n) + SZ * SZ.transpose(), &g);
  g.push_back(P.trace());
  return g;
}

TEST(PolynomialNlp, ConstraintsAreTheTranscribedInequalities) {
  // The NLP's constraint values at random points equal the hand computation.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  const LmiProblem lmi = MakeProblem(&rng);
  // MakeProblem draws A (row by row), then B: draw them again from the same seed.
  std::mt19937_64 again(11);
  std::normal_distribution<double> N_again(0.0, 1.0);
  const int n = 3, m = 2;
  Eigen::MatrixXd A(n, n), B(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = N_again(again);
    for (int j = 0; j < m; ++j) B(i, j) = N_again(again);
  }
  const Layout l = FindLayout(lmi);
  ASSERT_TRUE(l.Complete());
  const SlackFactorNlp slack(lmi, 0.0);
  const PolynomialNlp& nlp = slack.nlp();
  ASSERT_EQ(nlp.num_constraints(), 21 + 6 + 1);  // lower triangles of the 6×6 G and 3×3 −Z; trace
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd x(nlp.num_variables());
    for (int i = 0; i < x.size(); ++i) x[i] = N(rng);
    std::vector<double> g(nlp.num_constraints());
    nlp.Constraints(x.data(), g.data());
    const std::vector<double> ref = ConstraintsByHand(A, B, l, x);
    ASSERT_EQ(ref.size(), g.size());
    for (std::size_t i = 0; i < g.size(); ++i)
      EXPECT_NEAR(g[i], ref[i], 1e-12 * (1.0 + std::abs(ref[i]))) << "constraint " << i << ", trial " << trial;
  }

  // At a completed start with the margin clipped to its lower bound t_min = 1e-3 (this random
  // start is infeasible) and the slack factors completed by the backend (S = chol(−G − t I), a
  // floor where that is indefinite), the blocks that are feasible at t have a zero residual and
  // the others do not: the values are still G + t I + S Sᵀ of the hand computation.
  Eigen::VectorXd x0(lmi.variables().size());
  for (int i = 0; i < x0.size(); ++i) x0[i] = N(rng);
  lmi.CompleteStart(&x0, 0.1);
  ASSERT_LT(lmi.BlockMargin(x0), 1e-3) << "this seed gives an infeasible start";
  EXPECT_DOUBLE_EQ(lmi.Margin(x0), 1e-3);
  const Eigen::VectorXd x = slack.Extend(x0);
  std::vector<double> g(nlp.num_constraints());
  nlp.Constraints(x.data(), g.data());
  const std::vector<double> ref = ConstraintsByHand(A, B, l, x);
  for (std::size_t i = 0; i < g.size(); ++i)
    EXPECT_NEAR(g[i], ref[i], 1e-12 * (1.0 + std::abs(ref[i]))) << "constraint " << i;
  // −Z − t I ≺ 0 holds here (λ_min(Z) ≈ 0.12 > t): its residual is zero; the first block's is not
  // (about 30: G is far from feasible at this start).
  const Eigen::MatrixXd D = LowerFromX(x, l.Z, n);
  const double zmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D * D.transpose()).eigenvalues()[0];
  const int first = 2 * n * (2 * n + 1) / 2, second = n * (n + 1) / 2;
  double residual_G = 0.0, residual_Z = 0.0;
  for (int i = 0; i < first; ++i) residual_G = std::max(residual_G, std::abs(g[i]));
  for (int i = first; i < first + second; ++i) residual_Z = std::max(residual_Z, std::abs(g[i]));
  EXPECT_GT(residual_G, 1.0);
  ASSERT_GT(zmin, 1e-3);
  EXPECT_LT(residual_Z, 1e-12 * (1.0 + D.squaredNorm()));
  EXPECT_NEAR(g.back(), (LowerFromX(x, l.P, n) * LowerFromX(x, l.P, n).transpose()).trace(), 1e-12);

  // Unclipped (margin free): A = [1 2; −3 0.5] is unstable, so at P = I the margin is negative,
  // t = −λ_max(Aᵀ + A) − pad (1 + λ_max), λ_max = (3 + √5)/2, and every equality holds.
  LmiProblem free_lmi(1e-6);
  auto& v = free_lmi.variables();
  const auto P = v.AddPositiveDefinite("P", 2);
  Eigen::MatrixXd A2(2, 2);
  A2 << 1, 2, -3, 0.5;
  free_lmi.AddInequality("G", A2.transpose() * v.Expression(P) + v.Expression(P) * A2);
  free_lmi.MaximizeMargin();
  free_lmi.Finalize();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(free_lmi.variables().size());
  v.SetValue(P, Eigen::MatrixXd::Identity(2, 2), &y);
  free_lmi.CompleteStart(&y);
  const double lmax = 0.5 * (3.0 + std::sqrt(5.0));
  EXPECT_NEAR(free_lmi.Margin(y), -lmax - 0.05 * (1.0 + lmax), 1e-12);
  const SlackFactorNlp free_slack(free_lmi, 0.0);
  const Eigen::VectorXd yz = free_slack.Extend(y);
  std::vector<double> gy(free_slack.nlp().num_constraints());
  ASSERT_EQ(gy.size(), 3u);
  free_slack.nlp().Constraints(yz.data(), gy.data());
  for (double e : gy) EXPECT_NEAR(e, 0.0, 1e-12);
}

TEST(PolynomialNlp, InvalidConstructionThrows) {
  EXPECT_THROW(PolynomialNlp(0, {}, {}, Polynomial(), {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(PolynomialNlp(1, {1.0}, {0.0}, Polynomial(), {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(PolynomialNlp(1, {0.0}, {1.0}, Polynomial::Variable(3), {}, {}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
