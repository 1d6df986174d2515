// The one norm routine of every report (hinf_norm.h): at τ = 0 it agrees with the Hamiltonian
// bisection to 1e-9 relative on seeded random stable loops of several families (generic MIMO
// with feedthrough, lightly damped, two close peaks, badly scaled, stiff), and the maximum over
// [0, τ̄] does not depend on the τ grid's spacing. With a delay, each norm agrees with a dense
// sweep of σ_max computed independently (Eigen's LU of jωI − A − B2 K e^{−jωτ}), polished by a
// golden section, to 1e-9 relative.

#include "tausynth/sim/hinf_norm.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

enum class Family { kGeneric, kLightlyDamped, kClosePeaks, kBadlyScaled, kStiff };
const char* Name(Family f) {
  switch (f) {
    case Family::kGeneric: return "generic";
    case Family::kLightlyDamped: return "lightly_damped";
    case Family::kClosePeaks: return "close_peaks";
    case Family::kBadlyScaled: return "badly_scaled";
    case Family::kStiff: return "stiff";
  }
  return "?";
}

struct Loop {
  DelayedPlant g;
  PlantOutputs z;
  Eigen::MatrixXd K;
};

// A closed-loop matrix of the family (Hurwitz), then A = Acl − B2 K for a random K.
Loop Draw(Family f, int index) {
  std::mt19937_64 rng(7919ull * (static_cast<int>(f) + 1) + 104729ull * index);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r * c; ++i) M(i) = N(rng);
    return M;
  };
  const int m = 1 + index % 2, p = 1 + (index / 2) % 2, q = 1 + index % 3;
  int n = 2 + index % 5;
  Eigen::MatrixXd Acl;
  auto oscillators = [&](const std::vector<std::pair<double, double>>& wz) {  // (ω, ζ) pairs
    n = 2 * static_cast<int>(wz.size());
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    for (size_t k = 0; k < wz.size(); ++k) {
      const double w = wz[k].first, z = wz[k].second;
      D.block(2 * k, 2 * k, 2, 2) << -z * w, w * std::sqrt(1 - z * z), -w * std::sqrt(1 - z * z), -z * w;
    }
    const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n) + 0.3 * rnd(n, n);
    return Eigen::MatrixXd(V * D * V.inverse());
  };
  switch (f) {
    case Family::kGeneric:
    case Family::kBadlyScaled: {
      Acl = rnd(n, n);
      const double a = Acl.eigenvalues().real().maxCoeff();
      Acl -= (a + 0.05 + U(rng)) * Eigen::MatrixXd::Identity(n, n);
      break;
    }
    case Family::kLightlyDamped:
      Acl = oscillators({{0.5 + 50 * U(rng), 0.002 + 0.05 * U(rng)}, {0.5 + 50 * U(rng), 0.002 + 0.05 * U(rng)}});
      break;
    case Family::kClosePeaks: {
      const double w = 1 + 20 * U(rng);
      Acl = oscillators({{w, 0.01}, {w * (1.0 + 0.01 + 0.01 * U(rng)), 0.01}});
      break;
    }
    case Family::kStiff: {
      Acl = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) Acl(i, i) = -std::pow(10.0, 6.0 * i / std::max(1, n - 1) - 1.0);
      const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n) + 0.3 * rnd(n, n);
      Acl = V * Acl * V.inverse();
      break;
    }
  }
  Loop l;
  l.g.B1 = rnd(n, p);
  l.g.B2 = rnd(n, m);
  l.K = rnd(m, n);
  l.g.A = Acl - l.g.B2 * l.K;
  l.z.C = rnd(q, n);
  l.z.D = rnd(q, m);
  l.z.E = (index % 2 == 0) ? Eigen::MatrixXd(0.3 * rnd(q, p)) : Eigen::MatrixXd::Zero(q, p);
  for (int i = 0; i < q; ++i) l.z.names.push_back("z" + std::to_string(i));
  if (f == Family::kBadlyScaled) {
    // States rescaled by 10^±3: x̃ = T x.
    Eigen::VectorXd t(n);
    for (int i = 0; i < n; ++i) t(i) = std::pow(10.0, (i % 3 - 1) * 3.0);
    const Eigen::MatrixXd T = t.asDiagonal(), Ti = t.cwiseInverse().asDiagonal();
    l.g.A = T * l.g.A * Ti;
    l.g.B1 = T * l.g.B1;
    l.g.B2 = T * l.g.B2;
    l.K = l.K * Ti;
    l.z.C = l.z.C * Ti;
  }
  return l;
}

