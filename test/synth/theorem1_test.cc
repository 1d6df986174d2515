// Theorem 1 (Eqs. 7, 8 ⇔ 27, 19) on the quarter car and the fixed-gain analysis (condition 3).
#include <gtest/gtest.h>

#include <limits>

#include "quarter_car_plant.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

void ExpectIndependentlyCertified(const Plant& p, const DesignResult& r) {
  const CertificateReport again =
      CheckTheorem1(p, r.K, r.gamma, r.tau_bar_s, r.certificate, CertificateOptions());
  EXPECT_TRUE(again.certified) << again.message;
  for (const char* name : {"P", "X", "Y", "Z", "Q", "L", "R", "W", "M", "N", "V"})
    EXPECT_EQ(r.certificate.count(name), 1u) << name;
  EXPECT_EQ(again.checks.size(), 10u);
}

TEST(Theorem1, QuarterCarGamma11Tau26msIsCertified) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.seed_gains.push_back(testing::ControllerI());  // the paper's gain as one start
  const DesignResult r = Design(p, Method::kTheorem1, 11.0, 0.026, o);
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_GT(r.margin.raw, 0.0);
  EXPECT_GT(r.margin.relative, 0.0);
  ExpectIndependentlyCertified(p, r);
}

// The NLP of DESIGN.md (Cholesky and slack factors, Eqs. 7, 8) in Ipopt, from the paper's gain,
// is certified at the same point, with a margin within a factor of two of the alternation's.
TEST(Theorem1, QuarterCarGamma11Tau26msByTheIpoptNlp) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.brl_seed = false;
  o.seed_gains.push_back(testing::ControllerI());
  DesignOptions nlp = o;
  nlp.backend = Backend::kIpopt;
  const DesignResult a = Design(p, Method::kTheorem1, 11.0, 0.026, nlp);
  ASSERT_TRUE(a.certified) << a.summary.message;
  EXPECT_GT(a.summary.ipopt_iterations, 0);
  EXPECT_EQ(a.summary.backend, Backend::kIpopt);
  ExpectIndependentlyCertified(p, a);
  const DesignResult b = Design(p, Method::kTheorem1, 11.0, 0.026, o);
  ASSERT_TRUE(b.certified) << b.summary.message;
  EXPECT_GT(a.margin.relative, 0.5 * b.margin.relative);
  EXPECT_LT(a.margin.relative, 2.0 * b.margin.relative);
}

// The largest τ̄ the outer search needs: warm-started from the 26 ms design (a τ̄ continuation
// in one step), Theorem 1 certifies γ = 11 at τ̄ = 44 ms.
TEST(Theorem1, QuarterCarGamma11Tau44msIsCertifiedFromThe26msDesign) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.seed_gains.push_back(testing::ControllerI());
  const DesignResult r26 = Design(p, Method::kTheorem1, 11.0, 0.026, o);
  ASSERT_TRUE(r26.certified) << r26.summary.message;
  const DesignResult r = Design(p, Method::kTheorem1, 11.0, 0.044, o, &r26);
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_DOUBLE_EQ(r.tau_bar_s, 0.044);
  EXPECT_GT(r.margin.raw, 0.0);
  ExpectIndependentlyCertified(p, r);
}

// Min γ at τ̄ = 26 ms: below the paper's γ = 11, and at most 8.7 (local optimum ≈ 8.66).
TEST(Theorem1, QuarterCarMinGammaAtTau26msIsAtMost8p7) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.seed_gains.push_back(testing::ControllerI());
  const DesignResult r26 = Design(p, Method::kTheorem1, 11.0, 0.026, o);
  ASSERT_TRUE(r26.certified) << r26.summary.message;
  const DesignResult g = DesignMinGamma(p, Method::kTheorem1, 0.026, o, &r26);
  ASSERT_TRUE(g.certified) << g.summary.message;
  EXPECT_LE(g.gamma, 8.7);
  EXPECT_GT(g.gamma, 5.0);  // above the delay-free BRL optimum (≈ 5.16): Theorem 1 is a bound
  ExpectIndependentlyCertified(p, g);
}

