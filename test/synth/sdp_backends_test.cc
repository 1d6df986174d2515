// The SDP-library backends (sdp_backends.h) against the barrier backend on the same convex
// problems, and through the design entry points on the quarter car, whose results the
// certificate checks certify.
//
// Tolerance of the agreement: the barrier stops when its duality-gap bound (Σ m_k)/s is below
// 10⁻⁸(1 + |objective|) and every library at a relative gap of 10⁻⁸ with primal and dual
// infeasibility below 10⁻⁸ (SdpOptions), so both optimal values are within ~10⁻⁸(1 + |f*|) of
// the optimum; the tests allow 10⁻⁶(1 + |f*|) (DSDP's dual-scaling method typically stops at a
// gap of 10⁻⁷) and nothing looser.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "backends/barrier_backend.h"
#include "backends/sdp_backends.h"
#include "quarter_car_plant.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<Backend> BuiltSdpBackends() {
  std::vector<Backend> v;
  for (Backend b : {Backend::kCsdp, Backend::kDsdp, Backend::kSdpa})
    if (BackendAvailable(b)) v.push_back(b);
  return v;
}

std::unique_ptr<LmiBackend> Make(Backend b, SdpOptions o = {}) {
  BackendSettings s;
  s.backend = b;
  s.sdp = o;
  return MakeConvexBackend(s);
}

double Tol(double f) { return 1e-6 * (1.0 + std::abs(f)); }

MatrixXd RandomStable(int n, std::mt19937_64* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = g(*rng);
  Eigen::EigenSolver<MatrixXd> es(A);
  const double shift = es.eigenvalues().real().maxCoeff() + 0.5;
  return A - shift * MatrixXd::Identity(n, n);
}

