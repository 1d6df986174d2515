// Delay margin and stability intervals: closed forms, the exact Kronecker formulation as a
// second method, the rightmost roots as a third, and the paper's two quarter-car gains.

#include "tausynth/sim/delay_margin.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "../common/loop_gain_delay_margin.h"
#include "tausynth/roads/pi.h"
#include "tausynth/sim/characteristic_roots.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using roads::kPi;

DelayedPlant Plant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B2) {
  DelayedPlant g;
  g.A = A;
  g.B2 = B2;
  g.B1 = Eigen::MatrixXd::Zero(A.rows(), 1);
  g.B1(0, 0) = 1.0;
  return g;
}

Eigen::MatrixXd Row(std::initializer_list<double> v) {
  Eigen::MatrixXd K(1, static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) K(0, i++) = x;
  return K;
}

// Spectral abscissa by the independent collocation + Newton method.
double Abscissa(const DelayedPlant& g, const Eigen::MatrixXd& K, double tau) {
  const CharacteristicRootsResult r = RightmostRoots(g, K, tau);
  EXPECT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
  return r.spectral_abscissa;
}

// Every reported crossing delay (within the first few) is where the rightmost real part changes
// sign, or where a pair crosses while another pair is already unstable: check the count of roots
// in the right half-plane from the roots on both sides.
int UnstableCount(const DelayedPlant& g, const Eigen::MatrixXd& K, double tau) {
  CharacteristicRootsOptions o;
  o.max_roots = 40;
  const CharacteristicRootsResult r = RightmostRoots(g, K, tau, o);
  int c = 0;
  for (const auto& root : r.roots) c += root.s.real() > 0 ? 1 : 0;
  return c;
}

TEST(DelayMargin, ScalarDelayedNegativeFeedbackHasClosedForm) {
  // ẋ = −k x(t − τ): crossing at ω = k, τ* = π/(2k), destabilising, and every further branch
  // τ_k = (π/2 + 2πk)/k adds another unstable pair.
  for (double k : {0.5, 1.0, 7.0, 300.0}) {
    const DelayedPlant g = Plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1));
    const Eigen::MatrixXd K = Eigen::MatrixXd::Constant(1, 1, -k);
    DelayMarginOptions o;
    o.tau_max_s = 20.0 / k;
    const DelayMarginResult r = ComputeDelayMargin(g, K, o);
    ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
    EXPECT_TRUE(r.stable_at_zero);
    ASSERT_EQ(r.crossing_frequencies_rad_s.size(), 1u);
    EXPECT_NEAR(r.crossing_frequencies_rad_s[0], k, 1e-10 * k);
    EXPECT_NEAR(r.delay_margin_s, kPi / (2 * k), 1e-10 / k);
    ASSERT_EQ(r.stable_intervals_s.size(), 1u);
    EXPECT_EQ(r.stable_intervals_s[0][0], 0.0);
    EXPECT_NEAR(r.stable_intervals_s[0][1], kPi / (2 * k), 1e-10 / k);
    for (const DelayCrossing& c : r.crossings) {
      EXPECT_EQ(c.direction, 1);
      EXPECT_NEAR(c.tau_s, (kPi / 2 + 2 * kPi * c.k) / k, 1e-9 / k);
      EXPECT_GT(c.re_ds_dtau, 0.0);
    }
    EXPECT_EQ(r.UnstableRootsAt(o.tau_max_s * 0.999), 2 * static_cast<int>(r.crossings.size()));
  }
}

