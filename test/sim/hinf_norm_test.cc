// H∞ norm of the delayed loop: the frequency sweep against the Hamiltonian bisection at τ = 0,
// against brute force at τ > 0, its stability gate, and the τ grid for the paper's gains.

#include "tausynth/sim/hinf_norm.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

Eigen::MatrixXd Row(std::initializer_list<double> v) {
  Eigen::MatrixXd K(1, static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) K(0, i++) = x;
  return K;
}

const Eigen::MatrixXd kKI = PaperControllerI();
const Eigen::MatrixXd kKII = PaperControllerII();

// Brute force: σ_max on a very fine log grid (independent of the refinement logic).
double BruteForce(const DelayedPlant& g, const PlantOutputs& z, const Eigen::MatrixXd& K, double tau, double lo,
                  double hi, int n) {
  double best = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
    best = std::max(best, ClosedLoopGain(g, z, K, tau, w));
  }
  return best;
}

TEST(HinfNorm, QuarterCarAtZeroDelayAgreesWithHamiltonianBisection) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  for (const Eigen::MatrixXd& K : {kKI, kKII}) {
    const HinfNormResult sweep = DelayedHinfNorm(g, z, K, 0.0);
    const HinfNormResult ham = DelayFreeHinfNormHamiltonian(g, z, K);
    ASSERT_EQ(sweep.summary.termination, HinfNormTermination::kSuccess) << sweep.summary.BriefReport();
    ASSERT_EQ(ham.summary.termination, HinfNormTermination::kSuccess) << ham.summary.BriefReport();
    std::printf("tau = 0: sweep %.9g at %.6g rad/s, Hamiltonian %.9g [%.9g, %.9g], %d iterations\n", sweep.norm,
                sweep.peak_omega_rad_s, ham.norm, ham.lower_bound, ham.upper_bound, ham.summary.iterations);
    EXPECT_NEAR(sweep.norm, ham.norm, 1e-3 * ham.norm);  // the brief asks 0.1%
    EXPECT_NEAR(sweep.norm, ham.norm, 1e-7 * ham.norm);  // and it is in fact much closer
    // The reported peak frequency attains the norm.
    EXPECT_NEAR(ClosedLoopGain(g, z, K, 0.0, sweep.peak_omega_rad_s), sweep.norm, 1e-12 * sweep.norm);
  }
}