TEST(HinfNormAccuracy, ReportedNormAtZeroDelayAgreesWithHamiltonianBisectionTo1e9) {
  // The reference: bisection to 1e-12, a loose axis test (1e-6 of the balanced Hamiltonian's
  // norm) with every "below the norm" confirmed by a witness frequency.
  HamiltonianHinfOptions ho;
  ho.relative_tolerance = 1e-12;
  ho.axis_tolerance = 1e-6;
  int checked = 0;
  double worst = 0.0;
  for (Family f : {Family::kGeneric, Family::kLightlyDamped, Family::kClosePeaks, Family::kBadlyScaled,
                   Family::kStiff}) {
    for (int i = 0; i < 8; ++i) {
      const Loop l = Draw(f, i);
      ASSERT_LT((l.g.A + l.g.B2 * l.K).eigenvalues().real().maxCoeff(), 0.0);
      const HinfNormResult ref = DelayFreeHinfNormHamiltonian(l.g, l.z, l.K, ho);
      ASSERT_EQ(ref.summary.termination, HinfNormTermination::kSuccess) << Name(f) << " " << i;
      const HinfNormResult r = DelayedHinfNormAssumingStable(l.g, l.z, l.K, 0.0);
      const double rel = std::abs(r.norm - ref.norm) / ref.norm;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-9) << Name(f) << " " << i << ": " << r.norm << " vs " << ref.norm;
      // The reported frequency attains the reported norm (a limit at ω = 0 or ∞ is its own).
      if (r.peak_omega_rad_s > 0 && std::isfinite(r.peak_omega_rad_s))
        EXPECT_NEAR(ClosedLoopGain(l.g, l.z, l.K, 0.0, r.peak_omega_rad_s), r.norm, 1e-12 * r.norm);
      ++checked;
    }
  }
  std::printf("%d loops, worst relative difference from the bisection %.2e\n", checked, worst);
  EXPECT_EQ(checked, 40);
}

// σ_max(H(jω)) by Eigen's LU, apart from the routine's own evaluation (closed_loop_response.h).
double ReferenceGain(const Loop& l, double tau, double w) {
  using C = std::complex<double>;
  const C e = std::exp(C(0.0, -w * tau));
  const Eigen::MatrixXcd M = C(0.0, w) * Eigen::MatrixXcd::Identity(l.g.n(), l.g.n()) - l.g.A.cast<C>() -
                             e * (l.g.B2 * l.K).cast<C>();
  const Eigen::MatrixXcd H =
      (l.z.C.cast<C>() + e * (l.z.D * l.K).cast<C>()) * M.partialPivLu().solve(l.g.B1.cast<C>()) + l.z.E.cast<C>();
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(H).singularValues()(0);
}

// The supremum by a dense log grid over [lo, hi] (every local maximum polished by a golden section
// between its neighbours), the DC gain and the ω → ∞ limit σ_max(E).
double DenseSweepNorm(const Loop& l, double tau, double lo, double hi, int points) {
  std::vector<double> w(points), f(points);
  for (int i = 0; i < points; ++i) {
    w[i] = lo * std::pow(hi / lo, static_cast<double>(i) / (points - 1));
    f[i] = ReferenceGain(l, tau, w[i]);
  }
  double best = std::max({l.z.E.size() ? Eigen::JacobiSVD<Eigen::MatrixXd>(l.z.E).singularValues()(0) : 0.0,
                           ReferenceGain(l, tau, 0.0), f.front(), f.back()});
  for (int i = 1; i + 1 < points; ++i) {
    if (!(f[i] >= f[i - 1] && f[i] >= f[i + 1])) continue;
    double a = w[i - 1], b = w[i + 1];
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = ReferenceGain(l, tau, x1), f2 = ReferenceGain(l, tau, x2);
    for (int k = 0; k < 200 && b - a > 1e-13 * b; ++k) {
      if (f1 < f2) {
        a = x1; x1 = x2; f1 = f2; x2 = a + r * (b - a); f2 = ReferenceGain(l, tau, x2);
      } else {
        b = x2; x2 = x1; f2 = f1; x1 = b - r * (b - a); f1 = ReferenceGain(l, tau, x1);
      }
    }
    best = std::max({best, f[i], f1, f2});
  }
  return best;
}