TEST(DelayMargin, ScalarWithInstantaneousTermMatchesArccosFormula) {
  // ẋ = a x + c x(t − τ) with c < −|a|: ω = sqrt(c² − a²), τ* = arccos(−a/c)/ω (textbook result).
  for (double a : {-2.0, 0.0, 1.5}) {
    const double c = -4.0;
    const DelayedPlant g = Plant(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Ones(1, 1));
    const Eigen::MatrixXd K = Eigen::MatrixXd::Constant(1, 1, c);
    const double w = std::sqrt(c * c - a * a);
    const double tau_star = std::acos(-a / c) / w;
    const DelayMarginResult r = ComputeDelayMargin(g, K);
    ASSERT_TRUE(r.summary.IsUsable());
    EXPECT_NEAR(r.delay_margin_s, tau_star, 1e-10);
    // And the Kronecker method agrees.
    DelayMarginOptions ok;
    ok.method = CrossingMethod::kKronecker;
    const DelayMarginResult rk = ComputeDelayMargin(g, K, ok);
    ASSERT_TRUE(rk.summary.IsUsable()) << rk.summary.BriefReport();
    EXPECT_NEAR(rk.delay_margin_s, tau_star, 1e-7);
  }
}

TEST(DelayMargin, LoopGainBelowOneEverywhereIsStableForAllDelays) {
  // ẋ = −2 x + 1·x(t − τ): |G(jω)| = 1/|jω + 2| < 1, stable for every τ (delay-independent).
  const DelayedPlant g = Plant(Eigen::MatrixXd::Constant(1, 1, -2.0), Eigen::MatrixXd::Ones(1, 1));
  const Eigen::MatrixXd K = Eigen::MatrixXd::Constant(1, 1, 1.0);
  DelayMarginOptions o;
  o.tau_max_s = 50.0;
  const DelayMarginResult r = ComputeDelayMargin(g, K, o);
  ASSERT_TRUE(r.summary.IsUsable());
  EXPECT_TRUE(r.crossings.empty());
  EXPECT_TRUE(std::isinf(r.delay_margin_s));
  ASSERT_EQ(r.stable_intervals_s.size(), 1u);
  EXPECT_EQ(r.stable_intervals_s[0][1], 50.0);
  EXPECT_LT(Abscissa(g, K, 37.0), 0.0);
}

TEST(DelayMargin, ZeroFrequencyRootIsReportedNotDividedBy) {
  // det(A + B2K) = 0: s = 0 is a root for every τ.
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -1, -1;
  const DelayedPlant g = Plant(A, (Eigen::MatrixXd(2, 1) << 0, 1).finished());
  const Eigen::MatrixXd K = Row({1.0, 0.0});  // A + B2K = [0 1; 0 −1]
  const DelayMarginResult r = ComputeDelayMargin(g, K);
  EXPECT_TRUE(r.zero_frequency_root);
  EXPECT_EQ(r.summary.termination, DelayMarginTermination::kZeroFrequencyRoot);
  EXPECT_TRUE(r.summary.IsUsable());
  EXPECT_FALSE(r.stable_at_zero);
  EXPECT_TRUE(r.stable_intervals_s.empty());
  EXPECT_EQ(r.delay_margin_s, 0.0);
}