TEST(HinfNorm, RandomMimoSystemsWithFeedthroughAgreeWithHamiltonian) {
  // Seeded random stable loops, n = 5, m = 2, p = 2, q = 3, with E != 0 and D != 0.
  std::mt19937 rng(12345);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    DelayedPlant g;
    g.A.resize(5, 5);
    g.B1.resize(5, 2);
    g.B2.resize(5, 2);
    Eigen::MatrixXd K(2, 5);
    for (int i = 0; i < 25; ++i) g.A(i) = N(rng);
    for (int i = 0; i < 10; ++i) g.B1(i) = N(rng), g.B2(i) = N(rng), K(i) = 0.5 * N(rng);
    const Eigen::VectorXcd mu = (g.A + g.B2 * K).eigenvalues();
    g.A -= (mu.real().maxCoeff() + 0.05 + 0.5 * (trial % 3)) * Eigen::MatrixXd::Identity(5, 5);
    PlantOutputs z;
    z.C.resize(3, 5);
    z.D.resize(3, 2);
    z.E.resize(3, 2);
    for (int i = 0; i < 15; ++i) z.C(i) = N(rng);
    for (int i = 0; i < 6; ++i) z.D(i) = N(rng), z.E(i) = 0.3 * N(rng);
    z.names = {"a", "b", "c"};
    const HinfNormResult sweep = DelayedHinfNorm(g, z, K, 0.0);
    const HinfNormResult ham = DelayFreeHinfNormHamiltonian(g, z, K);
    ASSERT_EQ(sweep.summary.termination, HinfNormTermination::kSuccess);
    ASSERT_EQ(ham.summary.termination, HinfNormTermination::kSuccess) << ham.summary.BriefReport();
    EXPECT_NEAR(sweep.norm, ham.norm, 1e-6 * ham.norm) << "trial " << trial;
    EXPECT_GE(sweep.norm, sweep.high_frequency_gain);
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

TEST(HinfNorm, DelayedMimoLoopAgreesWithBruteForce) {
  // n = 3, m = 2, p = 2, q = 2 with a delay: σ_max of a 2 x 2 response, many ripples.
  std::mt19937 rng(99);
  std::normal_distribution<double> N(0.0, 1.0);
  DelayedPlant g;
  g.A.resize(3, 3);
  g.B1.resize(3, 2);
  g.B2.resize(3, 2);
  Eigen::MatrixXd K(2, 3);
  for (int i = 0; i < 9; ++i) g.A(i) = N(rng);
  for (int i = 0; i < 6; ++i) g.B1(i) = N(rng), g.B2(i) = N(rng), K(i) = 0.3 * N(rng);
  const Eigen::VectorXcd mu = (g.A + g.B2 * K).eigenvalues();
  g.A -= (mu.real().maxCoeff() + 1.0) * Eigen::MatrixXd::Identity(3, 3);
  PlantOutputs z;
  z.C.resize(2, 3);
  z.D.resize(2, 2);
  z.E = Eigen::MatrixXd::Zero(2, 2);
  for (int i = 0; i < 6; ++i) z.C(i) = N(rng);
  for (int i = 0; i < 4; ++i) z.D(i) = N(rng);
  z.names = {"a", "b"};
  const double tau = 0.7;
  const HinfNormResult r = DelayedHinfNorm(g, z, K, tau);
  ASSERT_EQ(r.summary.termination, HinfNormTermination::kSuccess) << r.summary.BriefReport();
  const double bf = BruteForce(g, z, K, tau, 1e-3, 1e3, 200000);
  EXPECT_GE(r.norm, bf * (1 - 1e-12));
  EXPECT_LE(r.norm, bf * (1 + 1e-4));
}

TEST(HinfNorm, DcPeakIsReportedAtZeroFrequency) {
  // ẋ = −x + w, z = x with no feedback: |H| = 1/|jω + 1|, sup = 1 at ω = 0.
  DelayedPlant g;
  g.A = -Eigen::MatrixXd::Ones(1, 1);
  g.B1 = g.B2 = Eigen::MatrixXd::Ones(1, 1);
  PlantOutputs z;
  z.C = Eigen::MatrixXd::Ones(1, 1);
  z.D = z.E = Eigen::MatrixXd::Zero(1, 1);
  z.names = {"x"};
  const HinfNormResult r = DelayedHinfNorm(g, z, Eigen::MatrixXd::Zero(1, 1), 0.3);
  ASSERT_TRUE(r.stable);
  EXPECT_DOUBLE_EQ(r.norm, 1.0);
  EXPECT_EQ(r.peak_omega_rad_s, 0.0);
  EXPECT_NEAR(DelayFreeHinfNormHamiltonian(g, z, Eigen::MatrixXd::Zero(1, 1)).norm, 1.0, 1e-8);
}

TEST(HinfNorm, DelayedLoopAgreesWithBruteForce) {
  // At τ > 0 there is no Hamiltonian; compare with a 400k-point brute-force grid (the refined
  // sweep must be at least as large, and not larger than the grid's max by more than its
  // resolution allows).
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  for (double tau : {0.03, 0.1, 0.14}) {
    const HinfNormResult r = DelayedHinfNorm(g, z, kKI, tau);
    ASSERT_EQ(r.summary.termination, HinfNormTermination::kSuccess) << r.summary.BriefReport();
    const double bf = BruteForce(g, z, kKI, tau, 1e-2, 1e4, 400000);
    std::printf("Controller I, tau %.3f s: norm %.9g at %.6g rad/s (brute force %.9g), %s\n", tau, r.norm,
                r.peak_omega_rad_s, bf, r.summary.BriefReport().c_str());
    EXPECT_GE(r.norm, bf * (1 - 1e-12));
    EXPECT_LE(r.norm, bf * (1 + 1e-4));
  }
}

TEST(HinfNorm, UnstableDelaysReportUnstable) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  const HinfNormResult r2 = DelayedHinfNorm(g, z, kKII, 0.03);  // Controller II margin < 24 ms
  EXPECT_EQ(r2.summary.termination, HinfNormTermination::kUnstable);
  EXPECT_FALSE(r2.stable);
  EXPECT_TRUE(std::isinf(r2.norm));
  EXPECT_GT(r2.spectral_abscissa, 0.0);
  const HinfNormResult r1 = DelayedHinfNorm(g, z, kKI, 0.16);  // beyond Controller I's margin
  EXPECT_EQ(r1.summary.termination, HinfNormTermination::kUnstable);
}

