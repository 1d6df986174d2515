// The bounded real lemma (delay ignored, the paper's Controller II) on the quarter car:
// certificates, agreement of the minimal γ with an independent Riccati / Hamiltonian bisection,
// and clean statuses. The seeded random-plant catalogue is backend_catalogue_test.cc.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "plant_families.h"
#include "quarter_car_plant.h"
#include "riccati_reference.h"
#include "sim_norm.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

TEST(Brl, QuarterCarAtGamma11IsCertified) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = Design(p, "brl", 11.0, 0.0, DesignOptions());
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
  const DesignResult r = DesignMinGamma(p, "brl", 0.0, DesignOptions());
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
  nlp.backend = Backend::kIpopt;
  const DesignResult a = Design(p, "brl", 11.0, 0.0, nlp);
  const DesignResult b = Design(p, "brl", 11.0, 0.0, DesignOptions());
  ASSERT_TRUE(a.certified) << a.summary.message;
  ASSERT_TRUE(b.certified) << b.summary.message;
  // Each result names the backend that ran it; only the Ipopt one carries Ipopt's details.
  EXPECT_EQ(a.summary.backend, Backend::kIpopt);
  EXPECT_GT(a.summary.ipopt_iterations, 0);
  EXPECT_EQ(a.summary.newton_steps, 0);
  ASSERT_TRUE(a.summary.ipopt.has_value());
  EXPECT_EQ(a.summary.ipopt->solver_return, IpoptSolverReturn::kSuccess);
  EXPECT_EQ(b.summary.backend, Backend::kBarrier);
  EXPECT_EQ(b.summary.ipopt_iterations, 0);
  EXPECT_GT(b.summary.newton_steps, 0);
  EXPECT_FALSE(b.summary.ipopt.has_value());
  EXPECT_EQ(b.summary.FullReport().find("Ipopt return"), std::string::npos);
  EXPECT_NEAR(a.margin.relative, b.margin.relative, 0.01 * b.margin.relative);
  const double ref = testing::RiccatiOptimalGamma(p);
  const DesignResult m = DesignMinGamma(p, "brl", 0.0, nlp);
  ASSERT_TRUE(m.certified) << m.summary.message;
  EXPECT_GE(m.gamma, ref * (1 - 1e-6));
  EXPECT_LT(m.gamma, ref * 1.005) << "riccati " << ref;
}

TEST(Brl, GammaBelowTheOptimumIsNotCertified) {
  const Plant p = testing::QuarterCarPlant();
  const double ref = testing::RiccatiOptimalGamma(p);
  DesignResult r;
  ASSERT_NO_THROW(r = Design(p, "brl", 0.9 * ref, 0.0, DesignOptions()));
  EXPECT_FALSE(r.certified);
  // The barrier method solved it to its optimum, which is infeasible: a negative margin and
  // the barrier's own status, no Ipopt status.
  EXPECT_EQ(r.summary.backend, Backend::kBarrier);
  EXPECT_EQ(r.summary.termination, SolveTermination::kConverged);
  EXPECT_FALSE(r.summary.ipopt.has_value());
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
  ASSERT_NO_THROW(r = Design(p, "brl", 10.0, 0.0, DesignOptions()));
  EXPECT_FALSE(r.certified);
  // Diagnosed before any solve (the PBH test, plant.h): no solve runs, and the reason names the mode.
  EXPECT_EQ(r.summary.termination, SolveTermination::kNotRun);
  EXPECT_EQ(r.summary.solves, 0);
  EXPECT_NE(r.diagnosis.find("uncontrollable from u"), std::string::npos) << r.diagnosis;
  EXPECT_FALSE(r.summary.message.empty());
}