// Family 1: max t s.t. AᵀP + PA ≺ −t I, −P ≺ −t I, tr P ≤ n.
MatrixVariable LyapunovMargin(const MatrixXd& A, LmiProblem* lmi) {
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

// Family 2 (min mode): min s s.t. AᵀP + PA + Q ≺ −t_min I, P − s I ≺ −t_min I, −P ≺ −t_min I,
// with s ≥ 0 bounded below: the smallest λ_max of a Lyapunov solution P ⪰ …, affine objective.
std::pair<MatrixVariable, MatrixVariable> LyapunovMinBound(const MatrixXd& A, const MatrixXd& Q, LmiProblem* lmi) {
  const int n = static_cast<int>(A.rows());
  const MatrixVariable s = lmi->variables().AddScalar("s", 0.0, INFINITY);
  const MatrixVariable P = lmi->variables().AddSymmetric("P", n);
  const PolyMatrix Pe = lmi->variables().Expression(P);
  PolyMatrix sI(n, n);
  for (int i = 0; i < n; ++i) sI(i, i) = Polynomial::Variable(s.offset);
  lmi->AddInequality("lyap", A.transpose() * Pe + Pe * A + PolyMatrix::Constant(Q));
  lmi->AddInequality("P<sI", Pe - sI);
  lmi->AddInequality("-P", -Pe);
  lmi->Minimize(Polynomial::Variable(s.offset), 1e-4);
  lmi->Finalize();
  return {s, P};
}

// Family 3: the eigenvalue problem max t s.t. M − x I ≺ −t I, x ≤ 3 (t* = 3 − λ_max(M)).
void EigenvalueBound(const MatrixXd& M, LmiProblem* lmi) {
  const int n = static_cast<int>(M.rows());
  const MatrixVariable x = lmi->variables().AddScalar("x", -INFINITY, INFINITY);
  PolyMatrix X(n, n);
  for (int i = 0; i < n; ++i) X(i, i) = Polynomial::Variable(x.offset);
  lmi->AddInequality("M-xI", PolyMatrix::Constant(M) - X);
  lmi->AddScalarConstraint("x<=3", Polynomial::Variable(x.offset), -INFINITY, 3.0);
  lmi->MaximizeMargin();
  lmi->Finalize();
}

void ExpectAgree(const LmiProblem& lmi, const VectorXd& x0, Backend b, const SolveRequest& req,
                 const std::string& what) {
  VectorXd xb, xs;
  const BackendSummary sb = BarrierBackend().Solve(lmi, x0, &xb, req);
  const BackendSummary ss = Make(b)->Solve(lmi, x0, &xs, req);
  ASSERT_EQ(sb.termination, SolveTermination::kConverged) << what << ": " << sb.BriefReport();
  ASSERT_TRUE(ss.IsUsable()) << what << ": " << ss.BriefReport();
  EXPECT_EQ(ss.backend, b);
  EXPECT_EQ(ss.solver, ToString(b));
  EXPECT_GT(ss.iterations, 0) << what;
  EXPECT_NEAR(ss.objective, sb.objective, Tol(sb.objective)) << what << " " << ToString(b);
  // The returned margin is the one the blocks have at the returned point.
  EXPECT_DOUBLE_EQ(lmi.Margin(xs), ss.margin);
  if (!req.margin_weights) EXPECT_NEAR(lmi.BlockMargin(xs), ss.margin, 1e-12 * (1.0 + std::abs(ss.margin)));
  // Fixed variables are where the start put them.
  if (req.fixed)
    for (int i = 0; i < lmi.variables().size(); ++i)
      if ((*req.fixed)[i]) EXPECT_EQ(xs[i], x0[i]) << what;
}

class SdpBackend : public ::testing::TestWithParam<Backend> {};

TEST_P(SdpBackend, AgreesWithTheBarrierOnRandomLyapunovMargins) {
  std::mt19937_64 rng(11);
  for (int n : {2, 3, 5, 7}) {
    LmiProblem lmi;
    LyapunovMargin(RandomStable(n, &rng), &lmi);
    VectorXd x0 = VectorXd::Zero(lmi.variables().size());
    ExpectAgree(lmi, x0, GetParam(), {}, "lyapunov margin n=" + std::to_string(n));
  }
}

TEST_P(SdpBackend, AgreesWithTheBarrierInMinMode) {
  std::mt19937_64 rng(12);
  for (int n : {2, 4, 6}) {
    const MatrixXd A = RandomStable(n, &rng);
    LmiProblem lmi;
    const auto [s, Pv] = LyapunovMinBound(A, MatrixXd::Identity(n, n), &lmi);
    // A strictly feasible start for the barrier: the Lyapunov solution of 2 I, s above its λ_max.
    VectorXd x0 = VectorXd::Zero(lmi.variables().size());
    MatrixXd P = MatrixXd::Identity(n, n);
    {
      // Solve AᵀP + PA = −2I by vectorisation: (I ⊗ Aᵀ + Aᵀ ⊗ I) vec P = −2 vec I.
      const MatrixXd I = MatrixXd::Identity(n, n);
      MatrixXd K = MatrixXd::Zero(n * n, n * n);
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          K.block(a * n, b * n, n, n) += I(a, b) * A.transpose();
          K.block(a * n, b * n, n, n) += A(b, a) * I;
        }
      const VectorXd p = K.fullPivLu().solve(-2.0 * VectorXd::Map(I.data(), n * n));
      P = MatrixXd::Map(p.data(), n, n);
      P = 0.5 * (P + P.transpose());
    }
    lmi.variables().SetValue(Pv, P, &x0);
    x0[s.offset] = P.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff() + 1.0;
    ExpectAgree(lmi, x0, GetParam(), {}, "min bound n=" + std::to_string(n));
  }
}

TEST_P(SdpBackend, AgreesWithTheBarrierOnEigenvalueBounds) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n : {3, 6}) {
    MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = g(rng);
    M = 0.5 * (M + M.transpose());
    LmiProblem lmi;
    EigenvalueBound(M, &lmi);
    VectorXd x0 = VectorXd::Zero(lmi.variables().size());
    VectorXd xs;
    const BackendSummary ss = Make(GetParam())->Solve(lmi, x0, &xs);
    ASSERT_TRUE(ss.IsUsable()) << ss.BriefReport();
    const double exact = 3.0 - M.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    EXPECT_NEAR(ss.margin, exact, Tol(exact));
    ExpectAgree(lmi, x0, GetParam(), {}, "eigenvalue bound n=" + std::to_string(n));
  }
}

