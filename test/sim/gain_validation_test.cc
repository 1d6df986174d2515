// What "validated" means: the published Controller I on the quarter car (Section 5) inside and
// beyond its delay margin and below its true H∞ norm, and a scalar loop whose delay margin is
// known in closed form.

#include "tausynth/sim/gain_validation.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "paper_gains.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct QuarterCar {
  QuarterCarParams p;
  DelayedPlant g = QuarterCarPlant(p);
  PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  PlantOutputs y = QuarterCarOutputs(p);
};

TEST(GainValidation, ControllerIPassesAtItsDesignPoint) {
  const QuarterCar qc;
  const GainValidation v = ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, 11.0);
  std::printf("Controller I at 26 ms: delay margin %.6f s, max H-inf norm %.6f\n", v.delay_margin_s, v.max_hinf_norm);
  // The published gain keeps stability to 149 ms (Section 5.2: "until about 140 ms").
  EXPECT_NEAR(v.delay_margin_s, 0.14896, 1e-5);
  EXPECT_TRUE(v.margin_exceeds_tau_bar);
  EXPECT_TRUE(v.stable_on_grid);
  EXPECT_TRUE(v.hinf_within_gamma);
  EXPECT_TRUE(v.bump_bounded);
  EXPECT_TRUE(v.passed());
  // The true norm over [0, 26 ms] is well below the certified γ = 11 (the conservatism).
  EXPECT_NEAR(v.max_hinf_norm, 6.3018, 1e-3);
  ASSERT_EQ(v.grid.size(), 21u);
  EXPECT_DOUBLE_EQ(v.grid.front().tau_s, 0.0);
  EXPECT_DOUBLE_EQ(v.grid.back().tau_s, 0.026);
  double worst = 0.0;
  for (const HinfDelayPoint& pt : v.grid) {
    EXPECT_TRUE(pt.stable) << pt.tau_s;
    worst = std::max(worst, pt.norm);
  }
  // The maximum is the grid's worst point refined between its neighbours: never below it.
  EXPECT_GE(v.max_hinf_norm, worst);
  EXPECT_LE(v.max_hinf_norm, worst * (1 + 1e-3));
}

TEST(GainValidation, ControllerIFailsBeyondItsDelayMargin) {
  const QuarterCar qc;
  const GainValidation v = ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.2, 11.0);
  EXPECT_NEAR(v.delay_margin_s, 0.14896, 1e-5);  // the margin does not depend on τ̄
  EXPECT_FALSE(v.margin_exceeds_tau_bar);
  EXPECT_FALSE(v.stable_on_grid);
  EXPECT_TRUE(std::isinf(v.max_hinf_norm));
  EXPECT_FALSE(v.hinf_within_gamma);
  EXPECT_FALSE(v.bump_bounded);  // at τ = 0.2 s the bump response grows
  EXPECT_FALSE(v.passed());
}

TEST(GainValidation, ControllerIFailsBelowItsTrueNorm) {
  const QuarterCar qc;
  const double norm = ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, 11.0).max_hinf_norm;
  const GainValidation below = ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, 0.99 * norm);
  EXPECT_TRUE(below.margin_exceeds_tau_bar);
  EXPECT_TRUE(below.stable_on_grid);
  EXPECT_TRUE(below.bump_bounded);
  EXPECT_FALSE(below.hinf_within_gamma);
  EXPECT_FALSE(below.passed());
  // At the norm itself the tolerance accepts it.
  EXPECT_TRUE(ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, norm).passed());
}

