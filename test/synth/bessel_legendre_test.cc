// The Bessel–Legendre hierarchy for a fixed gain (bessel_legendre.h): known answers on the
// classic state-delay example, the modelling against the independent dense certificate, pieces,
// the Ipopt cross-check, and the quarter car's Controller I against sim's exact norm.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "methods/bessel_legendre/bessel_legendre_condition.h"
#include "plant_families.h"
#include "quarter_car_plant.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/hinf_norm.h"
#include "methods/bessel_legendre/bessel_legendre_analysis.h"
#include "tausynth/synth/true_norm.h"
#include "tausynth/synth/bessel_legendre_certificate.h"
#include "tausynth/synth/search.h"
#include "methods/true_norm/true_norm_search.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

// ẋ = A x + A_d x(t − h) as B2 = I, K = A_d (data/examples/state_delay.toml).
Plant StateDelayPlant() {
  Plant p;
  p.A = MatrixXd(2, 2);
  p.A << -2, 0, 0, -0.9;
  p.B2 = MatrixXd::Identity(2, 2);
  p.B1 = MatrixXd::Zero(2, 1);
  p.C1 = MatrixXd::Zero(1, 2);
  p.D12 = MatrixXd::Zero(1, 2);
  return p;
}
MatrixXd StateDelayAd() {
  MatrixXd Ad(2, 2);
  Ad << -1, 0, -1, -1;
  return Ad;
}
// The exact delay margin of the example (sim: crossings of the loop eigenvalues).
constexpr double kStateDelayMargin = 6.17258;

SearchSummary MaxTau(const Plant& p, const MatrixXd& K, double gamma, int order, int pieces, double tol = 1e-4) {
  SearchOptions o;
  o.method = "bessel_legendre";
  o.fixed_gain = K;
  o.design.order = order;
  o.design.pieces = pieces;
  o.tau_tolerance_s = tol;
  o.tau_bar_good_s = 0.1;
  o.tau_bar_bad_s = 8.0;
  return SearchMaxTauBar(p, gamma, o);
}

// The delay bounds of Seuret & Gouaisbaut (2015), Table 1: 4.472 (N = 0, Jensen), 6.059
// (N = 1, Wirtinger), 6.166 (N = 2), 6.1719 (N = 3); exact 6.17258.
TEST(BesselLegendre, StateDelayBoundsPerOrderMatchThePublishedHierarchy) {
  const Plant p = StateDelayPlant();
  const double published[] = {4.472, 6.059, 6.166, 6.1719};
  double last = 0.0;
  for (int N = 0; N <= 3; ++N) {
    const SearchSummary s = MaxTau(p, StateDelayAd(), 1.0, N, 0, 1e-4);
    ASSERT_TRUE(s.has_certified) << "N = " << N << ": " << s.message;
    ASSERT_TRUE(s.design && s.design->certified);
    EXPECT_NEAR(s.best_certified, published[N], 2e-3 * published[N]) << "N = " << N;
    EXPECT_LT(s.best_certified, kStateDelayMargin) << "N = " << N;
    EXPECT_GE(s.best_certified, last - 1e-4) << "the bound grows with N";
    last = s.best_certified;
    // The stored certificate re-checks from the matrices alone.
    const CertificateReport again = CheckBesselLegendre(p, StateDelayAd(), 1.0, N, s.design->breakpoints_s,
                                                        s.design->certificate, CertificateOptions());
    EXPECT_TRUE(again.certified) << again.message;
  }
}

// No order certifies at or beyond the exact delay margin.
TEST(BesselLegendre, StateDelayNothingAtOrBeyondTheExactMargin) {
  const Plant p = StateDelayPlant();
  DesignOptions o;
  for (int N = 0; N <= 4; ++N) {
    o.order = N;
    o.pieces = 8;
    EXPECT_FALSE(Certify(p, "bessel_legendre", StateDelayAd(), 1.0, kStateDelayMargin, o).certified) << N;
    EXPECT_FALSE(Certify(p, "bessel_legendre", StateDelayAd(), 1.0, 1.01 * kStateDelayMargin, o).certified) << N;
  }
}