// Margin weights and fixed variables (one half-step of an alternation): the SDP's data.
TEST_P(SdpBackend, AgreesWithTheBarrierWithWeightsAndFixedVariables) {
  std::mt19937_64 rng(14);
  const int n = 4;
  LmiProblem lmi;
  const MatrixVariable P = LyapunovMargin(RandomStable(n, &rng), &lmi);
  VectorXd x0 = VectorXd::Zero(lmi.variables().size());
  std::vector<VectorXd> w;
  std::uniform_real_distribution<double> u(0.5, 3.0);
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    VectorXd wk(lmi.inequality(k).rows());
    for (int i = 0; i < wk.size(); ++i) wk[i] = u(rng);
    w.push_back(wk);
  }
  SolveRequest weighted;
  weighted.margin_weights = &w;
  ExpectAgree(lmi, x0, GetParam(), weighted, "weighted");
  // P's first diagonal entry and one off-diagonal entry held at 0.3 and 0.05.
  std::vector<bool> fixed(lmi.variables().size(), false);
  MatrixXd P0 = MatrixXd::Identity(n, n);
  P0(1, 0) = P0(0, 1) = 0.05;
  P0(0, 0) = 0.3;
  lmi.variables().SetValue(P, P0, &x0);
  fixed[P.offset] = true;
  fixed[P.offset + 1] = true;
  SolveRequest half;
  half.fixed = &fixed;
  ExpectAgree(lmi, x0, GetParam(), half, "fixed");
}

TEST_P(SdpBackend, InfeasibleProblemsAreLocallyInfeasible) {
  // An unstable A has no Lyapunov matrix: min s over an empty set.
  MatrixXd A(2, 2);
  A << 0.3, 1.0, 0.0, -1.0;
  LmiProblem lmi;
  LyapunovMinBound(A, MatrixXd::Identity(2, 2), &lmi);
  VectorXd x0 = VectorXd::Zero(lmi.variables().size()), x;
  const BackendSummary s = Make(GetParam())->Solve(lmi, x0, &x);
  EXPECT_EQ(s.termination, SolveTermination::kLocallyInfeasible) << s.BriefReport();
  EXPECT_TRUE(x.allFinite());
  // Contradictory scalar constraints in max-margin mode: x ≤ 0 and x ≥ 1.
  LmiProblem lp;
  const MatrixVariable v = lp.variables().AddScalar("x", -INFINITY, INFINITY);
  PolyMatrix g(1, 1);
  g(0, 0) = Polynomial::Variable(v.offset) - Polynomial(5.0);
  lp.AddInequality("x<5", g);
  lp.AddScalarConstraint("x<=0", Polynomial::Variable(v.offset), -INFINITY, 0.0);
  lp.AddScalarConstraint("x>=1", Polynomial::Variable(v.offset), 1.0, INFINITY);
  lp.MaximizeMargin();
  lp.Finalize();
  VectorXd y0 = VectorXd::Zero(lp.variables().size()), y;
  const BackendSummary s2 = Make(GetParam())->Solve(lp, y0, &y);
  EXPECT_EQ(s2.termination, SolveTermination::kLocallyInfeasible) << s2.BriefReport();
}

