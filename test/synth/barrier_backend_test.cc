// The barrier backend (barrier_backend.h) on small LMIs with known optima.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "backends/barrier_backend.h"
#include "backends/ipopt_backend.h"

namespace tausynth::synth {
namespace {

// A request that holds the flagged variables at their start values.
SolveRequest FixedVariables(const std::vector<bool>* fixed) {
  SolveRequest r;
  r.fixed = fixed;
  return r;
}

// max t s.t. AᵀP + PA ≺ −t I, −P ≺ −t I, tr P ≤ n (n = rows of A): P's variable in *lmi.
MatrixVariable LyapunovMarginProblem(const Eigen::MatrixXd& A, LmiProblem* lmi) {
  const int n = static_cast<int>(A.rows());
  const MatrixVariable P = lmi->variables().AddSymmetric("P", n);
  const PolyMatrix Pe = lmi->variables().Expression(P);
  lmi->AddInequality("lyap", A.transpose() * Pe + Pe * A);
  lmi->AddInequality("-P", -Pe);
  Polynomial tr;
  for (int i = 0; i < n; ++i) tr += Pe(i, i);
  lmi->AddScalarConstraint("trace", tr, -INFINITY, static_cast<double>(n));
  lmi->MaximizeMargin();
  lmi->Finalize();
  return P;
}

// max t s.t. x − 1 ≺ −t, −x ≺ −t: t* = 1/2 at x = 1/2.
TEST(BarrierBackend, ScalarIntervalMidpoint) {
  LmiProblem lmi;
  const MatrixVariable x = lmi.variables().AddScalar("x", -INFINITY, INFINITY);
  PolyMatrix g1(1, 1), g2(1, 1);
  g1(0, 0) = Polynomial::Variable(x.offset) - Polynomial(1.0);
  g2(0, 0) = Polynomial::Variable(x.offset, -1.0);
  lmi.AddInequality("x<1", g1);
  lmi.AddInequality("x>0", g2);
  lmi.MaximizeMargin();
  lmi.Finalize();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size());
  x0[x.offset] = 7.0;  // infeasible for the LMIs: the margin starts negative, which is fine
  Eigen::VectorXd sol;
  const BackendSummary s = BarrierBackend().Solve(lmi, x0, &sol);
  ASSERT_TRUE(s.IsUsable()) << s.BriefReport();
  EXPECT_NEAR(sol[x.offset], 0.5, 1e-6);
  EXPECT_NEAR(lmi.Margin(sol), 0.5, 1e-6);
  EXPECT_EQ(s.backend, Backend::kBarrier);
  EXPECT_NEAR(s.margin, 0.5, 1e-6);
  // The point is an exactly consistent start for the Ipopt backend's NLP: with the slack
  // factors completed, every equality G_k + t I + S_k S_kᵀ = 0 holds.
  const SlackFactorNlp nlp(lmi, 0.0);
  const Eigen::VectorXd z = nlp.Extend(sol);
  Eigen::VectorXd g(nlp.nlp().num_constraints());
  nlp.nlp().Constraints(z.data(), g.data());
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-9);
}

// max t s.t. M − x I ≺ −t I and x ≤ 3 (a 1×1 block through a scalar constraint): t* = 3 −
// λ_max(M), an eigenvalue problem solved independently by Eigen.
TEST(BarrierBackend, EigenvalueBoundAgreesWithEigen) {
  Eigen::MatrixXd M(3, 3);
  M << 2.0, 0.5, -0.3, 0.5, 1.0, 0.2, -0.3, 0.2, -1.0;
  LmiProblem lmi;
  const MatrixVariable x = lmi.variables().AddScalar("x", -INFINITY, INFINITY);
  PolyMatrix X(3, 3);
  for (int i = 0; i < 3; ++i) X(i, i) = Polynomial::Variable(x.offset);
  lmi.AddInequality("M-xI", PolyMatrix::Constant(M) - X);
  lmi.AddScalarConstraint("x<=3", Polynomial::Variable(x.offset), -INFINITY, 3.0);
  lmi.MaximizeMargin();
  lmi.Finalize();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size());
  Eigen::VectorXd sol;
  const BackendSummary s = BarrierBackend().Solve(lmi, x0, &sol);
  ASSERT_TRUE(s.IsUsable()) << s.BriefReport();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  EXPECT_NEAR(lmi.Margin(sol), 3.0 - es.eigenvalues().maxCoeff(), 1e-6);
  EXPECT_NEAR(sol[x.offset], 3.0, 1e-6);
}

