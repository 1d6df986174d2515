// Soundness of the Bessel–Legendre certificates on a seeded campaign of random plants: every
// certified (τ̄, γ) is checked against sim's exact delay margin and true worst-case norm on
// [0, τ̄]. Zero false certificates is the requirement; the certified τ̄ is also compared with the
// gain's true limit to see that the campaign is not vacuous.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "tausynth/sim/delay_margin.h"
#include "methods/bessel_legendre/bessel_legendre_analysis.h"
#include "tausynth/synth/true_norm.h"
#include "tausynth/synth/bessel_legendre_certificate.h"
#include "tausynth/synth/search.h"
#include "methods/true_norm/true_norm_search.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

enum class Family { kStable, kUnstable, kLightlyDamped, kIntegratorChain };
const char* Name(Family f) {
  switch (f) {
    case Family::kStable: return "stable";
    case Family::kUnstable: return "unstable";
    case Family::kLightlyDamped: return "lightly damped";
    case Family::kIntegratorChain: return "integrator chain";
  }
  return "";
}

MatrixXd Random(int r, int c, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = N(*rng);
  return M;
}

// A plant of the family with one input, one disturbance and z = [C x; u(t − τ)].
Plant MakePlant(Family f, int n, std::mt19937_64* rng) {
  Plant p;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  switch (f) {
    case Family::kStable: {
      p.A = Random(n, n, rng);
      const double a = p.A.eigenvalues().real().maxCoeff();
      p.A -= (a + 0.2 + U(*rng)) * MatrixXd::Identity(n, n);
      break;
    }
    case Family::kUnstable: {
      p.A = Random(n, n, rng);
      const double a = p.A.eigenvalues().real().maxCoeff();
      p.A += (0.1 + 0.5 * U(*rng) - a) * MatrixXd::Identity(n, n);  // rightmost pole at +0.1…0.6
      break;
    }
    case Family::kLightlyDamped: {
      // Oscillators of damping 0.01-0.05 (one real pole if n is odd), mixed by a random basis.
      MatrixXd D = MatrixXd::Zero(n, n);
      for (int i = 0; i + 1 < n; i += 2) {
        const double w = 0.5 + 2.0 * U(*rng), z = 0.01 + 0.04 * U(*rng);
        D(i, i + 1) = 1.0;
        D(i + 1, i) = -w * w;
        D(i + 1, i + 1) = -2.0 * z * w;
      }
      if (n % 2) D(n - 1, n - 1) = -0.5 - U(*rng);
      const MatrixXd T = MatrixXd::Identity(n, n) + 0.3 * Random(n, n, rng);
      p.A = T * D * T.inverse();
      break;
    }
    case Family::kIntegratorChain: {
      p.A = MatrixXd::Zero(n, n);
      for (int i = 0; i + 1 < n; ++i) p.A(i, i + 1) = 1.0;
      p.A += 0.05 * Random(n, n, rng);
      break;
    }
  }
  p.B2 = Random(n, 1, rng);
  if (f == Family::kIntegratorChain) p.B2 = MatrixXd::Zero(n, 1), p.B2(n - 1, 0) = 1.0 + 0.2 * U(*rng);
  p.B1 = Random(n, 1, rng);
  p.C1 = MatrixXd::Zero(2, n);
  p.C1.row(0) = Random(1, n, rng);
  p.D12 = MatrixXd::Zero(2, 1);
  p.D12(1, 0) = 1.0;
  return p;
}

TEST(BesselLegendreSoundness, RandomPlantCampaignHasNoFalseCertificate) {
  std::mt19937_64 rng(20250611);
  const Family families[] = {Family::kStable, Family::kUnstable, Family::kLightlyDamped, Family::kIntegratorChain};
  int plants = 0, certified = 0, false_certificates = 0;
  double ratio_sum = 0.0;
  for (int k = 0; k < 44; ++k) {
    const Family fam = families[k % 4];
    const int n = 2 + (k / 4) % 2;
    const Plant p = MakePlant(fam, n, &rng);
    // A stabilising gain: the BRL design at twice the delay-free optimum.
    DesignOptions o;
    o.random_starts = 0;
    const DesignResult brl_min = DesignMinGamma(p, "brl", 0.0, o);
    if (!brl_min.certified) continue;
    const DesignResult brl = Design(p, "brl", 2.0 * brl_min.gamma, 0.0, o);
    if (!brl.certified) continue;
    ++plants;
    const MatrixXd K = brl.K;
    const TrueNormFigures at0 = EvaluateTrueNorm(p, K, 0.0, 0.0, 2);
    const double gamma = 1.3 * at0.max_norm;
    SearchOptions so;
    so.method = "bessel_legendre";
    so.fixed_gain = K;
    so.design.order = 2;
    so.design.max_pieces = 3;
    so.tau_tolerance_s = 1e-3;
    so.tau_bar_good_s = 1e-3;
    so.tau_bar_bad_s = 1.0;
    so.tau_bar_limit_s = 20.0;
    const SearchSummary s = SearchMaxTauBar(p, gamma, so);
    if (!s.has_certified || !s.design) {
      std::printf("plant %d (%s, n = %d): not certified: %s (delay margin %g)\n", k, Name(fam), n, s.message.c_str(),
                  EvaluateTrueNorm(p, K, gamma, 0.0, 2).delay_margin_s);
      continue;
    }
    ++certified;
    const DesignResult& r = *s.design;
    // The stored certificate re-checks from the matrices alone.
    EXPECT_TRUE(CheckBesselLegendre(p, K, gamma, r.order, r.breakpoints_s, r.certificate, CertificateOptions()).certified);
    // The truth: exact delay margin beyond τ̄, true norm on [0, τ̄] at most γ.
    const TrueNormFigures truth = EvaluateTrueNorm(p, K, gamma, s.best_certified, 41);
    const bool sound = truth.delay_margin_s > s.best_certified && truth.max_norm <= gamma * (1.0 + 1e-6) &&
                       !(truth.tau_limit_s < s.best_certified);
    if (!sound) {
      ++false_certificates;
      ADD_FAILURE() << "plant " << k << " (" << Name(fam) << ", n = " << n << "): certified tau_bar " << s.best_certified
                    << " at gamma " << gamma << " but delay margin " << truth.delay_margin_s << ", max norm "
                    << truth.max_norm << ", true limit " << truth.tau_limit_s;
    }
    if (std::isfinite(truth.tau_limit_s) && truth.tau_limit_s > 0) ratio_sum += s.best_certified / truth.tau_limit_s;
  }
  std::printf("campaign: %d plants, %d certified, %d false certificates, mean certified / true limit %.3f\n", plants,
              certified, false_certificates, certified ? ratio_sum / certified : 0.0);
  EXPECT_GE(plants, 40);
  EXPECT_GE(certified, 30);
  EXPECT_EQ(false_certificates, 0);
}

}  // namespace
}  // namespace tausynth::synth