// The polynomial blocks of the modelling layer equal the certificate's dense matrices at a
// random point (two independent implementations of Φ(τ)), with and without the H∞ channel.
TEST(BesselLegendre, ModelledBlocksEqualTheDenseCertificate) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  for (const Plant& p : {StateDelayPlant(), testing::QuarterCarPlant()}) {
    const int n = p.n(), m = p.m();
    MatrixXd K(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) K(i, j) = N(rng);
    for (int order : {0, 1, 3}) {
      BesselLegendreSpec spec;
      spec.order = order;
      spec.tau_lo = 0.3;
      spec.tau_hi = 0.7;
      spec.K = K;
      spec.gamma = 2.5;
      spec.gamma_ref = 1.0;
      const BesselLegendreCondition cond(p, spec);
      Eigen::VectorXd x(cond.lmi().variables().size());
      for (int i = 0; i < x.size(); ++i) x[i] = N(rng);
      const BesselLegendrePoint pt = cond.AsPoint(x);
      for (int k = 0; k < 2; ++k) {
        const double tau = k == 0 ? spec.tau_lo : spec.tau_hi;
        const MatrixXd dense = BesselLegendreLmi(p, K, spec.gamma, order, tau, pt.P, pt.S, pt.R);
        const MatrixXd model = cond.lmi().InequalityValue(k, x);
        ASSERT_EQ(dense.rows(), model.rows());
        EXPECT_LT((dense - model).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + dense.cwiseAbs().maxCoeff()))
            << "order " << order << ", tau " << tau;
      }
    }
  }
}

// Pieces never lose: the piecewise certificate reaches at least as far as a single piece.
TEST(BesselLegendre, PiecewiseReachesAtLeastAsFarAsOnePiece) {
  const Plant p = StateDelayPlant();
  for (int N : {0, 1, 2}) {
    const SearchSummary one = MaxTau(p, StateDelayAd(), 1.0, N, 1, 1e-3);
    const SearchSummary four = MaxTau(p, StateDelayAd(), 1.0, N, 4, 1e-3);
    ASSERT_TRUE(one.has_certified && four.has_certified);
    EXPECT_GE(four.best_certified, one.best_certified - 1e-3) << N;
    // Greedy: a piece is added only while it extends the cover (N = 0 reaches its pointwise
    // bound with one piece).
    EXPECT_GE(four.design->pieces(), 1);
    EXPECT_LE(four.design->pieces(), 4);
  }
}

// The Ipopt slack-factor NLP agrees with the barrier method on the same LMIs: certified where
// the barrier certifies comfortably, with a margin of the same sign.
TEST(BesselLegendre, IpoptCrossCheck) {
  struct Case {
    Plant p;
    MatrixXd K;
    double gamma, tau;
    int order;
  };
  const std::vector<Case> cases = {
      {StateDelayPlant(), StateDelayAd(), 1.0, 4.0, 0},
      {StateDelayPlant(), StateDelayAd(), 1.0, 5.8, 1},
      {testing::QuarterCarPlant(), testing::ControllerI(), 11.0, 0.05, 1},
      {testing::QuarterCarPlant(), testing::ControllerI(), 11.0, 0.06, 2},
  };
  for (const Case& c : cases) {
    DesignOptions o;
    o.order = c.order;
    o.pieces = 1;
    const DesignResult a = Certify(c.p, "bessel_legendre", c.K, c.gamma, c.tau, o);
    DesignOptions oi = o;
    oi.backend = Backend::kIpopt;
    oi.ipopt.ipopt.max_iterations = 1000;  // the slack-factor NLP from the default start
    const DesignResult b = Certify(c.p, "bessel_legendre", c.K, c.gamma, c.tau, oi);
    EXPECT_TRUE(a.certified) << a.summary.message;
    EXPECT_TRUE(b.certified) << b.summary.message;
    EXPECT_EQ(b.summary.backend, Backend::kIpopt);
    EXPECT_GT(b.margin.raw, 0.0);
  }
  // And both refuse beyond the exact margin.
  DesignOptions oi;
  oi.backend = Backend::kIpopt;
  oi.order = 2;
  oi.pieces = 1;
  EXPECT_FALSE(Certify(StateDelayPlant(), "bessel_legendre", StateDelayAd(), 1.0, 6.2, oi).certified);
}

// Controller I at γ = 11: the certified τ̄ grows with N (one piece: 71.6, 82.4, 90.0, 91.7 ms),
// and at N = 3 with automatic pieces it is within 0.5 % of the delay at which the gain's true
// norm reaches 11 (92.95 ms), never beyond it.
TEST(BesselLegendre, QuarterCarControllerIApproachesItsTrueLimit) {
  const Plant p = testing::QuarterCarPlant();
  const MatrixXd K = testing::ControllerI();
  const TrueNormFigures truth = EvaluateTrueNorm(p, K, 11.0, 0.0);
  ASSERT_GT(truth.tau_limit_s, 0.09);
  ASSERT_LT(truth.tau_limit_s, 0.096);
  double last = 0.0;
  for (int N = 0; N <= 3; ++N) {
    const SearchSummary s = MaxTau(p, K, 11.0, N, 1, 2e-5);
    ASSERT_TRUE(s.has_certified) << N << ": " << s.message;
    EXPECT_GT(s.best_certified, last + 1e-3) << "N = " << N;
    EXPECT_LE(s.best_certified, truth.tau_limit_s) << "N = " << N;
    last = s.best_certified;
  }
  const SearchSummary s = MaxTau(p, K, 11.0, 3, 0, 2e-5);
  ASSERT_TRUE(s.has_certified) << s.message;
  EXPECT_GE(s.best_certified, last);
  EXPECT_GE(s.best_certified, 0.995 * truth.tau_limit_s);
  EXPECT_LE(s.best_certified, truth.tau_limit_s);
}