// ẋ = a x + w + u(t − τ), u = −k x, k > |a|: the roots s − a + k e^{−sτ} = 0 cross the imaginary
// axis at ω = sqrt(k² − a²), first at τ* = acos(a/k) / sqrt(k² − a²).
struct ScalarLoop {
  double a = 1.0, k = 2.0;  // unstable open loop, τ* = (π/3)/√3 ≈ 0.6046 s
  DelayedPlant g;
  PlantOutputs z;
  ScalarLoop() {
    g.A = Eigen::MatrixXd::Constant(1, 1, a);
    g.B1 = Eigen::MatrixXd::Ones(1, 1);
    g.B2 = Eigen::MatrixXd::Ones(1, 1);
    z.C = Eigen::MatrixXd::Ones(1, 1);
    z.D = Eigen::MatrixXd::Zero(1, 1);
    z.E = Eigen::MatrixXd::Zero(1, 1);
    z.names = {"x"};
  }
  Eigen::MatrixXd K() const { return Eigen::MatrixXd::Constant(1, 1, -k); }
  double margin_s() const { return std::acos(a / k) / std::sqrt(k * k - a * a); }
};

TEST(GainValidation, ScalarLoopMarginFlipsAtTheAnalyticDelayMargin) {
  const ScalarLoop s;
  const double tau_star = s.margin_s();
  const GainValidation inside = ValidateGain(s.g, s.z, s.z, s.K(), 0.99 * tau_star, kInf);
  EXPECT_NEAR(inside.delay_margin_s, tau_star, 1e-9 * tau_star);
  EXPECT_TRUE(inside.margin_exceeds_tau_bar);
  EXPECT_TRUE(inside.stable_on_grid);
  EXPECT_TRUE(inside.hinf_within_gamma);  // γ = ∞: only stability counts
  const GainValidation beyond = ValidateGain(s.g, s.z, s.z, s.K(), 1.01 * tau_star, kInf);
  EXPECT_NEAR(beyond.delay_margin_s, tau_star, 1e-9 * tau_star);
  EXPECT_FALSE(beyond.margin_exceeds_tau_bar);
  EXPECT_FALSE(beyond.stable_on_grid);
  EXPECT_FALSE(beyond.passed());
  // At τ = 0 the loop ẋ = −x + w has the norm 1 (at ω = 0), the grid's first point.
  ASSERT_FALSE(inside.grid.empty());
  EXPECT_NEAR(inside.grid.front().norm, 1.0 / (s.k - s.a), 1e-6);
}

TEST(GainValidation, ScalarLoopWellInsideItsMarginPasses) {
  const ScalarLoop s;
  const GainValidation v = ValidateGain(s.g, s.z, s.z, s.K(), 0.5 * s.margin_s(), kInf);
  EXPECT_TRUE(v.margin_exceeds_tau_bar);
  EXPECT_TRUE(v.bump_bounded);
  EXPECT_TRUE(v.passed());
  // A finite γ below the delayed loop's norm fails the norm test alone.
  const GainValidation tight = ValidateGain(s.g, s.z, s.z, s.K(), 0.5 * s.margin_s(), 0.5 * v.max_hinf_norm);
  EXPECT_TRUE(tight.margin_exceeds_tau_bar);
  EXPECT_FALSE(tight.hinf_within_gamma);
  EXPECT_FALSE(tight.passed());
}

TEST(GainValidation, WithoutPerformanceOutputTheMarginDecides) {
  const ScalarLoop s;
  const PlantOutputs none;  // q = 0
  const GainValidation inside = ValidateGain(s.g, none, s.z, s.K(), 0.5 * s.margin_s(), 1.0);
  EXPECT_TRUE(inside.stable_on_grid);
  EXPECT_TRUE(inside.hinf_within_gamma);
  EXPECT_EQ(inside.max_hinf_norm, 0.0);
  EXPECT_TRUE(inside.grid.empty());
  const GainValidation beyond = ValidateGain(s.g, none, s.z, s.K(), 1.01 * s.margin_s(), 1.0);
  EXPECT_FALSE(beyond.stable_on_grid);
  EXPECT_FALSE(beyond.passed());
}