TEST(DelayMargin, UnstableOscillatorStabilisedByDelayHasAWindow) {
  // ẍ − 2ζ ẋ + x = k x(t − τ), ζ = 0.05, k = 0.5: negatively damped at τ = 0 (two roots with
  // Re = ζ > 0); for small τ, k x(t − τ) ≈ k x − kτ ẋ adds damping kτ, so a window of delays
  // stabilises it, and it is lost again at a larger delay. The window is confirmed by the
  // rightmost roots inside and outside it.
  const double zeta = 0.05, k = 0.5;
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -1, 2 * zeta;
  const DelayedPlant g = Plant(A, (Eigen::MatrixXd(2, 1) << 0, 1).finished());
  const Eigen::MatrixXd K = Row({k, 0.0});
  DelayMarginOptions o;
  o.tau_max_s = 30.0;
  const DelayMarginResult r = ComputeDelayMargin(g, K, o);
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
  EXPECT_EQ(r.unstable_roots_at_zero, 2);
  EXPECT_FALSE(r.stable_at_zero);
  EXPECT_EQ(r.delay_margin_s, 0.0);
  ASSERT_GE(r.stable_intervals_s.size(), 1u);
  std::printf("oscillator window(s):");
  for (const auto& iv : r.stable_intervals_s) std::printf(" [%.6f, %.6f]", iv[0], iv[1]);
  std::printf("\n");
  // Closed form of the window's start: G(jω) = k/(1 − ω² − 2jζω), so |G| = 1 where
  // (1 − ω²)² + 4ζ²ω² = k², a quadratic in ω²; the lower root ω₁ has arg G = atan(2ζω₁/(1 − ω₁²))
  // and the window opens at τ = arg G / ω₁ (a stabilising crossing: |G| rises through 1).
  const double b = 2.0 - 4 * zeta * zeta, c0 = 1.0 - k * k;
  const double w1 = std::sqrt(0.5 * (b - std::sqrt(b * b - 4 * c0)));
  const double tau_open = std::atan2(2 * zeta * w1, 1 - w1 * w1) / w1;
  EXPECT_NEAR(r.stable_intervals_s[0][0], tau_open, 1e-10);
  // And each window is confirmed by the rightmost roots inside and just outside it.
  for (const auto& iv : r.stable_intervals_s) {
    const double mid = 0.5 * (iv[0] + iv[1]);
    EXPECT_LT(Abscissa(g, K, mid), 0.0) << "tau " << mid;
    EXPECT_GT(Abscissa(g, K, iv[0] * 0.98), 0.0) << "tau " << iv[0] * 0.98;
    if (iv[1] < o.tau_max_s) EXPECT_GT(Abscissa(g, K, iv[1] * 1.02), 0.0) << "tau " << iv[1] * 1.02;
  }
  EXPECT_GT(Abscissa(g, K, 0.0), 0.0);
  // Kronecker finds the same crossings.
  DelayMarginOptions ok = o;
  ok.method = CrossingMethod::kKronecker;
  const DelayMarginResult rk = ComputeDelayMargin(g, K, ok);
  ASSERT_EQ(rk.stable_intervals_s.size(), r.stable_intervals_s.size());
  for (std::size_t i = 0; i < r.stable_intervals_s.size(); ++i) {
    EXPECT_NEAR(rk.stable_intervals_s[i][0], r.stable_intervals_s[i][0], 1e-6);
    EXPECT_NEAR(rk.stable_intervals_s[i][1], r.stable_intervals_s[i][1], 1e-6);
  }
}

TEST(DelayMargin, DelayedVelocityFeedbackHasStabilitySwitches) {
  // ẍ + x = −c ẋ(t − τ) (stable at τ = 0): two crossing frequencies ω± with ω² ∓ cω − 1 = 0;
  // the destabilising and stabilising branches interleave for small c, giving several windows.
  const double c = 0.2;
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -1, 0;
  const DelayedPlant g = Plant(A, (Eigen::MatrixXd(2, 1) << 0, 1).finished());
  const Eigen::MatrixXd K = Row({0.0, -c});
  DelayMarginOptions o;
  o.tau_max_s = 40.0;
  const DelayMarginResult r = ComputeDelayMargin(g, K, o);
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
  ASSERT_EQ(r.crossing_frequencies_rad_s.size(), 2u);
  const double wm = 0.5 * (-c + std::sqrt(c * c + 4)), wp = 0.5 * (c + std::sqrt(c * c + 4));
  EXPECT_NEAR(r.crossing_frequencies_rad_s[0], wm, 1e-10);
  EXPECT_NEAR(r.crossing_frequencies_rad_s[1], wp, 1e-10);
  EXPECT_GE(r.stable_intervals_s.size(), 2u);
  // The count from the crossings equals the count of right half-plane roots, between every
  // pair of consecutive crossings in the first 25 s.
  for (std::size_t i = 0; i + 1 < r.crossings.size() && r.crossings[i + 1].tau_s < 25.0; ++i) {
    const double mid = 0.5 * (r.crossings[i].tau_s + r.crossings[i + 1].tau_s);
    EXPECT_EQ(r.UnstableRootsAt(mid), UnstableCount(g, K, mid)) << "tau " << mid;
  }
}