// Min mode: min x s.t. M − x I ≺ −t_min I gives x* = λ_max(M) + t_min.
TEST(BarrierBackend, MinModeFindsTheEigenvalue) {
  Eigen::MatrixXd M(2, 2);
  M << 1.0, 2.0, 2.0, -1.0;
  LmiProblem lmi;
  const MatrixVariable x = lmi.variables().AddScalar("x", -INFINITY, INFINITY);
  PolyMatrix X(2, 2);
  for (int i = 0; i < 2; ++i) X(i, i) = Polynomial::Variable(x.offset);
  lmi.AddInequality("M-xI", PolyMatrix::Constant(M) - X);
  lmi.Minimize(Polynomial::Variable(x.offset), 1e-3);
  lmi.Finalize();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size());
  x0[x.offset] = 10.0;  // strictly feasible
  Eigen::VectorXd sol;
  const BackendSummary s = BarrierBackend().Solve(lmi, x0, &sol);
  ASSERT_TRUE(s.IsUsable()) << s.BriefReport();
  EXPECT_NEAR(sol[x.offset], std::sqrt(5.0) + 1e-3, 1e-6);
  // An infeasible start is a status, not a throw.
  x0[x.offset] = 0.0;
  const BackendSummary bad = BarrierBackend().Solve(lmi, x0, &sol);
  EXPECT_EQ(bad.termination, SolveTermination::kLocallyInfeasible);
  EXPECT_EQ(sol[x.offset], 0.0);
}

// A matrix variable: max t s.t. AᵀP + PA ⪯ −t I, P ⪰ t I, tr P ≤ 4 for A = −a I + ω J (J the
// block-diagonal rotation generator). The problem is invariant under the rotations that commute
// with A, so its unique optimum is P = I (convexity), where AᵀP + PA = −2a I: t* = min(2a, 1).
// A warm restart from the optimum (small backoff, fitted weight) must find it again, in fewer
// Newton steps than the cold solve.
TEST(BarrierBackend, LyapunovMarginOfARotationAndWarmRestart) {
  const double a = 0.3, w = 2.0;
  Eigen::MatrixXd A = -a * Eigen::MatrixXd::Identity(4, 4);
  A(0, 1) = w; A(1, 0) = -w; A(2, 3) = 0.5 * w; A(3, 2) = -0.5 * w;
  LmiProblem lmi;
  const MatrixVariable P = LyapunovMarginProblem(A, &lmi);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size());
  // Any start with tr P < 4 (the scalar constraint must hold strictly; the LMIs need not).
  lmi.variables().SetValue(P, 0.8 * (Eigen::MatrixXd::Identity(4, 4) + 0.2 * Eigen::MatrixXd::Ones(4, 4)), &x0);
  Eigen::VectorXd cold, warm;
  const BackendSummary c = BarrierBackend().Solve(lmi, x0, &cold);
  ASSERT_TRUE(c.IsUsable()) << c.BriefReport();
  EXPECT_NEAR(lmi.Margin(cold), 2.0 * a, 1e-6);
  EXPECT_LT((lmi.variables().Value(P, cold) - Eigen::MatrixXd::Identity(4, 4)).norm(), 1e-4);
  BarrierOptions o;
  o.start_backoff = 1e-4;
  o.fit_initial_weight = true;
  const BackendSummary r = BarrierBackend(o).Solve(lmi, cold, &warm);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  EXPECT_NEAR(lmi.Margin(warm), 2.0 * a, 1e-6);
  EXPECT_LT(r.iterations, c.iterations) << "warm " << r.BriefReport() << " cold " << c.BriefReport();
}

// The two ways of forming the Hessian (dense ⟨Â_i, Â_j⟩, or ⟨F_i, W F_j W⟩ with F_i sparse) are
// the same matrix, so they take the same Newton path: on random Lyapunov margin problems
// (AᵀP + PA ≺ −t I, −P ≺ −t I, tr P ≤ n, A random, n = 2…7) the two must end at the same
// margin and P in the same number of steps, and the rotation's known optimum 2a must come out
// of both.
TEST(BarrierBackend, DenseAndSparseHessiansTakeTheSameNewtonPath) {
  std::mt19937 rng(20261215);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 2; n <= 7; ++n) {
    Eigen::MatrixXd A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = normal(rng);
    // Shift to a stable matrix with some margin (the LMI is then feasible).
    A -= (Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff() + 0.5) * Eigen::MatrixXd::Identity(n, n);
    LmiProblem lmi;
    const MatrixVariable P = LyapunovMarginProblem(A, &lmi);
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size());
    lmi.variables().SetValue(P, 0.5 * Eigen::MatrixXd::Identity(n, n), &x0);
    BarrierOptions dense, sparse;
    dense.hessian = BarrierHessian::kDense;
    sparse.hessian = BarrierHessian::kSparse;
    Eigen::VectorXd xd, xs;
    const BackendSummary sd = BarrierBackend(dense).Solve(lmi, x0, &xd);
    const BackendSummary ss = BarrierBackend(sparse).Solve(lmi, x0, &xs);
    ASSERT_TRUE(sd.IsUsable()) << "n=" << n << " " << sd.BriefReport();
    ASSERT_TRUE(ss.IsUsable()) << "n=" << n << " " << ss.BriefReport();
    EXPECT_GT(lmi.Margin(xd), 0.0) << "n=" << n;
    EXPECT_NEAR(lmi.Margin(xs), lmi.Margin(xd), 1e-7 * (1.0 + std::abs(lmi.Margin(xd)))) << "n=" << n;
    EXPECT_LT((lmi.variables().Value(P, xs) - lmi.variables().Value(P, xd)).norm(), 1e-5) << "n=" << n;
    EXPECT_LE(std::abs(ss.iterations - sd.iterations), 1) << "n=" << n;
  }
  const double a = 0.3, w = 2.0;
  Eigen::MatrixXd A = -a * Eigen::MatrixXd::Identity(4, 4);
  A(0, 1) = w; A(1, 0) = -w; A(2, 3) = 0.5 * w; A(3, 2) = -0.5 * w;
  LmiProblem lmi;
  const MatrixVariable P = LyapunovMarginProblem(A, &lmi);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size());
  lmi.variables().SetValue(P, 0.8 * Eigen::MatrixXd::Identity(4, 4), &x0);
  for (BarrierHessian h : {BarrierHessian::kDense, BarrierHessian::kSparse}) {
    BarrierOptions o;
    o.hessian = h;
    Eigen::VectorXd x;
    ASSERT_TRUE(BarrierBackend(o).Solve(lmi, x0, &x).IsUsable());
    EXPECT_NEAR(lmi.Margin(x), 2.0 * a, 1e-6);
  }
}