TEST(GainValidation, InvalidArgumentsThrow) {
  const ScalarLoop s;
  EXPECT_THROW(ValidateGain(s.g, s.z, s.z, Eigen::MatrixXd::Zero(1, 2), 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(ValidateGain(s.g, s.z, s.z, s.K(), -0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(ValidateGain(s.g, s.z, s.z, s.K(), 0.1, std::nan("")), std::invalid_argument);
  GainValidationOptions o;
  o.grid_points = 1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("grid_points"), std::string::npos);
  EXPECT_THROW(ValidateGain(s.g, s.z, s.z, s.K(), 0.1, 1.0, o), std::invalid_argument);
  EXPECT_TRUE(GainValidationOptions().IsValid(nullptr));
}


// A stability problem (no performance output, no disturbance): the norm is 0 for a loop stable on
// [0, tau_bar], not finite (and not within gamma) for one that is not. The inverted pendulum
// x'' = 9.81 x + u(t - tau), u = K x: K = [-20, -5] has a delay margin of about 0.13 s.
TEST(GainValidation, WithoutAPerformanceOutputTheNormIsZeroOnlyForAStableLoop) {
  DelayedPlant g;
  g.A = (Eigen::MatrixXd(2, 2) << 0, 1, 9.81, 0).finished();
  g.B1 = Eigen::MatrixXd::Zero(2, 1);
  g.B2 = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  PlantOutputs none;
  none.C = Eigen::MatrixXd::Zero(0, 2);
  none.D = Eigen::MatrixXd::Zero(0, 1);
  none.E = Eigen::MatrixXd::Zero(0, 1);
  PlantOutputs position;  // the physical output the bump run reports
  position.C = (Eigen::MatrixXd(1, 2) << 1, 0).finished();
  position.D = Eigen::MatrixXd::Zero(1, 1);
  position.E = Eigen::MatrixXd::Zero(1, 1);
  position.names = {"x"};
  position.units = {"m"};
  const Eigen::MatrixXd K = (Eigen::MatrixXd(1, 2) << -20, -5).finished();
  const GainValidation stable = ValidateGain(g, none, position, K, 0.05, 1.0);
  EXPECT_TRUE(stable.stable_on_grid);
  EXPECT_EQ(stable.max_hinf_norm, 0.0);
  EXPECT_TRUE(stable.hinf_within_gamma);
  ASSERT_GT(stable.delay_margin_s, 0.05);
  const GainValidation beyond = ValidateGain(g, none, position, K, 2.0 * stable.delay_margin_s, 1.0);
  EXPECT_FALSE(beyond.stable_on_grid);
  EXPECT_FALSE(std::isfinite(beyond.max_hinf_norm));
  EXPECT_FALSE(beyond.hinf_within_gamma);
  EXPECT_FALSE(beyond.passed());

}

// A bump run stopped by its wall-clock limit (a command's --time-limit) decides nothing: the
// frequency-domain criteria still hold, the validation is inconclusive, never failed or passed.
TEST(GainValidation, ABumpRunStoppedByItsWallLimitIsInconclusive) {
  const QuarterCar qc;
  GainValidationOptions o;
  o.bump_duration_s = 50.0;  // 50000 steps of 1 ms: the first check of the limit comes before the end
  o.bump_wall_limit_s = 0.0;
  const GainValidation v = ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, 11.0, o);
  EXPECT_EQ(v.bump_termination, "time_limit");
  EXPECT_FALSE(v.bump_resolved);
  EXPECT_FALSE(v.bump_bounded);
  EXPECT_TRUE(v.margin_exceeds_tau_bar);
  EXPECT_TRUE(v.hinf_within_gamma);
  EXPECT_FALSE(v.passed());
  EXPECT_TRUE(v.inconclusive());
  o.bump_wall_limit_s = kInf;
  EXPECT_TRUE(ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, 11.0, o).passed());
  o.bump_wall_limit_s = -1.0;
  EXPECT_THROW(ValidateGain(qc.g, qc.z, qc.y, test::ControllerI(), 0.026, 11.0, o), std::invalid_argument);
}


}  // namespace
}  // namespace tausynth::sim