TEST(DelayMargin, MultiInputAgreesWithKroneckerAndRightmostRoots) {
  // A random 4-state, 2-input plant with a stabilising LQR-like gain (seeded draw): the sweep and
  // the Kronecker formulation give the same crossings, and the rightmost root crosses the axis
  // exactly at each reported crossing delay.
  std::mt19937 rng(20240601);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 20 && checked < 3; ++trial) {
    Eigen::MatrixXd A(4, 4), B2(4, 2), K(2, 4);
    for (int i = 0; i < A.size(); ++i) A(i) = N(rng);
    for (int i = 0; i < B2.size(); ++i) B2(i) = N(rng);
    for (int i = 0; i < K.size(); ++i) K(i) = 2.0 * N(rng);
    // Shift A so that A + B2K is stable with abscissa −0.3: a stable loop whose delay margin is
    // set by the (large) loop gain.
    const Eigen::VectorXcd mu = (A + B2 * K).eigenvalues();
    A -= (mu.real().maxCoeff() + 0.3) * Eigen::MatrixXd::Identity(4, 4);
    const DelayedPlant g = Plant(A, B2);
    DelayMarginOptions o;
    o.tau_max_s = 3.0;
    const DelayMarginResult r = ComputeDelayMargin(g, K, o);
    if (!r.stable_at_zero || !std::isfinite(r.delay_margin_s)) continue;
    ++checked;
    ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
    DelayMarginOptions ok = o;
    ok.method = CrossingMethod::kKronecker;
    const DelayMarginResult rk = ComputeDelayMargin(g, K, ok);
    ASSERT_TRUE(rk.summary.IsUsable());
    ASSERT_EQ(rk.crossing_frequencies_rad_s.size(), r.crossing_frequencies_rad_s.size()) << "trial " << trial;
    for (std::size_t i = 0; i < r.crossing_frequencies_rad_s.size(); ++i)
      EXPECT_NEAR(rk.crossing_frequencies_rad_s[i], r.crossing_frequencies_rad_s[i],
                  1e-6 * r.crossing_frequencies_rad_s[i]);
    EXPECT_NEAR(rk.delay_margin_s, r.delay_margin_s, 1e-6 * r.delay_margin_s);
    const double ts = r.delay_margin_s;
    EXPECT_LT(Abscissa(g, K, ts * (1 - 1e-3)), 0.0);
    EXPECT_GT(Abscissa(g, K, ts * (1 + 1e-3)), 0.0);
    // Each crossing really puts a root on the axis at ±jω.
    for (const DelayCrossing& c : r.crossings) {
      const Eigen::MatrixXcd M = std::complex<double>(0, c.omega_rad_s) * Eigen::MatrixXcd::Identity(4, 4) -
                                 A.cast<std::complex<double>>() -
                                 (B2 * K).cast<std::complex<double>>() * std::exp(std::complex<double>(0, -c.omega_rad_s * c.tau_s));
      const double smin = Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues()(3);
      EXPECT_LT(smin, 1e-9 * (A.norm() + (B2 * K).norm()));
      EXPECT_NEAR(std::abs(c.loop_eigenvalue), 1.0, 1e-9);
    }
  }
  EXPECT_GE(checked, 1);
}

