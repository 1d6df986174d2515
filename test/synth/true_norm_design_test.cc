// The bessel_legendre design (true_norm_design.h) on the quarter car: gains found on the true
// delayed-loop norm, certified by the hierarchy, checked against sim's exact figures.
#include <gtest/gtest.h>

#include <cmath>

#include "quarter_car_plant.h"
#include "sim_norm.h"
#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/hinf_norm.h"
#include "tausynth/synth/true_norm.h"
#include "tausynth/synth/bessel_legendre_certificate.h"
#include "tausynth/synth/search.h"
#include "methods/true_norm/true_norm_search.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

DesignOptions QuarterCarOptions() {
  DesignOptions o;
  MatrixXd k2(1, 4);
  k2 << -89220, -1447, -36650, 1491;  // Controller II
  o.seed_gains = {testing::ControllerI(), k2};
  return o;
}

// The gradient of the norm at its peak against central differences of σ_max(H(jω*)) at that
// peak (Danskin: where the peak is simple, the sup's derivative is the one at fixed ω*; the
// sup itself, as sim's sweep returns it, is only accurate to about 1e-6 relative, too coarse for
// finite differences).
TEST(TrueNorm, PeakGradientMatchesFiniteDifferences) {
  const Plant p = testing::QuarterCarPlant();
  const MatrixXd K = testing::ControllerI();
  const sim::DelayedPlant g = testing::SimPlant(p);
  const sim::PlantOutputs z = testing::SimOutputs(p);
  for (double tau : {0.0, 0.03, 0.08}) {
    MatrixXd G;
    const double j0 = TrueNormAndGradient(p, K, tau, &G);
    ASSERT_TRUE(std::isfinite(j0));
    const double w = sim::DelayedHinfNormAssumingStable(g, z, K, tau).peak_omega_rad_s;
    ASSERT_TRUE(std::isfinite(w));
    EXPECT_NEAR(sim::ClosedLoopResponse(g, z, K, tau, w).norm(), j0, 1e-9 * j0);
    for (int j = 0; j < K.cols(); ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(K(0, j)));
      MatrixXd Kp = K, Km = K;
      Kp(0, j) += h;
      Km(0, j) -= h;
      const double fd =
          (sim::ClosedLoopResponse(g, z, Kp, tau, w).norm() - sim::ClosedLoopResponse(g, z, Km, tau, w).norm()) / (2 * h);
      EXPECT_NEAR(G(0, j), fd, 1e-4 * std::abs(fd) + 1e-12 * j0 / h) << "tau " << tau << ", entry " << j;
    }
  }
  // Minimising from Controller I lowers the worst-case norm on [0, 30 ms].
  const double before = EvaluateTrueNorm(p, K, 0.0, 0.03, 21).max_norm;
  const TrueNormGain best = MinimizeTrueNorm(p, 0.03, {{"c1", K}}, TrueNormOptions());
  ASSERT_TRUE(best.found);
  EXPECT_LT(best.max_norm, 0.95 * before);
  EXPECT_NEAR(EvaluateTrueNorm(p, best.K, 0.0, 0.03, 41).max_norm, best.max_norm, 2e-3 * best.max_norm);
}

// Designed gain at τ̄ = 26 ms: certified γ ≤ 5.6 and within 2 % of that gain's true worst-case
// norm (Theorem 1: 8.57; the paper: 11; the delay-free optimum 5.160).
TEST(TrueNorm, QuarterCarMinGammaAt26ms) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = DesignMinGamma(p, "bessel_legendre", 0.026, QuarterCarOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  ASSERT_TRUE(r.true_norm.has_value());
  EXPECT_LE(r.gamma, 5.6);
  EXPECT_GE(r.gamma, r.true_norm->max_norm);
  EXPECT_LE(r.gamma, 1.02 * r.true_norm->max_norm);
  EXPECT_GT(r.true_norm->delay_margin_s, 0.026);
  EXPECT_TRUE(CheckBesselLegendre(p, r.K, r.gamma, r.order, r.breakpoints_s, r.certificate, CertificateOptions()).certified);
}

// Designed gain at γ = 11: certified τ̄ ≥ 125 ms (Theorem 1: 44 ms; the paper: 26 ms), never
// beyond the gain's true limit.
TEST(TrueNorm, QuarterCarMaxTauBarAtGamma11) {
  const Plant p = testing::QuarterCarPlant();
  SearchOptions so;
  so.design = QuarterCarOptions();
  so.method = "bessel_legendre";
  const SearchSummary s = SearchMaxTauBar(p, 11.0, so);
  ASSERT_TRUE(s.has_certified) << s.message;
  ASSERT_TRUE(s.design && s.design->certified);
  EXPECT_GE(s.best_certified, 0.125);
  ASSERT_TRUE(s.design->true_norm.has_value());
  const TrueNormFigures truth = EvaluateTrueNorm(p, s.design->K, 11.0, s.best_certified, 81);
  EXPECT_LE(truth.max_norm, 11.0);
  EXPECT_GT(truth.delay_margin_s, s.best_certified);
  EXPECT_LE(s.best_certified, truth.tau_limit_s);
}

// The bessel_legendre frontier of reproduce (quarter car, 0 … 44.1 ms): each point starts from
// the last point's gain alone, and where that did not certify the point was left empty (3 of 6
// certified), although the cold design certifies 5.46 at 26.5 ms. Every point must now certify,
// γ must not fall as τ̄ grows, and each must be at least the gain's true worst-case norm.
TEST(TrueNorm, QuarterCarFrontierCertifiesEveryPoint) {
  const Plant p = testing::QuarterCarPlant();
  SearchOptions so;
  so.design = QuarterCarOptions();
  so.method = "bessel_legendre";
  const FrontierSummary f = Frontier(p, {0.0, 0.0088237, 0.0176474, 0.0264711}, so);
  ASSERT_EQ(f.points.size(), 4u);
  EXPECT_EQ(f.certified_points, 4);
  double last = 0.0;
  for (const FrontierPoint& pt : f.points) {
    ASSERT_TRUE(pt.design.certified) << pt.tau_bar_s;
    EXPECT_GE(pt.design.gamma, last * (1.0 - 1e-9)) << pt.tau_bar_s;
    last = pt.design.gamma;
    const TrueNormFigures t = EvaluateTrueNorm(p, pt.design.K, pt.design.gamma, pt.tau_bar_s, 21);
    EXPECT_LE(t.max_norm, pt.design.gamma * (1.0 + 1e-6)) << pt.tau_bar_s;
  }
  EXPECT_LE(f.points.back().design.gamma, 5.6);
}

}  // namespace
}  // namespace tausynth::synth
