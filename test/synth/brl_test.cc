// The bounded real lemma (delay ignored, the paper's Controller II) on the quarter car and on a
// catalogue of seeded random plants: certificates, and agreement of the minimal γ with an
// independent Riccati / Hamiltonian bisection.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "quarter_car_plant.h"
#include "riccati_reference.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

TEST(Brl, QuarterCarAtGamma11IsCertified) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = Design(p, Method::kBrl, 11.0, 0.0, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_GT(r.margin.raw, 0.0);
  EXPECT_GT(r.margin.relative, 0.0);
  // The certificate is re-checkable from the returned matrices alone.
  const CertificateReport again = CheckBrl(p, r.K, 11.0, r.certificate, CertificateOptions());
  EXPECT_TRUE(again.certified) << again.message;
  // And the gain stabilises the delay-free loop.
  Eigen::EigenSolver<Eigen::MatrixXd> es(p.A + p.B2 * r.K);
  EXPECT_LT(es.eigenvalues().real().maxCoeff(), 0.0);
}

TEST(Brl, QuarterCarMinimalGammaMatchesRiccati) {
  const Plant p = testing::QuarterCarPlant();
  const double ref = testing::RiccatiOptimalGamma(p);
  const DesignResult r = DesignMinGamma(p, Method::kBrl, 0.0, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_GE(r.gamma, ref * (1 - 1e-6));  // no certificate below the optimum
  EXPECT_LT(r.gamma, ref * 1.005) << "riccati " << ref;
  // The delay-free optimum bounds the delayed design from below (Theorem 1 at τ̄ → 0).
  EXPECT_GT(ref, 5.0);
}

// Two independent solvers of the same convex problem: the slack-factor NLP in Ipopt and the
// barrier method agree on the BRL margin at γ = 11, and the NLP's minimal γ matches Riccati.
TEST(Brl, IpoptNlpAgreesWithTheBarrierAndRiccati) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions nlp;
  nlp.convex_by_barrier = false;
  const DesignResult a = Design(p, Method::kBrl, 11.0, 0.0, nlp);
  const DesignResult b = Design(p, Method::kBrl, 11.0, 0.0, DesignOptions());
  ASSERT_TRUE(a.certified) << a.summary.message;
  ASSERT_TRUE(b.certified) << b.summary.message;
  EXPECT_GT(a.summary.total_ipopt_iterations, 0);
  EXPECT_EQ(b.summary.total_ipopt_iterations, 0);
  EXPECT_NEAR(a.margin.relative, b.margin.relative, 0.01 * b.margin.relative);
  const double ref = testing::RiccatiOptimalGamma(p);
  const DesignResult m = DesignMinGamma(p, Method::kBrl, 0.0, nlp);
  ASSERT_TRUE(m.certified) << m.summary.message;
  EXPECT_GE(m.gamma, ref * (1 - 1e-6));
  EXPECT_LT(m.gamma, ref * 1.005) << "riccati " << ref;
}

TEST(Brl, GammaBelowTheOptimumIsNotCertified) {
  const Plant p = testing::QuarterCarPlant();
  const double ref = testing::RiccatiOptimalGamma(p);
  DesignResult r;
  ASSERT_NO_THROW(r = Design(p, Method::kBrl, 0.9 * ref, 0.0, DesignOptions()));
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.summary.ipopt_status.empty());
  EXPECT_LE(r.margin.raw, 0.0);
}

TEST(Brl, UnstabilisablePlantGivesACleanStatus) {
  // An unstable mode (λ = +1) that B2 does not reach.
  Plant p;
  p.A = Eigen::MatrixXd::Zero(2, 2);
  p.A << 1.0, 0.0, 0.0, -1.0;
  p.B1 = Eigen::MatrixXd::Ones(2, 1);
  p.B2 = Eigen::MatrixXd(2, 1);
  p.B2 << 0.0, 1.0;
  p.C1 = Eigen::MatrixXd::Identity(2, 2);
  p.D12 = Eigen::MatrixXd::Zero(2, 1);
  DesignResult r;
  ASSERT_NO_THROW(r = Design(p, Method::kBrl, 10.0, 0.0, DesignOptions()));
  EXPECT_FALSE(r.certified);
  EXPECT_NE(r.summary.termination, NlpTermination::kNotRun);
  EXPECT_FALSE(r.summary.message.empty());
}

TEST(Brl, IterationLimitGivesACleanStatus) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.ipopt.max_iterations = 2;
  o.random_starts = 0;
  o.convex_by_barrier = false;  // the Ipopt path
  const DesignResult r = Design(p, Method::kBrl, 11.0, 0.0, o);
  EXPECT_EQ(r.summary.termination, NlpTermination::kIterationLimit);
  EXPECT_EQ(r.summary.ipopt_status, "MAXITER_EXCEEDED");
  EXPECT_FALSE(r.certified);
}

TEST(Brl, InvalidCallsThrow) {
  const Plant p = testing::QuarterCarPlant();
  EXPECT_THROW(Design(p, Method::kBrl, -1.0, 0.0, DesignOptions()), std::invalid_argument);
  EXPECT_THROW(Design(p, Method::kFixedGain, 11.0, 0.0, DesignOptions()), std::invalid_argument);
  Plant bad = p;
  bad.B2 = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(Design(bad, Method::kBrl, 11.0, 0.0, DesignOptions()), std::invalid_argument);
  DesignOptions o;
  o.cholesky_delta = 0.0;
  EXPECT_THROW(Design(p, Method::kBrl, 11.0, 0.0, o), std::invalid_argument);
}