TEST(DelayMargin, SingleInputRandomPlantAgreesWithTheLoopGainScan) {
  // A seeded random 5-state single-input plant, shifted so that A + B2 K is stable (abscissa
  // −0.2) with a finite delay margin; both finders against the loop-gain scan of the test.
  std::mt19937 rng(20240917);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 20 && checked < 1; ++trial) {
    Eigen::MatrixXd A(5, 5), B2(5, 1), K(1, 5);
    for (int i = 0; i < A.size(); ++i) A(i) = N(rng);
    for (int i = 0; i < B2.size(); ++i) B2(i) = N(rng);
    for (int i = 0; i < K.size(); ++i) K(i) = 3.0 * N(rng);
    const Eigen::VectorXcd mu = (A + B2 * K).eigenvalues();
    A -= (mu.real().maxCoeff() + 0.2) * Eigen::MatrixXd::Identity(5, 5);
    const test_support::LoopGainDelayMargin ref = test_support::SingleInputDelayMargin(A, B2, K);
    if (!std::isfinite(ref.tau_s)) continue;
    ++checked;
    const DelayedPlant g = Plant(A, B2);
    DelayMarginOptions o;
    o.tau_max_s = 2.0 * ref.tau_s;
    const DelayMarginResult r = ComputeDelayMargin(g, K, o);
    ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
    std::printf("random plant (trial %d): delay margin %.9f s, reference %.9f s at %.4f rad/s "
                "(relative difference %.2e), %zu crossing frequencies\n",
                trial, r.delay_margin_s, ref.tau_s, ref.omega_rad_s, r.delay_margin_s / ref.tau_s - 1,
                ref.crossings.size());
    EXPECT_TRUE(r.stable_at_zero);
    EXPECT_NEAR(r.delay_margin_s, ref.tau_s, 1e-4 * ref.tau_s);
    ASSERT_EQ(r.crossing_frequencies_rad_s.size(), ref.crossings.size());
    for (std::size_t i = 0; i < ref.crossings.size(); ++i)
      EXPECT_NEAR(r.crossing_frequencies_rad_s[i], ref.crossings[i].omega_rad_s,
                  1e-4 * ref.crossings[i].omega_rad_s);
    DelayMarginOptions ok = o;
    ok.method = CrossingMethod::kKronecker;
    const DelayMarginResult rk = ComputeDelayMargin(g, K, ok);
    ASSERT_TRUE(rk.summary.IsUsable()) << rk.summary.BriefReport();
    EXPECT_NEAR(rk.delay_margin_s, ref.tau_s, 1e-4 * ref.tau_s);
    // The reference itself: stable just below, unstable just above (rightmost roots).
    EXPECT_LT(Abscissa(g, K, ref.tau_s * (1 - 1e-3)), 0.0);
    EXPECT_GT(Abscissa(g, K, ref.tau_s * (1 + 1e-3)), 0.0);
  }
  EXPECT_EQ(checked, 1);
}

const Eigen::MatrixXd kKI = PaperControllerI();
const Eigen::MatrixXd kKII = PaperControllerII();

TEST(DelayMargin, QuarterCarControllerIKeepsStabilityToAboutThePapersDelay) {
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  DelayMarginOptions o;
  o.tau_max_s = 0.5;
  const DelayMarginResult r = ComputeDelayMargin(g, kKI, o);
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
  std::printf("Controller I: delay margin %.6f s, %zu crossing frequencies:", r.delay_margin_s,
              r.crossing_frequencies_rad_s.size());
  for (double w : r.crossing_frequencies_rad_s) std::printf(" %.4f", w);
  std::printf(" rad/s\n  %s\n", r.summary.BriefReport().c_str());
  EXPECT_TRUE(r.stable_at_zero);
  // Against the loop-gain scan written in the test (test/common/loop_gain_delay_margin.h).
  const test_support::LoopGainDelayMargin ref = test_support::SingleInputDelayMargin(g.A, g.B2, kKI);
  std::printf("  reference: %.9f s at %.4f rad/s (relative difference %.2e)\n", ref.tau_s,
              ref.omega_rad_s, r.delay_margin_s / ref.tau_s - 1);
  EXPECT_NEAR(ref.tau_s, 0.1490, 0.0005);  // about 149 ms
  EXPECT_NEAR(r.delay_margin_s, ref.tau_s, 1e-4 * ref.tau_s);
  ASSERT_EQ(r.crossing_frequencies_rad_s.size(), ref.crossings.size());
  for (std::size_t i = 0; i < ref.crossings.size(); ++i)
    EXPECT_NEAR(r.crossing_frequencies_rad_s[i], ref.crossings[i].omega_rad_s,
                1e-4 * ref.crossings[i].omega_rad_s);
  ASSERT_FALSE(r.stable_intervals_s.empty());
  EXPECT_NEAR(r.stable_intervals_s[0][1], r.delay_margin_s, 1e-12);
  const double ts = r.delay_margin_s;
  EXPECT_LT(Abscissa(g, kKI, ts * (1 - 1e-3)), 0.0);
  EXPECT_GT(Abscissa(g, kKI, ts * (1 + 1e-3)), 0.0);
  DelayMarginOptions ok = o;
  ok.method = CrossingMethod::kKronecker;
  const DelayMarginResult rk = ComputeDelayMargin(g, kKI, ok);
  EXPECT_NEAR(rk.delay_margin_s, ts, 1e-6 * ts);
}

