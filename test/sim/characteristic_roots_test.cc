// Rightmost characteristic roots by Chebyshev collocation + Newton: closed forms, convergence in
// the discretisation degree, the τ = 0 limit, and an argument-principle count as an independent
// check of the number of right half-plane roots.

#include "tausynth/sim/characteristic_roots.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tausynth/roads/pi.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using Cd = std::complex<double>;
using roads::kPi;

DelayedPlant Plant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B2) {
  DelayedPlant g;
  g.A = A;
  g.B2 = B2;
  g.B1 = Eigen::MatrixXd::Zero(A.rows(), 1);
  return g;
}

Cd Det(const DelayedPlant& g, const Eigen::MatrixXd& K, double tau, Cd s) {
  const int n = g.n();
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - g.A.cast<Cd>() -
                             (g.B2 * K).cast<Cd>() * std::exp(-s * tau);
  return M.determinant();
}

// Number of zeros of Δ(s) inside the rectangle [σ0, σ1] × [−W, W], by the argument principle:
// the total change of arg Δ along the boundary over 2π (Δ is analytic; the contour is sampled
// finely enough that no step changes the argument by more than π/4).
int ZerosInRectangle(const DelayedPlant& g, const Eigen::MatrixXd& K, double tau, double s0, double s1, double W) {
  std::vector<Cd> corners = {{s0, -W}, {s1, -W}, {s1, W}, {s0, W}, {s0, -W}};
  double total = 0.0;
  for (int e = 0; e < 4; ++e) {
    const Cd a = corners[e], b = corners[e + 1];
    Cd prev = Det(g, K, tau, a);
    double t = 0.0, dt = 1e-4;
    while (t < 1.0) {
      double tn = std::min(1.0, t + dt);
      Cd cur = Det(g, K, tau, a + (b - a) * tn);
      double d = std::arg(cur / prev);
      if (std::abs(d) > kPi / 8 && dt > 1e-9) {
        dt *= 0.5;
        continue;
      }
      total += d;
      prev = cur;
      t = tn;
      if (std::abs(d) < kPi / 64) dt = std::min(dt * 2.0, 1e-2);
    }
  }
  return static_cast<int>(std::lround(total / (2 * kPi)));
}

TEST(CharacteristicRoots, PureDelayWithGainPiOverTwoHasRootsOnTheAxis) {
  // ẋ = −(π/2) x(t − 1): s = ±jπ/2 are roots (e^{∓jπ/2} = ∓j), and they are the rightmost.
  const DelayedPlant g = Plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1));
  const Eigen::MatrixXd K = Eigen::MatrixXd::Constant(1, 1, -kPi / 2);
  const CharacteristicRootsResult r = RightmostRoots(g, K, 1.0);
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
  ASSERT_GE(r.roots.size(), 2u);
  EXPECT_NEAR(r.roots[0].s.real(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(r.roots[0].s.imag()), kPi / 2, 1e-12);
  EXPECT_NEAR(r.roots[1].s.imag(), -r.roots[0].s.imag(), 1e-12);
}

TEST(CharacteristicRoots, ScalarRealRootMatchesScalarNewton) {
  // ẋ = −x(t − τ), τ = 0.2 < 1/e: the rightmost root is real, s = −e^{−sτ}.
  const double tau = 0.2;
  double s = -1.0;
  for (int i = 0; i < 50; ++i) s -= (s + std::exp(-s * tau)) / (1.0 - tau * std::exp(-s * tau));
  const DelayedPlant g = Plant(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1));
  const CharacteristicRootsResult r = RightmostRoots(g, -Eigen::MatrixXd::Ones(1, 1), tau);
  ASSERT_TRUE(r.summary.IsUsable());
  EXPECT_NEAR(r.roots[0].s.real(), s, 1e-12);
  EXPECT_NEAR(r.roots[0].s.imag(), 0.0, 1e-12);
  EXPECT_NEAR(r.spectral_abscissa, s, 1e-12);
}