// max t s.t. −x ≺ −t: unbounded; the barrier stops at its ball, the SDP backends in the box
// the ball contains (sdp_form.h): both converge to a margin of the ball's size.
TEST_P(SdpBackend, UnboundedProblemsEndInTheBarriersBall) {
  LmiProblem lmi;
  const MatrixVariable v = lmi.variables().AddScalar("x", -INFINITY, INFINITY);
  PolyMatrix g(1, 1);
  g(0, 0) = Polynomial::Variable(v.offset, -1.0);
  lmi.AddInequality("x>0", g);
  lmi.MaximizeMargin();
  lmi.Finalize();
  VectorXd x0 = VectorXd::Zero(lmi.variables().size());
  x0[v.offset] = 1.0;
  VectorXd xb, xs;
  const BackendSummary sb = BarrierBackend().Solve(lmi, x0, &xb);
  const BackendSummary ss = Make(GetParam())->Solve(lmi, x0, &xs);
  ASSERT_TRUE(sb.IsUsable()) << sb.BriefReport();
  ASSERT_TRUE(ss.IsUsable()) << ss.BriefReport();
  const double R = BarrierOptions{}.ball_radius_factor;
  EXPECT_GT(ss.margin, 0.5 * R) << ss.message;
  EXPECT_LE(ss.margin, sb.margin * 1.01 + 10.0);  // inside the ball the barrier stops in
  EXPECT_GT(sb.margin, 0.5 * R);
}

TEST_P(SdpBackend, PrintsNothingAndHonoursTheIterationLimit) {
  std::mt19937_64 rng(15);
  LmiProblem lmi;
  LyapunovMargin(RandomStable(5, &rng), &lmi);
  VectorXd x0 = VectorXd::Zero(lmi.variables().size()), x;
  SdpOptions two;
  two.max_iterations = 2;
  ::testing::internal::CaptureStdout();
  const BackendSummary full = Make(GetParam())->Solve(lmi, x0, &x);
  const BackendSummary cut = Make(GetParam(), two)->Solve(lmi, x0, &x);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "");
  // SDPA ends these at pdFEAS (kAcceptable: both sides feasible, the gap 10⁻⁸ not reached,
  // "primal < dual" in its own words); the others converge.
  if (GetParam() == Backend::kSdpa) {
    EXPECT_TRUE(full.IsUsable()) << full.BriefReport();
  } else {
    EXPECT_EQ(full.termination, SolveTermination::kConverged) << full.BriefReport();
  }
  EXPECT_GT(full.iterations, 2);
  EXPECT_NE(cut.termination, SolveTermination::kConverged) << cut.BriefReport();
  EXPECT_LE(cut.iterations, 3) << cut.BriefReport();
}

TEST_P(SdpBackend, StopsOnTheToken) {
  std::mt19937_64 rng(16);
  LmiProblem lmi;
  LyapunovMargin(RandomStable(5, &rng), &lmi);
  VectorXd x0 = VectorXd::Zero(lmi.variables().size()), x;
  // Cancelled before the solve: no iteration, the start's point.
  StopSource src;
  src.RequestStop();
  SolveRequest req;
  req.stop = src.token();
  const BackendSummary s = Make(GetParam())->Solve(lmi, x0, &x, req);
  EXPECT_EQ(s.termination, SolveTermination::kUserStop);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_TRUE(x.allFinite());
  // Cancelled inside the solve, at its first iteration: only an interruptible library stops there.
  StopSource mid;
  SolveRequest req2;
  req2.stop = mid.token();
  int events = 0;
  req2.progress = [&](const ProgressEvent& ev) {
    if (ev.kind == "iteration") ++events;
    mid.RequestStop();
  };
  const std::unique_ptr<LmiBackend> be = Make(GetParam());
  const BackendSummary s2 = be->Solve(lmi, x0, &x, req2);
  if (be->capabilities().interruptible) {
    EXPECT_EQ(s2.termination, SolveTermination::kUserStop) << s2.BriefReport();
    EXPECT_GE(events, 1);
    EXPECT_LE(s2.iterations, 2);
  } else {
    EXPECT_EQ(GetParam(), Backend::kSdpa);
    EXPECT_EQ(events, 0);
    // Not stopped inside: the solve ran to its end (pdFEAS here, see above).
    EXPECT_TRUE(s2.IsUsable()) << s2.BriefReport();
    EXPECT_GT(s2.iterations, 2);
  }
}