TEST(DelayMargin, QuarterCarControllerIIIsUnstableAt24ms) {
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  DelayMarginOptions o;
  o.tau_max_s = 0.2;
  const DelayMarginResult r = ComputeDelayMargin(g, kKII, o);
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
  std::printf("Controller II: delay margin %.6f s\n", r.delay_margin_s);
  EXPECT_TRUE(r.stable_at_zero);
  const test_support::LoopGainDelayMargin ref = test_support::SingleInputDelayMargin(g.A, g.B2, kKII);
  std::printf("  reference: %.9f s at %.4f rad/s (relative difference %.2e)\n", ref.tau_s,
              ref.omega_rad_s, r.delay_margin_s / ref.tau_s - 1);
  EXPECT_NEAR(ref.tau_s, 0.02367, 0.00005);  // about 23.67 ms
  EXPECT_NEAR(r.delay_margin_s, ref.tau_s, 1e-4 * ref.tau_s);
  EXPECT_LT(r.delay_margin_s, 0.024);
  EXPECT_FALSE(r.IsStableAt(0.024));
  EXPECT_GT(Abscissa(g, kKII, 0.024), 0.0);
  const double ts = r.delay_margin_s;
  EXPECT_LT(Abscissa(g, kKII, ts * (1 - 1e-3)), 0.0);
  EXPECT_GT(Abscissa(g, kKII, ts * (1 + 1e-3)), 0.0);
}

TEST(DelayMargin, RightmostRealPartChangesSignAtEveryCrossingOfTheQuarterCar) {
  // At each crossing delay the number of right half-plane roots changes by the reported ±2.
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  for (const Eigen::MatrixXd& K : {kKI, kKII}) {
    DelayMarginOptions o;
    o.tau_max_s = 0.4;
    const DelayMarginResult r = ComputeDelayMargin(g, K, o);
    ASSERT_TRUE(r.summary.IsUsable());
    int checked = 0;
    for (const DelayCrossing& c : r.crossings) {
      if (checked++ >= 6) break;
      const double d = 1e-4 * c.tau_s;
      EXPECT_EQ(UnstableCount(g, K, c.tau_s + d) - UnstableCount(g, K, c.tau_s - d), 2 * c.direction)
          << "crossing at tau " << c.tau_s << " omega " << c.omega_rad_s;
    }
    EXPECT_GT(checked, 0);
  }
}

TEST(DelayMargin, OptionsAndInputsAreValidated) {
  std::string why;
  DelayMarginOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.tau_max_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("tau_max_s"), std::string::npos);
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  EXPECT_THROW(ComputeDelayMargin(g, Eigen::MatrixXd::Zero(2, 4)), std::invalid_argument);
  EXPECT_THROW(ComputeDelayMargin(g, kKI, o), std::invalid_argument);
  EXPECT_EQ(CrossingMethodFromString(ToString(CrossingMethod::kKronecker)), CrossingMethod::kKronecker);
  EXPECT_EQ(DelayMarginTerminationFromString(ToString(DelayMarginTermination::kInconsistent)),
            DelayMarginTermination::kInconsistent);
  EXPECT_THROW(CrossingMethodFromString("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::sim