TEST(HinfNorm, GridOverDelaysForThePublishedGains) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  // Controller I over [0, 0.12] s: stable everywhere, the norm grows with τ.
  const HinfDelaySweep s1 = HinfNormOverDelays(g, z, kKI, 0.12, 7);
  ASSERT_EQ(s1.points.size(), 7u);
  EXPECT_TRUE(s1.stable_on_grid);
  std::printf("Controller I over [0, 0.12] s:");
  for (const auto& pt : s1.points) std::printf(" (%.3f, %.4g)", pt.tau_s, pt.norm);
  std::printf("; max %.6g at %.3f s\n", s1.max_norm, s1.tau_at_max_s);
  EXPECT_DOUBLE_EQ(s1.max_norm, s1.points.back().norm);
  // Each grid point equals the single-τ computation (which decides stability by the roots).
  for (const auto& pt : s1.points) {
    const HinfNormResult r = DelayedHinfNorm(g, z, kKI, pt.tau_s);
    EXPECT_TRUE(r.stable);
    EXPECT_NEAR(pt.norm, r.norm, 1e-9 * r.norm);
  }
  // Over [0, 0.2] s the points past the margin (≈ 0.149 s) are unstable.
  const HinfDelaySweep s2 = HinfNormOverDelays(g, z, kKI, 0.2, 11);
  EXPECT_FALSE(s2.stable_on_grid);
  EXPECT_TRUE(std::isinf(s2.max_norm));
  for (const auto& pt : s2.points) EXPECT_EQ(pt.stable, pt.tau_s < s2.margin.delay_margin_s) << pt.tau_s;
  // Controller II on [0, 0.02] s: stable (margin ≈ 23.7 ms).
  const HinfDelaySweep s3 = HinfNormOverDelays(g, z, kKII, 0.02, 5);
  EXPECT_TRUE(s3.stable_on_grid);
  EXPECT_TRUE(std::isfinite(s3.max_norm));
}

TEST(HinfNorm, OptionsAndInputsAreValidated) {
  HinfNormOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.grid_points = 3;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("grid_points"), std::string::npos);
  o = HinfNormOptions();
  o.roots.max_roots = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("roots.max_roots"), std::string::npos);
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  EXPECT_THROW(DelayedHinfNorm(g, z, kKI, -1.0), std::invalid_argument);
  EXPECT_THROW(DelayedHinfNorm(g, z, Eigen::MatrixXd::Zero(2, 4), 0.0), std::invalid_argument);
  EXPECT_THROW(HinfNormOverDelays(g, z, kKI, 0.1, 0), std::invalid_argument);
  EXPECT_EQ(HinfNormTerminationFromString("unstable"), HinfNormTermination::kUnstable);
}

TEST(HinfNorm, GridEndingExactlyAtTauBarCountsAsStable) {
  // tau_bar * i / (points - 1) can round above tau_bar at the last point; the grid's last point
  // must be tau_bar itself, which closes the range examined (not a crossing).
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  for (double tau_bar : {0.026, 0.03, 0.07, 0.1}) {
    const HinfDelaySweep s = HinfNormOverDelays(g, z, kKI, tau_bar, 11);
    EXPECT_TRUE(s.stable_on_grid) << tau_bar;
    EXPECT_EQ(s.points.back().tau_s, tau_bar);
    EXPECT_TRUE(std::isfinite(s.max_norm));
  }
}

}  // namespace
}  // namespace tausynth::sim
