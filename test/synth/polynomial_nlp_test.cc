// Exact derivatives of the transcribed NLP against central finite differences, for every
// constraint (Jacobian) and for the Hessian of the Lagrangian with random multipliers.
#include <random>

#include <gtest/gtest.h>

#include "tausynth/synth/ipopt_backend.h"
#include "tausynth/synth/lmi_problem.h"
#include "tausynth/synth/polynomial_nlp.h"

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

TEST(PolynomialNlp, ConstraintsAreTheTranscribedInequalities) {
  // The constraints of the slack-factor NLP are G_k + t I + S_k S_kᵀ (lower triangle, row by
  // row, then the scalar constraints): evaluated at a random point, they equal that expression
  // computed here from the blocks, t and the slack factors read back from the point.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  const LmiProblem lmi = MakeProblem(&rng);
  const SlackFactorNlp slack(lmi, 0.0);
  const int np = lmi.variables().size();
  ASSERT_EQ(slack.num_problem_variables(), np);
  Eigen::VectorXd z(slack.nlp().num_variables());
  for (int i = 0; i < z.size(); ++i) z[i] = N(rng);
  std::vector<double> g(slack.nlp().num_constraints());
  slack.nlp().Constraints(z.data(), g.data());
  const Eigen::VectorXd x = slack.Restrict(z);
  const double t = lmi.Margin(x);
  int row = 0, offset = np;
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    const Eigen::MatrixXd G = lmi.InequalityValue(k, x);
    const int m = static_cast<int>(G.rows());
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j) S(i, j) = z[offset + LowerIndex(i, j)];
    offset += m * (m + 1) / 2;
    const Eigen::MatrixXd E = G + t * Eigen::MatrixXd::Identity(m, m) + S * S.transpose();
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j, ++row) EXPECT_NEAR(g[row], E(i, j), 1e-10 * (1 + std::abs(E(i, j)))) << k;
  }
  ASSERT_EQ(offset, slack.nlp().num_variables());
  for (int i = 0; i < lmi.num_scalar_constraints(); ++i, ++row)
    EXPECT_NEAR(g[row], lmi.scalar_constraint(i).Evaluate(x), 1e-10);
  EXPECT_EQ(row, static_cast<int>(g.size()));
  // Extend completes the slacks so that every equality holds wherever −G_k − t I ≻ 0: here with
  // t below the smallest margin of the blocks.
  Eigen::VectorXd y = x;
  y[lmi.margin_variable().offset] = lmi.BlockMargin(y) - 0.5;
  const Eigen::VectorXd zy = slack.Extend(y);
  std::vector<double> gy(g.size());
  slack.nlp().Constraints(zy.data(), gy.data());
  for (int i = 0; i < row - lmi.num_scalar_constraints(); ++i) EXPECT_NEAR(gy[i], 0.0, 1e-9) << i;
}

TEST(PolynomialNlp, InvalidConstructionThrows) {
  EXPECT_THROW(PolynomialNlp(0, {}, {}, Polynomial(), {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(PolynomialNlp(1, {1.0}, {0.0}, Polynomial(), {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(PolynomialNlp(1, {0.0}, {1.0}, Polynomial::Variable(3), {}, {}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