TEST(Brl, IterationLimitGivesACleanStatus) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.ipopt.ipopt.max_iterations = 2;
  o.random_starts = 0;
  o.backend = Backend::kIpopt;
  const DesignResult r = Design(p, "brl", 11.0, 0.0, o);
  EXPECT_EQ(r.summary.termination, SolveTermination::kIterationLimit);
  ASSERT_TRUE(r.summary.ipopt.has_value());
  EXPECT_EQ(r.summary.ipopt->solver_return, IpoptSolverReturn::kMaxiterExceeded);
  EXPECT_LE(r.summary.ipopt_iterations, 2 * r.summary.solves);
  EXPECT_FALSE(r.certified);
  // The same limit on the barrier: its Newton-step cap ends the solve with a status.
  DesignOptions b;
  b.barrier.max_newton_steps = 3;
  const DesignResult rb = Design(p, "brl", 11.0, 0.0, b);
  EXPECT_EQ(rb.summary.termination, SolveTermination::kIterationLimit);
  EXPECT_EQ(rb.summary.iterations, 3);
}

// Cheap control (D12 = 0, plant_families.h): the margin of the BRL saturates while the gain
// grows, so the max-margin optimum is not unique, and the warm start from the first phase's
// γ = 10 ended at points whose Jacobi-scaled block failed the certificate: min γ came back as
// exactly 10 on four of six plants. Each answer must now be certified, below that fallback, and
// not below the true norm of its own gain (sim's delay-free H∞ norm, an independent method);
// where the regularised Riccati reference (D12 extended by √ε I, an upper bound of the
// infimum) is finite, min γ is within 2 % of it on the plant where it is attained (seed 1).
TEST(Brl, MinGammaOnCheapControlPlantsIsNotTheFirstPhaseFallback) {
  for (int i = 0; i < 6; ++i) {
    const testing::FamilyPlant fp = testing::DrawPlant(testing::Family::kCheapControl, i);
    const Plant& p = fp.plant;
    DesignOptions o;
    o.random_starts = 0;
    const DesignResult r = DesignMinGamma(p, "brl", 0.0, o);
    ASSERT_TRUE(r.certified) << fp.name() << ": " << r.certificate_message;
    EXPECT_LT(r.gamma, 9.99) << fp.name();
    const sim::HinfNormResult h = testing::SimHinfNorm(p, r.K, 0.0);
    EXPECT_TRUE(h.stable) << fp.name();
    EXPECT_LE(h.norm, r.gamma * (1.0 + 1e-6)) << fp.name();
  }
  const testing::FamilyPlant fp = testing::DrawPlant(testing::Family::kCheapControl, 1);
  DesignOptions o;
  o.random_starts = 0;
  const DesignResult r = DesignMinGamma(fp.plant, "brl", 0.0, o);
  EXPECT_LE(r.gamma, 1.02 * testing::RiccatiOptimalGamma(fp.plant));
}

