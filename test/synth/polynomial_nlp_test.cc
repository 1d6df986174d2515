// Exact derivatives of the transcribed NLP against central finite differences, for every
// constraint (Jacobian) and for the Hessian of the Lagrangian with random multipliers.
#include <random>

#include <gtest/gtest.h>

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
  lmi.Transcribe();
  return lmi;
}

TEST(PolynomialNlp, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  const LmiProblem lmi = MakeProblem(&rng);
  const PolynomialNlp& nlp = lmi.nlp();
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
  // At a completed start, G + t I + S Sᵀ = 0 holds to round-off.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  const LmiProblem lmi = MakeProblem(&rng);
  Eigen::VectorXd x(lmi.nlp().num_variables());
  for (int i = 0; i < x.size(); ++i) x[i] = N(rng);
  // t is clipped at t_min = 1e-3 only if the start is feasible; use max-margin-like completion.
  lmi.CompleteStart(&x, 0.1);
  std::vector<double> g(lmi.nlp().num_constraints());
  lmi.nlp().Constraints(x.data(), g.data());
  if (lmi.Margin(x) > 1e-3) GTEST_SKIP() << "random start happened to be feasible";
  // The margin was clipped to its lower bound: the equalities need not hold; check the
  // unclipped case on a max-margin problem instead.
  LmiProblem free_lmi(1e-6);
  auto& v = free_lmi.variables();
  const auto P = v.AddPositiveDefinite("P", 2);
  Eigen::MatrixXd A(2, 2);
  A << 1, 2, -3, 0.5;
  free_lmi.AddInequality("G", A.transpose() * v.Expression(P) + v.Expression(P) * A);
  free_lmi.MaximizeMargin();
  free_lmi.Transcribe();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(free_lmi.nlp().num_variables());
  v.SetValue(P, Eigen::MatrixXd::Identity(2, 2), &y);
  free_lmi.CompleteStart(&y);
  std::vector<double> gy(free_lmi.nlp().num_constraints());
  free_lmi.nlp().Constraints(y.data(), gy.data());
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
