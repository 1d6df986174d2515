// Figs. 8-12: the exact RMS ratio curves (independent of S_g(Omega0)), the paper's three
// observations measured on them, and the seeded Monte Carlo of Figs. 10-12 against the exact
// finite-horizon expectation it estimates, within a tolerance from its own standard error.

#include "paper_gains.h"
#include "tausynth/sim/paper_ratio_curves.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tausynth/sim/exact_rms.h"
#include "tausynth/sim/finite_horizon_rms.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using test::ControllerI;

class PaperRatioCurvesTest : public ::testing::Test {
 protected:
  QuarterCarParams qp;
  DelayedPlant g = QuarterCarPlant(qp);
  PlantOutputs o = QuarterCarOutputs(qp).Select({0, 1, 2});
};

TEST(RmsRatioOfPairedDraws, RatioAndDeltaMethodError) {
  Eigen::VectorXd b(4), a(4);
  b << 1.0, 2.0, 3.0, 4.0;
  a = 4.0 * b;  // every draw's ratio is 4: no scatter
  PairedRatio p = RmsRatioOfPairedDraws(a, b);
  EXPECT_DOUBLE_EQ(p.ratio, 2.0);
  EXPECT_NEAR(p.standard_error, 0.0, 1e-15);
  // a = (1, 3), b = (1, 1): R = 2, d = a - 2 b = (-1, 1), sd = sqrt(2), SE(R) = sqrt(2)/sqrt(2)/1 = 1,
  // SE(sqrt R) = 1 / (2 sqrt 2).
  Eigen::VectorXd a2(2), b2(2);
  a2 << 1.0, 3.0;
  b2 << 1.0, 1.0;
  p = RmsRatioOfPairedDraws(a2, b2);
  EXPECT_NEAR(p.ratio, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(p.standard_error, 1.0 / (2.0 * std::sqrt(2.0)), 1e-15);
  EXPECT_TRUE(std::isnan(RmsRatioOfPairedDraws(a2.head(1), b2.head(1)).standard_error));
  EXPECT_THROW(RmsRatioOfPairedDraws(a2, b), std::invalid_argument);
  EXPECT_THROW(RmsRatioOfPairedDraws(a2, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

TEST_F(PaperRatioCurvesTest, ExactCurveDoesNotDependOnRoughness) {
  roads::HarmonicRoadParams smooth, rough;
  smooth.psd.Sg0_m3 = 16e-6;
  rough.psd.Sg0_m3 = 1024e-6;
  const std::vector<double> taus = {0.0, 0.02, 0.08, 0.14, 0.16};
  const ExactRatioCurve a = ComputeExactRatioCurve(g, o, ControllerI(), smooth, taus);
  const ExactRatioCurve b = ComputeExactRatioCurve(g, o, ControllerI(), rough, taus);
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a.ratio_to_zero(i, k), b.ratio_to_zero(i, k), 1e-12 * b.ratio_to_zero(i, k));
      EXPECT_NEAR(a.ratio_to_open(i, k), b.ratio_to_open(i, k), 1e-12 * b.ratio_to_open(i, k));
    }
  }
  EXPECT_NEAR(a.ratio_to_zero.col(0).minCoeff(), 1.0, 1e-14);
  EXPECT_NEAR(a.ratio_to_zero.col(0).maxCoeff(), 1.0, 1e-14);
  // 160 ms is past the exact delay margin (148.96 ms): no steady state, NaN.
  EXPECT_NEAR(a.delay_margin_s, 0.14896, 5e-5);
  EXPECT_TRUE(a.ratio_to_zero.col(4).array().isNaN().all());
  // The ratio is the ratio of the exact RMS values.
  const auto r = ExactSteadyStateRms(g, o, ControllerI(), 0.08, rough).rms;
  const auto z = ExactSteadyStateRms(g, o, ControllerI(), 0.0, rough).rms;
  EXPECT_NEAR(b.ratio_to_zero(0, 2), r(0) / z(0), 1e-14);
}

TEST_F(PaperRatioCurvesTest, ObservationsOfControllerI) {
  const roads::HarmonicRoadParams road;
  const RatioObservations obs = ComputeRatioObservations(g, o, ControllerI(), road);
  // Each value is an interval's end: the condition holds just below it and fails just above.
  const double d = 2e-6;
  const ExactRatioCurve c = ComputeExactRatioCurve(
      g, o, ControllerI(), road,
      {obs.no_degradation_until_s - d, obs.no_degradation_until_s + d, obs.better_than_open_loop_until_s - d,
       obs.better_than_open_loop_until_s + d, obs.accel_ratio_two_at_s - d, obs.accel_ratio_two_at_s + d});
  EXPECT_LE(c.ratio_to_zero.col(0).maxCoeff(), 1.1);
  EXPECT_GT(c.ratio_to_zero.col(1).maxCoeff(), 1.1);
  EXPECT_LT(c.ratio_to_open.col(2).maxCoeff(), 1.0);
  EXPECT_GE(c.ratio_to_open.col(3).maxCoeff(), 1.0);
  EXPECT_LT(c.ratio_to_zero(0, 4), 2.0);
  EXPECT_GE(c.ratio_to_zero(0, 5), 2.0);
  // The paper: "no significant degradation up to 26 ms", "below the open loop up to about 80 ms",
  // "degradation beyond about 140 ms". Measured on the exact steady state: 17.45 ms, 92.26 ms and
  // 128.62 ms.
  EXPECT_NEAR(obs.no_degradation_until_s, 0.01745, 5e-5);
  EXPECT_NEAR(obs.better_than_open_loop_until_s, 0.09226, 5e-5);
  EXPECT_NEAR(obs.accel_ratio_two_at_s, 0.12862, 5e-5);
  EXPECT_LT(obs.accel_ratio_two_at_s, obs.delay_margin_s);
}

TEST_F(PaperRatioCurvesTest, MonteCarloAgreesWithFiniteHorizonExpectationWithinItsStandardError) {
  // Few draws over one road period (T = l/v0 = 5 s), where the start-up transient makes the draws
  // scatter; the exact finite-horizon expectation is what the draws estimate.
  MonteCarloRatioOptions opt;
  opt.Sg0_m3 = {64e-6, 1024e-6};
  opt.tau_s = {0.0, 0.04, 0.1};
  opt.monte_carlo.runs = 48;
  opt.monte_carlo.duration_s = 5.0;
  opt.monte_carlo.base_seed = 7;
  opt.monte_carlo.threads = 2;
  const MonteCarloRatioCurves mc = ComputeMonteCarloRatioCurves(g, o, ControllerI(), opt);
  ASSERT_EQ(mc.levels.size(), 2u);
  EXPECT_EQ(mc.draws_total, 2 * 48 * 4);  // 3 delays and the open loop per level
  EXPECT_NE(mc.levels[0].base_seed, mc.levels[1].base_seed);  // an independent road per level

  const roads::HarmonicRoadParams road;  // any S_g(Omega0): the expectation's ratios do not depend on it
  SimulatorOptions so;
  so.dt_s = opt.monte_carlo.simulator.dt_s;
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(1, 4);
  const Eigen::VectorXd open = FiniteHorizonRms(g, o, K0, 0.0, road, 5.0, so, 2).rms;
  const Eigen::VectorXd zero = FiniteHorizonRms(g, o, ControllerI(), 0.0, road, 5.0, so, 2).rms;
  double largest_in_se = 0.0;
  for (int k = 1; k < 3; ++k) {
    const Eigen::VectorXd at = FiniteHorizonRms(g, o, ControllerI(), opt.tau_s[k], road, 5.0, so, 2).rms;
    for (const auto& lv : mc.levels) {
      for (int i = 0; i < 3; ++i) {
        const double exact0 = at(i) / zero(i), exact_open = at(i) / open(i);
        const double se0 = lv.ratio_to_zero_se(i, k), se_open = lv.ratio_to_open_se(i, k);
        // The standard error is real (the draws scatter) and small enough for a sharp test.
        ASSERT_GT(se0, 0.0);
        ASSERT_LT(se0, 0.01 * exact0);
        ASSERT_LT(se_open, 0.04 * exact_open);  // the passive loop rings: wider
        EXPECT_NEAR(lv.ratio_to_zero(i, k), exact0, 4.0 * se0) << "level " << lv.Sg0_m3 << " tau " << opt.tau_s[k];
        EXPECT_NEAR(lv.ratio_to_open(i, k), exact_open, 4.0 * se_open) << "level " << lv.Sg0_m3 << " tau " << opt.tau_s[k];
        largest_in_se = std::max(largest_in_se, std::abs(lv.ratio_to_zero(i, k) - exact0) / se0);
      }
    }
  }
  EXPECT_GT(largest_in_se, 0.0);
  // The two levels' draws are independent: their ratios differ.
  EXPECT_NE(mc.levels[0].ratio_to_zero(0, 2), mc.levels[1].ratio_to_zero(0, 2));
  EXPECT_DOUBLE_EQ(mc.levels[0].ratio_to_zero(0, 0), 1.0);
}

TEST_F(PaperRatioCurvesTest, UnstableDelaysHaveNoValuesAndOptionsAreChecked) {
  MonteCarloRatioOptions opt;
  opt.Sg0_m3 = {256e-6};
  opt.tau_s = {0.0, 0.16};  // 160 ms: past the delay margin
  opt.monte_carlo.runs = 2;
  opt.monte_carlo.duration_s = 1.0;
  const MonteCarloRatioCurves mc = ComputeMonteCarloRatioCurves(g, o, ControllerI(), opt);
  EXPECT_EQ(mc.draws_total, 2 * 2);  // the open loop and tau = 0; none at the unstable delay
  EXPECT_TRUE(mc.levels[0].ratio_to_zero.col(1).array().isNaN().all());
  std::string why;
  opt.tau_s = {0.01, 0.02};
  EXPECT_FALSE(opt.IsValid(&why));
  EXPECT_NE(why.find("first delay must be 0"), std::string::npos);
  opt.tau_s = {0.0, 0.02, 0.02};
  EXPECT_FALSE(opt.IsValid(&why));
  opt.tau_s = {0.0};
  opt.Sg0_m3 = {-1.0};
  EXPECT_THROW(ComputeMonteCarloRatioCurves(g, o, ControllerI(), opt), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::sim