TEST(BarrierBackend, InvalidOptionsAndNonAffineBlocksThrow) {
  BarrierOptions o;
  o.weight_growth = 1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  BarrierOptions o2;
  o2.start_backoff = 0.0;
  EXPECT_FALSE(o2.IsValid(&why));
  LmiProblem lmi;
  const MatrixVariable p = lmi.variables().AddPositiveDefinite("P", 1);  // P = c², not affine
  lmi.AddInequality("-P", -lmi.variables().Expression(p));
  lmi.MaximizeMargin();
  lmi.Finalize();
  Eigen::VectorXd x0 = Eigen::VectorXd::Ones(lmi.variables().size()), sol;
  EXPECT_THROW(BarrierBackend().Solve(lmi, x0, &sol), std::invalid_argument);
  EXPECT_THROW(BarrierBackend{o}, std::invalid_argument);
  // Fixing the non-affine variable makes the block affine (a constant): no throw.
  std::vector<bool> fixed(lmi.variables().size(), false);
  fixed[p.offset] = true;
  const BackendSummary s = BarrierBackend().Solve(lmi, x0, &sol, FixedVariables(&fixed));
  EXPECT_TRUE(s.IsUsable()) << s.BriefReport();
  EXPECT_NEAR(lmi.Margin(sol), 1.0, 1e-6);  // −P = −c² = −1 at c = 1
  EXPECT_EQ(sol[p.offset], 1.0);
}

// Fixed variables: max t s.t. x·y − 1 ≺ −t, −x ≺ −t is bilinear; with y held at 2 it is an LMI
// in (x, t) with optimum where 2x − 1 = −x: x = t = 1/3.
TEST(BarrierBackend, FixedVariablesMakeABilinearBlockAffine) {
  LmiProblem lmi;
  const MatrixVariable x = lmi.variables().AddScalar("x", -INFINITY, INFINITY);
  const MatrixVariable y = lmi.variables().AddScalar("y", -INFINITY, INFINITY);
  PolyMatrix g1(1, 1), g2(1, 1);
  g1(0, 0) = Polynomial::Variable(x.offset) * Polynomial::Variable(y.offset) - Polynomial(1.0);
  g2(0, 0) = Polynomial::Variable(x.offset, -1.0);
  lmi.AddInequality("xy<1", g1);
  lmi.AddInequality("x>0", g2);
  lmi.MaximizeMargin();
  lmi.Finalize();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(lmi.variables().size()), sol;
  x0[x.offset] = 0.1;
  x0[y.offset] = 2.0;
  EXPECT_THROW(BarrierBackend().Solve(lmi, x0, &sol), std::invalid_argument);  // bilinear
  std::vector<bool> fix_y(lmi.variables().size(), false);
  fix_y[y.offset] = true;
  const BackendSummary s = BarrierBackend().Solve(lmi, x0, &sol, FixedVariables(&fix_y));
  ASSERT_TRUE(s.IsUsable()) << s.BriefReport();
  EXPECT_NEAR(sol[x.offset], 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(lmi.Margin(sol), 1.0 / 3.0, 1e-6);
  EXPECT_EQ(sol[y.offset], 2.0);
  std::vector<bool> fix_t(lmi.variables().size(), false);
  fix_t[lmi.margin_variable().offset] = true;
  EXPECT_THROW(BarrierBackend().Solve(lmi, x0, &sol, FixedVariables(&fix_t)), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