TEST(CharacteristicRoots, ZeroDelayGivesTheEigenvaluesOfTheClosedLoop) {
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  Eigen::MatrixXd K(1, 4);
  K = PaperControllerI();
  const CharacteristicRootsResult r = RightmostRoots(g, K, 0.0);
  ASSERT_EQ(r.roots.size(), 4u);
  const Eigen::VectorXcd mu = (g.A + g.B2 * K).eigenvalues();
  for (const auto& root : r.roots) {
    double best = 1e300;
    for (int i = 0; i < 4; ++i) best = std::min(best, std::abs(mu(i) - root.s));
    EXPECT_LT(best, 1e-10 * std::abs(root.s));
    EXPECT_LT(root.residual, 1e-12);
  }
}

TEST(CharacteristicRoots, IndependentOfTheCollocationDegreeAndSatisfyTheEquation) {
  // The quarter car with Controller I at two delays: the rightmost roots from N = 32, 64 and 96
  // agree after polishing, and each has a tiny residual on the true characteristic equation.
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  Eigen::MatrixXd K(1, 4);
  K = PaperControllerI();
  for (double tau : {0.02, 0.12}) {
    std::vector<CharacteristicRootsResult> rs;
    for (int N : {32, 64, 96}) {
      CharacteristicRootsOptions o;
      o.collocation_degree = N;
      o.max_roots = 6;
      rs.push_back(RightmostRoots(g, K, tau, o));
      ASSERT_TRUE(rs.back().summary.IsUsable()) << rs.back().summary.BriefReport();
      ASSERT_GE(rs.back().roots.size(), 6u);
    }
    // Compared as sets (a conjugate pair may come in either order).
    for (int i = 0; i < 6; ++i) {
      const Cd s = rs[2].roots[i].s;
      EXPECT_LT(rs[2].roots[i].residual, 1e-12);
      for (int j = 0; j < 2; ++j) {
        double best = 1e300;
        for (const auto& q : rs[j].roots) best = std::min(best, std::abs(q.s - s));
        EXPECT_LT(best, 1e-9 * std::abs(s)) << "tau " << tau << " N index " << j << " root " << s;
      }
    }
  }
}

TEST(CharacteristicRoots, RightHalfPlaneCountAgreesWithTheArgumentPrinciple) {
  // Seeded random 3-state, 2-input loops at a few delays: the roots found with Re > −0.5 inside
  // |Im| < W match the winding number of Δ(s) around that rectangle.
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::MatrixXd A(3, 3), B2(3, 2), K(2, 3);
    for (int i = 0; i < A.size(); ++i) A(i) = N(rng);
    for (int i = 0; i < B2.size(); ++i) B2(i) = N(rng);
    for (int i = 0; i < K.size(); ++i) K(i) = N(rng);
    const DelayedPlant g = Plant(A, B2);
    for (double tau : {0.3, 1.1}) {
      CharacteristicRootsOptions o;
      o.max_roots = 60;
      const CharacteristicRootsResult r = RightmostRoots(g, K, tau, o);
      ASSERT_TRUE(r.summary.IsUsable()) << r.summary.BriefReport();
      const double s0 = -0.5, s1 = 10.0, W = 12.0;
      int inside = 0;
      for (const auto& root : r.roots)
        if (root.s.real() > s0 && root.s.real() < s1 && std::abs(root.s.imag()) < W) ++inside;
      // The returned list must reach below s0 for the count to be complete.
      if (r.roots.back().s.real() > s0) continue;
      EXPECT_EQ(inside, ZerosInRectangle(g, K, tau, s0, s1, W)) << "trial " << trial << " tau " << tau;
      ++checked;
    }
  }
  EXPECT_GE(checked, 6);
}

TEST(CharacteristicRoots, OptionsAndInputsAreValidated) {
  CharacteristicRootsOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.collocation_degree = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("collocation_degree"), std::string::npos);
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  EXPECT_THROW(RightmostRoots(g, Eigen::MatrixXd::Zero(1, 4), -0.1), std::invalid_argument);
  EXPECT_THROW(RightmostRoots(g, Eigen::MatrixXd::Zero(1, 3), 0.1), std::invalid_argument);
  EXPECT_EQ(CharacteristicRootsTerminationFromString("not_polished"), CharacteristicRootsTermination::kNotPolished);
  EXPECT_THROW(CharacteristicRootsTerminationFromString("x"), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::sim