// A certified γ is never below the true worst-case norm on [0, τ̄].
TEST(BesselLegendre, QuarterCarCertifiedGammaAboveTheTrueNorm) {
  const Plant p = testing::QuarterCarPlant();
  const MatrixXd K = testing::ControllerI();
  for (double tau : {0.026, 0.06}) {
    DesignOptions o;
    const double start = EvaluateTrueNorm(p, K, 0.0, tau, 5).max_norm;
    const DesignResult r = AnalyzeBesselLegendreMinGamma(p, K, tau, o, StopToken(), start, 5e-3);
    ASSERT_TRUE(r.certified) << r.summary.message;
    const TrueNormFigures truth = EvaluateTrueNorm(p, K, r.gamma, tau);
    EXPECT_GE(r.gamma, truth.max_norm) << tau;
    EXPECT_LT(r.gamma, 1.02 * truth.max_norm) << tau;
  }
}

}  // namespace

// A short first piece is thin (the scaled margins fall like (τ̄ ρ)²): on a seeded unstable
// random plant (plant_families.h) with the BRL gain at twice the optimum, γ 1.3 times its
// delay-free norm, the hierarchy certified [0, 50 ms] but nothing at 10, 1 or 0.1 ms, and the
// max-τ̄ search gave no certified point after failing at 17.6, 1.76 and 0.176 ms. A longer
// piece's matrices certify every shorter [0, τ̄] (Φ is convex in τ), so both must now certify:
// every τ̄ re-checked from the stored matrices, true by sim (delay margin beyond τ̄, worst norm on
// [0, τ̄] at most γ), and the search at least Theorem 1's with K fixed, below the exact margin.
TEST(BesselLegendre, ShortIntervalsAndTheSearchCertifyOnAnUnstableRandomPlant) {
  const testing::FamilyPlant fp = testing::DrawPlant(testing::Family::kUnstable, 1);
  const Plant& p = fp.plant;
  DesignOptions o;
  o.random_starts = 0;
  o.order = 2;
  const DesignResult opt = DesignMinGamma(p, "brl", 0.0, o);
  ASSERT_TRUE(opt.certified);
  const DesignResult stab = Design(p, "brl", 2.0 * opt.gamma, 0.0, o);
  ASSERT_TRUE(stab.certified);
  const TrueNormFigures at0 = EvaluateTrueNorm(p, stab.K, 0.0, 0.0, 2);
  const double gamma = 1.3 * at0.max_norm;
  for (double tau : {1e-4, 1e-3, 1e-2}) {
    const DesignResult r = Certify(p, "bessel_legendre", stab.K, gamma, tau, o);
    ASSERT_TRUE(r.certified) << "tau " << tau << ": " << r.certificate_message;
    EXPECT_DOUBLE_EQ(r.tau_bar_s, tau);
    EXPECT_TRUE(CheckBesselLegendre(p, stab.K, gamma, r.order, r.breakpoints_s, r.certificate, o.certificate).certified);
    const TrueNormFigures t = EvaluateTrueNorm(p, stab.K, gamma, tau, 11);
    EXPECT_GT(t.delay_margin_s, tau);
    EXPECT_LE(t.max_norm, gamma * (1.0 + 1e-6));
  }
  SearchOptions so;
  so.fixed_gain = stab.K;
  so.design = o;
  so.tau_bar_good_s = 1e-3;
  so.tau_bar_bad_s = at0.delay_margin_s;
  so.tau_bar_limit_s = 2.0 * at0.delay_margin_s;
  so.tau_tolerance_s = 0.01 * at0.delay_margin_s;
  const SearchSummary t1 = SearchMaxTauBar(p, gamma, so);
  so.method = "bessel_legendre";
  const SearchSummary bl = SearchMaxTauBar(p, gamma, so);
  ASSERT_TRUE(t1.has_certified);
  ASSERT_TRUE(bl.has_certified) << bl.BriefReport();
  EXPECT_GE(bl.best_certified, t1.best_certified);
  EXPECT_LT(bl.best_certified, at0.delay_margin_s);
  const TrueNormFigures t = EvaluateTrueNorm(p, stab.K, gamma, bl.best_certified, 21);
  EXPECT_LE(t.max_norm, gamma * (1.0 + 1e-6));
}

}  // namespace tausynth::synth