TEST(FixedGain, ControllerIIsCertifiedAtGamma11Tau20ms) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = AnalyzeFixedGain(p, testing::ControllerI(), 11.0, 0.020, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_EQ(r.K, testing::ControllerI());
  ExpectIndependentlyCertified(p, r);
}

// The published gain, at the published design point (the convex barrier solve; no stall).
TEST(FixedGain, ControllerIIsCertifiedAtGamma11Tau26ms) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = AnalyzeFixedGain(p, testing::ControllerI(), 11.0, 0.026, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  ExpectIndependentlyCertified(p, r);
}

// The fixed-gain analysis is convex (an LMI); its margin at the paper's gain is well positive at
// every τ̄ up to 26 ms and decreases with τ̄ (the feasible sets are nested: (27) at τ̄ and the
// same P, …, with Z scaled covers smaller τ̄). Min γ is certified below 11 at 26 ms.
TEST(FixedGain, ControllerIMarginIsPositiveAndDecreasingInTau) {
  const Plant p = testing::QuarterCarPlant();
  double previous = std::numeric_limits<double>::infinity();
  for (double tau : {0.005, 0.010, 0.015, 0.020, 0.026}) {
    const DesignResult r = AnalyzeFixedGain(p, testing::ControllerI(), 11.0, tau, DesignOptions());
    ASSERT_TRUE(r.certified) << tau << ": " << r.summary.message;
    EXPECT_GT(r.margin.raw, 0.0);
    EXPECT_LE(r.margin.raw, previous * (1.0 + 1e-6)) << tau;
    previous = r.margin.raw;
  }
  const DesignResult g = AnalyzeFixedGainMinGamma(p, testing::ControllerI(), 0.026, DesignOptions());
  ASSERT_TRUE(g.certified) << g.summary.message;
  EXPECT_LT(g.gamma, 11.0);
  ExpectIndependentlyCertified(p, g);
}

TEST(FixedGain, StateDelaySystemPureStability) {
  // ẋ = A x + A_d x(t − h): B2 = I, K = A_d, no B1, C1, D12. Stable for all h ≤ h̄ when
  // A + A_d is Hurwitz and A_d is small (here a classical example, delay margin ≈ 6.17 s).
  Plant p;
  p.A = Eigen::MatrixXd(2, 2);
  p.A << -2.0, 0.0, 0.0, -0.9;
  p.B2 = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Ad(2, 2);
  Ad << -1.0, 0.0, -1.0, -1.0;
  const DesignResult r = AnalyzeFixedGain(p, Ad, 1.0, 0.5, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_GT(r.margin.raw, 0.0);
  // No false certificate: the independent check agrees.
  ExpectIndependentlyCertified(p, r);
}

TEST(FixedGain, DestabilisingGainIsNotCertified) {
  const Plant p = testing::QuarterCarPlant();
  Eigen::MatrixXd K = -testing::ControllerI() * 20.0;  // wrong sign, far too large
  DesignOptions o;
  o.random_starts = 0;
  o.ipopt.ipopt.max_iterations = 100;
  DesignResult r;
  ASSERT_NO_THROW(r = AnalyzeFixedGain(p, K, 11.0, 0.026, o));
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.summary.message.empty());
}

TEST(Theorem1, InvalidCallsThrow) {
  const Plant p = testing::QuarterCarPlant();
  EXPECT_THROW(Design(p, Method::kTheorem1, 11.0, 0.0, DesignOptions()), std::invalid_argument);
  EXPECT_THROW(AnalyzeFixedGain(p, Eigen::MatrixXd::Ones(2, 4), 11.0, 0.02, DesignOptions()),
               std::invalid_argument);
  EXPECT_EQ(MethodFromString(ToString(Method::kFixedGain)), Method::kFixedGain);
  EXPECT_THROW(MethodFromString("lqr"), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