// Nearly uncontrollable plants (plant_families.h: a mode that B2 reaches only by 1e-3, not
// aligned with the state axes). At γ = 9000, 2.7 times the Riccati optimum 3378 of seed 2, the
// LMIs are proven negative definite, but their Jacobi-scaled margins in the state coordinates
// are about 2e-9, below eps 1e-7 (L spans 10¹⁰ along the weak mode and no diagonal scaling
// aligns it). In the Lyapunov coordinates of L the same point has a margin of 1e-4 or more.
// With those coordinates switched off the message must say that the check failed for the margin,
// not for definiteness; with them the point certifies, its gain's norm is below γ, and min γ is
// within 1 % of the Riccati optimum (it was 10000, uncertified, on seed 2 and 1000 on seed 5).
TEST(Brl, NearlyUncontrollablePlantsCertifyInLyapunovCoordinates) {
  const testing::FamilyPlant fp = testing::DrawPlant(testing::Family::kNearlyUncontrollable, 2);
  DesignOptions o;
  o.random_starts = 0;
  DesignOptions state_only = o;
  state_only.certificate.lyapunov_coordinates = false;
  const DesignResult thin = Design(fp.plant, "brl", 9000.0, 0.0, state_only);
  EXPECT_FALSE(thin.certified);
  EXPECT_NE(thin.certificate_message.find("proven negative definite"), std::string::npos) << thin.certificate_message;
  for (const CertificateCheck& c : thin.checks) {
    EXPECT_TRUE(c.proven) << c.name;
    EXPECT_LT(c.max_eig_scaled, 0.0) << c.name;
    EXPECT_GT(c.max_eig_scaled, -1e-7) << c.name;
    EXPECT_EQ(c.coordinates, "state") << c.name;
  }
  const DesignResult r = Design(fp.plant, "brl", 9000.0, 0.0, o);
  ASSERT_TRUE(r.certified) << r.certificate_message;
  ASSERT_FALSE(r.checks.empty());
  EXPECT_EQ(r.checks[0].name, "BRL");
  EXPECT_EQ(r.checks[0].coordinates, "lyapunov");
  EXPECT_LT(r.checks[0].max_eig_scaled, -1e-5);
  const sim::HinfNormResult h = testing::SimHinfNorm(fp.plant, r.K, 0.0);
  EXPECT_TRUE(h.stable);
  EXPECT_LE(h.norm, 9000.0 * (1.0 + 1e-6));
  // The same check from the stored matrices alone gives the same verdict and margin.
  const CertificateReport again = CheckBrl(fp.plant, r.K, 9000.0, r.certificate, CertificateOptions());
  EXPECT_TRUE(again.certified) << again.message;
  EXPECT_DOUBLE_EQ(again.checks[0].max_eig_scaled, r.checks[0].max_eig_scaled);

  // Seed 28 needs cond(L) ~ 5e14 within 1 %, past what L stored in the original coordinates
  // represents (K = V L⁻¹ and −L ≻ 0 are lost to rounding there): 1.13 % above, bounded at 2 %.
  for (int seed : {0, 2, 5, 10, 28}) {
    const testing::FamilyPlant f = testing::DrawPlant(testing::Family::kNearlyUncontrollable, seed);
    const double ref = testing::RiccatiOptimalGamma(f.plant);
    const DesignResult m = DesignMinGamma(f.plant, "brl", 0.0, o);
    ASSERT_TRUE(m.certified) << f.name() << ": " << m.certificate_message;
    const sim::HinfNormResult hm = testing::SimHinfNorm(f.plant, m.K, 0.0);
    EXPECT_TRUE(hm.stable) << f.name();
    EXPECT_LE(hm.norm, m.gamma * (1.0 + 1e-6)) << f.name();
    EXPECT_LE(m.gamma, (seed == 28 ? 1.02 : 1.01) * ref) << f.name() << " riccati " << ref;
    EXPECT_GE(m.gamma, hm.norm) << f.name();
  }
}

TEST(Brl, InvalidCallsThrow) {
  const Plant p = testing::QuarterCarPlant();
  EXPECT_THROW(Design(p, "brl", -1.0, 0.0, DesignOptions()), std::invalid_argument);
  EXPECT_THROW(Design(p, "fixed_gain", 11.0, 0.0, DesignOptions()), std::invalid_argument);  // certifies, designs nothing
  EXPECT_THROW(Design(p, "no_such_method", 11.0, 0.0, DesignOptions()), std::invalid_argument);
  Plant bad = p;
  bad.B2 = Eigen::MatrixXd::Ones(3, 1);
  EXPECT_THROW(Design(bad, "brl", 11.0, 0.0, DesignOptions()), std::invalid_argument);
  DesignOptions o;
  o.ipopt.cholesky_delta = 0.0;
  EXPECT_THROW(Design(p, "brl", 11.0, 0.0, o), std::invalid_argument);
  DesignOptions alt;
  alt.backend = static_cast<Backend>(99);  // no such backend
  std::string why;
  EXPECT_FALSE(alt.IsValid(&why));
  EXPECT_NE(why.find("options.backend"), std::string::npos) << why;
  DesignOptions gap;
  gap.alternation.barrier.gap_tolerance = -1.0;
  EXPECT_FALSE(gap.IsValid(&why));
  EXPECT_NE(why.find("options.alternation.barrier.gap_tolerance"), std::string::npos) << why;
}

}  // namespace
}  // namespace tausynth::synth