TEST(HinfNormAccuracy, ReportedNormWithDelayAgreesWithADenseSweepTo1e9) {
  int checked = 0;
  double worst = 0.0;
  auto check = [&](const Loop& l, double tau_bar, int delays, const std::string& what) {
    const HinfDelaySweep s = HinfNormOverDelays(l.g, l.z, l.K, tau_bar, delays);
    for (const HinfDelayPoint& pt : s.points) {
      if (!pt.stable) continue;
      const Eigen::VectorXcd mu = (l.g.A + l.g.B2 * l.K).eigenvalues();
      double top = 1.0;
      for (int i = 0; i < mu.size(); ++i) top = std::max(top, std::abs(mu(i)));
      const double dense = DenseSweepNorm(l, pt.tau_s, 1e-3, 1e3 * top, 40000);
      const double rel = std::abs(pt.norm - dense) / dense;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-9) << what << " at tau = " << pt.tau_s << ": " << pt.norm << " vs dense " << dense;
      ++checked;
    }
  };
  // The quarter car with the gain of `search --max-tau-bar --gamma 11` on data/quarter_car.toml,
  // on [0, 44.1 ms]: near-coincident grid points once made a false local maximum at 4.4 ms
  // (6.825640 against 6.825670).
  const QuarterCarParams p;
  Loop qc;
  qc.g = QuarterCarPlant(p);
  qc.z = QuarterCarPerformance(p, 21.0, 42.0);
  qc.K.resize(1, 4);
  qc.K << -5056.815207210208, -7091.051443678454, -8976.842202924132, -564.655914734745;
  check(qc, 0.044118534762747, 21, "quarter car");
  for (Family f : {Family::kGeneric, Family::kLightlyDamped, Family::kClosePeaks}) {
    for (int i = 0; i < 4; ++i) {
      const Loop l = Draw(f, i);
      // A delay range inside the loop's delay margin (the unstable points are skipped).
      check(l, 0.2 / std::max(1.0, (l.g.B2 * l.K).norm()), 3, Name(f) + std::string(" ") + std::to_string(i));
    }
  }
  std::printf("%d (loop, delay) points, worst relative difference from the dense sweep %.2e\n", checked, worst);
  EXPECT_GE(checked, 40);
}

TEST(HinfNormAccuracy, MaximumOverDelaysDoesNotDependOnTheGrid) {
  // Controller I on [0, 26 ms]: 11 and 21 grid points give the same refined maximum.
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  const Eigen::MatrixXd K = PaperControllerI();
  const HinfDelaySweep a = HinfNormOverDelays(g, z, K, 0.026, 11), b = HinfNormOverDelays(g, z, K, 0.026, 21);
  ASSERT_TRUE(a.stable_on_grid && b.stable_on_grid);
  std::printf("max over [0, 26 ms]: %.12g at %.6g s (11 points), %.12g at %.6g s (21 points)\n", a.max_norm,
              a.tau_at_max_s, b.max_norm, b.tau_at_max_s);
  EXPECT_NEAR(a.max_norm, b.max_norm, 1e-9 * b.max_norm);
  for (const HinfDelaySweep* s : {&a, &b})
    for (const HinfDelayPoint& pt : s->points) EXPECT_LE(pt.norm, s->max_norm);
}

}  // namespace
}  // namespace tausynth::sim