// A seeded random stabilisable plant: n states, m inputs, D12 of full column rank.
Plant RandomPlant(int n, int m, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = N(*rng);
    return M;
  };
  Plant p;
  p.A = rnd(n, n);
  p.B1 = rnd(n, 1 + (n % 2));
  p.B2 = rnd(n, m);
  const int q = 2 + m;
  p.C1 = Eigen::MatrixXd::Zero(q, n);
  p.C1.topRows(2) = rnd(2, n);
  p.D12 = Eigen::MatrixXd::Zero(q, m);
  p.D12.bottomRows(m) = Eigen::MatrixXd::Identity(m, m) + 0.3 * rnd(m, m);
  p.D12.topRows(2) = 0.2 * rnd(2, m);  // a cross term C1ᵀD12 ≠ 0
  return p;
}

TEST(Brl, CatalogueMinimalGammaMatchesRiccatiAndNoFalseCertificate) {
  std::mt19937_64 rng(20240611);
  int certified = 0;
  for (int k = 0; k < 20; ++k) {
    const int n = 2 + k % 5, m = 1 + (k / 5) % 2;
    const Plant p = RandomPlant(n, m, &rng);
    const double ref = testing::RiccatiOptimalGamma(p);
    const DesignResult r = DesignMinGamma(p, Method::kBrl, 0.0, DesignOptions());
    SCOPED_TRACE("plant " + std::to_string(k) + " n=" + std::to_string(n) + " m=" + std::to_string(m));
    // Every minimal γ is certified, achievable by the independent Riccati test (no false
    // certificate) and close to the optimum.
    ASSERT_TRUE(r.certified) << r.summary.message;
    EXPECT_TRUE(testing::RiccatiGammaFeasible(p, r.gamma * (1 + 1e-9)));
    EXPECT_GE(r.gamma, ref * (1 - 1e-6));
    if (r.gamma < ref * 1.01) ++certified;
    // The minimal γ the min-γ solve reaches (a point with a positive NLP margin) is within 1 %
    // of Riccati on every plant, and never below it.
    EXPECT_GE(r.summary.solver_min_gamma, ref * (1 - 1e-6));
    EXPECT_LT(r.summary.solver_min_gamma, ref * 1.01) << "riccati " << ref;
    EXPECT_LE(r.summary.solver_min_gamma, r.gamma);
    const CertificateReport again = CheckBrl(p, r.K, r.gamma, r.certificate, CertificateOptions());
    EXPECT_TRUE(again.certified) << again.message;
    // Below the optimum nothing may be certified.
    const DesignResult below = Design(p, Method::kBrl, 0.97 * ref, 0.0, DesignOptions());
    EXPECT_FALSE(below.certified);
    EXPECT_LE(below.margin.raw, 0.0);
  }
  // Known limit: plant 13 (γ* ≈ 280; an unstable mode that B2 nearly cannot reach). Near γ*
  // every feasible L is nearly singular in a direction off the axes: at 1.01 γ* the largest
  // margin the convex problem has is a Jacobi-scaled λ_max of −L of about −4e-9, below the
  // certificate's 1e-7 resolution, so its certified γ is 1.6 γ*. The certificate is not
  // relaxed for it (its min-γ solve itself reaches γ* within 1 %, asserted above). The other 19
  // are certified within 1 % (plant 14, the next hardest, at 0.5 %).
  EXPECT_GE(certified, 19);
}

// The same catalogue through the other backend, the slack-factor NLP in Ipopt: no false
// certificate, no reached γ below the optimum (its margin is what the blocks give, not Ipopt's
// t), and the minimal γ within 1 % of Riccati on most plants. Measured: 17 of 20; plants 2, 13
// and 14 (γ* ≈ 39, 280, 550) end at 1.14, 3.6 (not certified) and 1.8 γ*, where the barrier
// method gets 1.001, 1.6 and 1.005.
TEST(Brl, CatalogueThroughTheIpoptNlp) {
  std::mt19937_64 rng(20240611);
  DesignOptions nlp;
  nlp.convex_by_barrier = false;
  int close = 0;
  for (int k = 0; k < 20; ++k) {
    const int n = 2 + k % 5, m = 1 + (k / 5) % 2;
    const Plant p = RandomPlant(n, m, &rng);
    const double ref = testing::RiccatiOptimalGamma(p);
    const DesignResult r = DesignMinGamma(p, Method::kBrl, 0.0, nlp);
    SCOPED_TRACE("plant " + std::to_string(k) + " n=" + std::to_string(n) + " m=" + std::to_string(m));
    EXPECT_GT(r.summary.total_ipopt_iterations, 0);
    if (r.certified) {
      EXPECT_TRUE(testing::RiccatiGammaFeasible(p, r.gamma * (1 + 1e-9)));
      EXPECT_GE(r.gamma, ref * (1 - 1e-6));
      EXPECT_TRUE(CheckBrl(p, r.K, r.gamma, r.certificate, CertificateOptions()).certified);
      if (r.gamma < ref * 1.01) ++close;
    }
    if (std::isfinite(r.summary.solver_min_gamma)) EXPECT_GE(r.summary.solver_min_gamma, ref * (1 - 1e-6));
    const DesignResult below = Design(p, Method::kBrl, 0.97 * ref, 0.0, nlp);
    EXPECT_FALSE(below.certified);
    EXPECT_LE(below.margin.raw, 0.0);
  }
  EXPECT_GE(close, 16);
}

}  // namespace
}  // namespace tausynth::synth