TEST_P(SdpBackend, RefusesWhatItCannotDo) {
  LmiProblem lmi;
  LyapunovMargin(MatrixXd::Identity(2, 2) * -1.0, &lmi);
  VectorXd x0 = VectorXd::Zero(lmi.variables().size()), x;
  SolveRequest req;
  req.accept = [](const VectorXd&) { return true; };
  EXPECT_FALSE(Make(GetParam())->capabilities().accept);
  EXPECT_THROW(Make(GetParam())->Solve(lmi, x0, &x, req), std::invalid_argument);
  SdpOptions bad;
  bad.gap_tolerance = 0.0;
  EXPECT_THROW(Make(GetParam(), bad), std::invalid_argument);
}

// Through the design entry points on the quarter car: the BRL min γ, the BRL at γ = 11 and
// Theorem 1 at (11, 26 ms) (the alternation of SDP half-steps), each certified by the existing
// checks, and each within the tolerance of the barrier's figures.
TEST_P(SdpBackend, QuarterCarDesignsAreCertifiedAndAgreeWithTheBarrier) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions ob, os;
  os.backend = GetParam();
  const DesignResult gb = DesignMinGamma(p, "brl", 0.0, ob);
  const DesignResult gs = DesignMinGamma(p, "brl", 0.0, os);
  ASSERT_TRUE(gb.certified) << gb.summary.message;
  ASSERT_TRUE(gs.certified) << gs.summary.message;
  EXPECT_EQ(gs.summary.backend, GetParam());
  // Both are certified γ found by bisection to min_gamma_tolerance above the solver's minimum.
  EXPECT_NEAR(gs.gamma, gb.gamma, 2.0 * ob.min_gamma_tolerance * gb.gamma);
  const DesignResult bs = Design(p, "brl", 11.0, 0.0, os);
  ASSERT_TRUE(bs.certified) << bs.summary.message;
  const CertificateReport again = CheckBrl(p, bs.K, 11.0, bs.certificate, CertificateOptions());
  EXPECT_TRUE(again.certified) << again.message;
  const DesignResult tb = Design(p, "theorem1", 11.0, 0.026, ob);
  const DesignResult ts = Design(p, "theorem1", 11.0, 0.026, os);
  ASSERT_TRUE(tb.certified) << tb.summary.message;
  ASSERT_TRUE(ts.certified) << ts.summary.message;
  EXPECT_EQ(ts.summary.solver.empty(), false);
  EXPECT_GT(ts.summary.solves, 1);
}

std::string Name(const ::testing::TestParamInfo<Backend>& info) { return ToString(info.param); }

INSTANTIATE_TEST_SUITE_P(Built, SdpBackend, ::testing::ValuesIn(BuiltSdpBackends()), Name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SdpBackend);

TEST(SdpBackends, NamesParseAndTheFactoryBuildsThem) {
  for (Backend b : AllBackends()) EXPECT_EQ(BackendFromString(ToString(b)), b);
  EXPECT_EQ(BackendNames(), "barrier, ipopt, csdp, dsdp, sdpa");
  EXPECT_THROW(BackendFromString("mosek"), std::invalid_argument);
  for (Backend b : {Backend::kCsdp, Backend::kDsdp, Backend::kSdpa}) {
    BackendSettings s;
    s.backend = b;
    if (BackendAvailable(b)) {
      EXPECT_EQ(MakeConvexBackend(s)->kind(), b);
      EXPECT_TRUE(IsGlobalConvexBackend(b));
    } else {
      EXPECT_THROW(MakeConvexBackend(s), std::invalid_argument);
    }
  }
  EXPECT_FALSE(IsGlobalConvexBackend(Backend::kIpopt));
#ifdef TAUSYNTH_EXPECT_ALL_SDP_BACKENDS
  EXPECT_EQ(BuiltSdpBackends().size(), 3u);
#endif
}

}  // namespace
}  // namespace tausynth::synth
