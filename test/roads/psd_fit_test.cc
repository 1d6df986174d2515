// Ceres fit of Eq. (31): recovery of known roads, robustness, standard errors, data checks.
#include "tausynth/roads/psd_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tausynth/roads/iso8608.h"
#include "tausynth/roads/road_profile.h"

namespace tausynth::roads {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TwoSlopePsd PaperPsd() { return TwoSlopePsd{256e-6, 2.0, 1.5, 1.0 / kTwoPi}; }

RoadProfile Road(const TwoSlopePsd& psd, std::uint64_t seed, bool gaussian, double length_m = 10000.0) {
  ProfileGenerationOptions g;
  g.length_m = length_m;
  g.dx_m = 0.05;
  g.seed = seed;
  g.random_amplitudes = gaussian;
  return GenerateRoadProfile(psd, g);
}

struct Stats {
  double mean = 0, sd = 0;
};
Stats MeanSd(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(v.size() - 1));
  return s;
}

struct Recovery {
  Stats sg0_rel, n1, n2;         // errors: Sg0 relative, n1 and n2 absolute
  double se_sg0_rel = 0, se_n1 = 0, se_n2 = 0;  // mean reported standard errors
};

Recovery Recover(const TwoSlopePsd& truth, int runs, bool gaussian, std::uint64_t seed0) {
  std::vector<double> e0, e1, e2;
  Recovery r;
  for (int i = 0; i < runs; ++i) {
    const PsdFitSummary f = FitRoadPsd(Road(truth, seed0 + i, gaussian));
    EXPECT_EQ(f.termination, PsdFitTermination::kConverged) << f.FullReport();
    EXPECT_TRUE(f.IsUsable());
    EXPECT_TRUE(f.ceres.covariance_ok);
    EXPECT_DOUBLE_EQ(f.psd.Omega0_rad_per_m, truth.Omega0_rad_per_m);
    e0.push_back(f.psd.Sg0_m3 / truth.Sg0_m3 - 1.0);
    e1.push_back(f.psd.n1 - truth.n1);
    e2.push_back(f.psd.n2 - truth.n2);
    r.se_sg0_rel += f.std_error.Sg0_m3 / truth.Sg0_m3 / runs;
    r.se_n1 += f.std_error.n1 / runs;
    r.se_n2 += f.std_error.n2 / runs;
  }
  r.sg0_rel = MeanSd(e0);
  r.n1 = MeanSd(e1);
  r.n2 = MeanSd(e2);
  return r;
}

void Print(const char* what, const Recovery& r) {
  std::printf(
      "%-28s bias/spread (reported se): Sg0 %+6.2f%% / %5.2f%% (%5.2f%%)  n1 %+7.4f / %6.4f (%6.4f)  "
      "n2 %+7.4f / %6.4f (%6.4f)\n",
      what, 100 * r.sg0_rel.mean, 100 * r.sg0_rel.sd, 100 * r.se_sg0_rel, r.n1.mean, r.n1.sd, r.se_n1, r.n2.mean,
      r.n2.sd, r.se_n2);
}

void ExpectRecovered(const Recovery& r) {
  EXPECT_LT(std::fabs(r.sg0_rel.mean), 0.05);
  EXPECT_LT(std::fabs(r.n1.mean), 0.05);
  EXPECT_LT(std::fabs(r.n2.mean), 0.05);
}

// The reported standard errors describe the scatter between seeds (within a factor 1.6; the
// spread itself is estimated from 20 draws, ±16 %).
void ExpectCalibrated(const Recovery& r) {
  EXPECT_GT(r.se_sg0_rel / r.sg0_rel.sd, 1 / 1.6);
  EXPECT_LT(r.se_sg0_rel / r.sg0_rel.sd, 1.6);
  EXPECT_GT(r.se_n1 / r.n1.sd, 1 / 1.6);
  EXPECT_LT(r.se_n1 / r.n1.sd, 1.6);
  EXPECT_GT(r.se_n2 / r.n2.sd, 1 / 1.6);
  EXPECT_LT(r.se_n2 / r.n2.sd, 1.6);
}

TEST(PsdFit, RecoversThePapersRoad) {
  // 20 seeded 10 km profiles at 0.05 m, S_g(Ω0) = 256e−6 m³, n1 = 2, n2 = 1.5, Ω0 = 1/(2π):
  // with the spectral representation of Eq. (32) (deterministic amplitudes) and as a Gaussian road.
  const Recovery det = Recover(PaperPsd(), 20, false, 1000);
  Print("paper, deterministic amp.", det);
  ExpectRecovered(det);
  ExpectCalibrated(det);
  const Recovery gau = Recover(PaperPsd(), 20, true, 2000);
  Print("paper, Gaussian", gau);
  ExpectRecovered(gau);
  ExpectCalibrated(gau);
}

TEST(PsdFit, RecoversEveryIso8608Class) {
  // n1 = n2 = 2, Gaussian roads. The fit is scale-equivariant (only ln S_g(Ω0) moves), so fewer
  // profiles per class suffice; the class of the fitted road must be the true one.
  constexpr int kRunsPerClass = 10;
  for (int i = 0; i < kNumIso8608Classes; ++i) {
    const Iso8608Class c = Iso8608ClassFromIndex(i);
    const TwoSlopePsd truth = Iso8608Psd(c);
    std::vector<double> e0, e1, e2;
    for (int s = 0; s < kRunsPerClass; ++s) {
      const PsdFitSummary f = FitRoadPsd(Road(truth, 3000 + 100 * i + s, true));
      ASSERT_TRUE(f.IsUsable()) << f.FullReport();
      EXPECT_EQ(f.iso8608_class, c) << f.BriefReport();
      EXPECT_NEAR(f.Gd_n0_m3, Iso8608Gd0_m3(f.psd), 1e-15);
      e0.push_back(f.psd.Sg0_m3 / truth.Sg0_m3 - 1.0);
      e1.push_back(f.psd.n1 - truth.n1);
      e2.push_back(f.psd.n2 - truth.n2);
    }
    Recovery r;
    r.sg0_rel = MeanSd(e0);
    r.n1 = MeanSd(e1);
    r.n2 = MeanSd(e2);
    const std::string name = "ISO 8608 class " + ToString(c);
    Print(name.c_str(), r);
    ExpectRecovered(r);
  }
}

// Replaces 1 % of the samples (every 100th, from a seeded offset) by ±10 σ spikes.
RoadProfile WithSpikes(RoadProfile p, std::uint64_t seed) {
  const double sd = std::sqrt(p.Variance_m2());
  const double mean = [&] {
    double m = 0;
    for (double z : p.z_m) m += z;
    return m / static_cast<double>(p.size());
  }();
  std::uint64_t s = seed;
  for (std::size_t i = 0; i < p.size(); i += 100) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const std::size_t j = std::min(p.size() - 1, i + static_cast<std::size_t>((s >> 33) % 100));
    p.z_m[j] = mean + ((s >> 20) & 1 ? 10.0 : -10.0) * sd;
  }
  return p;
}

TEST(PsdFit, RobustFitSurvivesSpikes) {
  // 1 % of the samples replaced by ±10 σ spikes. The robust fit (despiking + Huber, the default)
  // stays within 10 % in S_g(Ω0); the plain least-squares fit of the raw profile does not
  // describe the road: the spikes are a white floor that flattens n2 to ~0, so that its PSD is
  // orders of magnitude off at short wavelengths, and S_g(Ω0) is off by more than 10 % for at
  // least one of the seeds (by chance the floor and the flattened slope can cross near Ω0).
  PsdFitOptions plain;
  plain.despike = false;
  plain.loss = RobustLoss::kNone;
  const TwoSlopePsd truth = PaperPsd();
  double worst_naive = 0.0, sum_naive = 0.0, sum_robust = 0.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const RoadProfile spiky = WithSpikes(Road(truth, 500 + seed, true), seed);
    const PsdFitSummary robust = FitRoadPsd(spiky);
    const PsdFitSummary naive = FitRoadPsd(spiky, plain);
    ASSERT_TRUE(robust.IsUsable()) << robust.FullReport();
    ASSERT_TRUE(naive.IsUsable()) << naive.FullReport();
    const double err_robust = std::fabs(robust.psd.Sg0_m3 / truth.Sg0_m3 - 1);
    const double err_naive = std::fabs(naive.psd.Sg0_m3 / truth.Sg0_m3 - 1);
    const double at10_naive = naive.psd(10.0) / truth(10.0), at10_robust = robust.psd(10.0) / truth(10.0);
    std::printf("spikes, seed %d: robust Sg0 error %.1f%% (n2 %.3f, S(10 rad/m) x%.3f; %s); plain %.1f%% (n2 %.3f, "
                "S(10 rad/m) x%.0f)\n",
                static_cast<int>(seed), 100 * err_robust, robust.psd.n2, at10_robust, robust.despike.message.c_str(),
                100 * err_naive, naive.psd.n2, at10_naive);
    EXPECT_TRUE(robust.despike.applied);
    EXPECT_NEAR(static_cast<double>(robust.despike.flagged) / spiky.size(), 0.01, 0.002);
    EXPECT_LT(err_robust, 0.10);
    EXPECT_NEAR(robust.psd.n1, 2.0, 0.2);
    EXPECT_NEAR(robust.psd.n2, 1.5, 0.05);
    EXPECT_NEAR(at10_robust, 1.0, 0.2);
    EXPECT_GT(std::fabs(naive.psd.n2 - 1.5), 1.0);
    EXPECT_GT(at10_naive, 10.0);
    worst_naive = std::max(worst_naive, err_naive);
    sum_naive += err_naive;
    sum_robust += err_robust;
  }
  EXPECT_GT(worst_naive, 0.10);
  EXPECT_GT(sum_naive, 3 * sum_robust);
}

TEST(PsdFit, RobustLossResistsSpectralPeaks) {
  // Four strong sinusoids (each 100× the road's power in its bin) in n1's band: narrow peaks in
  // the PSD, the case the loss is for. Least squares steepens n1; Huber and Cauchy hold it.
  RoadProfile p = Road(PaperPsd(), 77, false);
  const double dOmega = kTwoPi / 2000.0;  // default segment: 2000 m
  for (double Om : {0.03, 0.06, 0.1, 0.13}) {
    const double a = std::sqrt(2 * 100 * PaperPsd()(Om) * dOmega);
    for (std::size_t i = 0; i < p.size(); ++i) p.z_m[i] += a * std::cos(Om * p.distance_m(i) + 1.0);
  }
  double err[3];
  int k = 0;
  for (auto loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    PsdFitOptions o;
    o.loss = loss;
    const PsdFitSummary f = FitRoadPsd(p, o);
    ASSERT_TRUE(f.IsUsable());
    err[k++] = std::fabs(f.psd.n1 - 2.0);
    std::printf("spectral peaks, %-6s: n1 = %.3f, n2 = %.3f, Sg0 = %.4g, %d outlying bins\n", ToString(loss).c_str(),
                f.psd.n1, f.psd.n2, f.psd.Sg0_m3, f.num_outliers);
    if (loss != RobustLoss::kNone) EXPECT_GT(f.num_outliers, 4);
  }
  EXPECT_GT(err[0], 0.3);
  EXPECT_LT(err[1], 0.7 * err[0]);
  EXPECT_LT(err[2], 0.4 * err[0]);
  EXPECT_LT(err[2], 0.25);
}

TEST(PsdFit, ResidualSummaryMatchesTheWelchScatter) {
  const PsdFitSummary f = FitRoadPsd(Road(PaperPsd(), 4242, true));
  ASSERT_TRUE(f.IsUsable());
  // A Gaussian road fitted by its own model: the RMS log residual is the χ²_ν scatter √ψ′(ν/2).
  EXPECT_NEAR(f.rms_log_residual / f.predicted_log_sd, 1.0, 0.05);
  EXPECT_NEAR(f.log_bias, Digamma(f.estimate.dof / 2) - std::log(f.estimate.dof / 2), 0.01);
  EXPECT_EQ(f.num_bins, f.num_bins_below + f.num_bins_above);
  EXPECT_GE(f.num_bins_below, 40);
  EXPECT_NEAR(f.Omega_min_rad_per_m, 4 * kTwoPi / f.estimate.segment_length_m, 1e-12);
  EXPECT_NEAR(f.Omega_max_rad_per_m, 3.141592653589793 / (2 * 0.05), 1e-12);
  EXPECT_FALSE(f.BriefReport().empty());
  EXPECT_NE(f.FullReport().find("Welch"), std::string::npos);
}

TEST(PsdFit, TooShortAProfileIsInsufficientData) {
  const PsdFitOptions o;
  const double Lmin = MinimumProfileLength_m(o, 0.05);
  std::printf("minimum profile length (defaults, dx = 0.05 m): %.1f m\n  %s\n", Lmin,
              MinimumProfileLengthReason(o, 0.05).c_str());
  // The rule: ≥ 6 bins of 2π/(L/5) between 4 cycles per segment and Ω0 → L ≳ 45 · 2π/Ω0.
  EXPECT_GT(Lmin, 40 * kTwoPi / o.Omega0_rad_per_m);
  EXPECT_LT(Lmin, 50 * kTwoPi / o.Omega0_rad_per_m);
  // At the minimum the fit runs; 5 % shorter it says why not.
  const PsdFitSummary ok = FitRoadPsd(Road(PaperPsd(), 1, true, Lmin));
  EXPECT_NE(ok.termination, PsdFitTermination::kInsufficientData) << ok.message;
  EXPECT_GE(ok.num_bins_below, o.min_bins_per_slope);
  const PsdFitSummary shorter = FitRoadPsd(Road(PaperPsd(), 1, true, 0.95 * Lmin));
  EXPECT_EQ(shorter.termination, PsdFitTermination::kInsufficientData);
  EXPECT_FALSE(shorter.IsUsable());
  EXPECT_NE(shorter.message.find("n1's band"), std::string::npos) << shorter.message;
  EXPECT_NE(shorter.message.find("at least"), std::string::npos) << shorter.message;
  // Very short: still a status, not a throw.
  const PsdFitSummary tiny = FitRoadPsd(Road(PaperPsd(), 1, true, 1.0));
  EXPECT_EQ(tiny.termination, PsdFitTermination::kInsufficientData);
  // An explicit band that starts above Ω0 never holds n1 bins.
  PsdFitOptions high;
  high.Omega_min_rad_per_m = 0.2;
  EXPECT_EQ(MinimumProfileLength_m(high, 0.05), std::numeric_limits<double>::infinity());
  // An explicit 1000 m segment: the profile must hold 3 half-overlapping segments.
  PsdFitOptions seg;
  seg.welch.segment_length_m = 1000.0;
  EXPECT_NEAR(MinimumProfileLength_m(seg, 0.05), 2000.0, 2.0);
}

TEST(PsdFit, OptionsAndStrings) {
  PsdFitOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.Omega0_rad_per_m = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("Omega0_rad_per_m"), std::string::npos);
  o = {};
  o.min_cycles_per_segment = 1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("min_cycles_per_segment"), std::string::npos);
  o = {};
  o.welch.overlap = 2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("welch.overlap"), std::string::npos);
  EXPECT_THROW(FitRoadPsd(Road(PaperPsd(), 1, false, 2000.0), o), std::invalid_argument);
  o = {};
  o.Omega_min_rad_per_m = 1.0;
  o.Omega_max_rad_per_m = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(FitRoadPsd(RoadProfile{}), std::invalid_argument);

  for (auto l : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) EXPECT_EQ(RobustLossFromString(ToString(l)), l);
  for (auto c : {LogBiasCorrection::kNone, LogBiasCorrection::kFromDof, LogBiasCorrection::kFromResiduals})
    EXPECT_EQ(LogBiasCorrectionFromString(ToString(c)), c);
  for (auto t : {PsdFitTermination::kNotRun, PsdFitTermination::kConverged, PsdFitTermination::kNoConvergence,
                 PsdFitTermination::kInsufficientData, PsdFitTermination::kFailed})
    EXPECT_EQ(PsdFitTerminationFromString(ToString(t)), t);
  EXPECT_THROW(RobustLossFromString("tukey"), std::invalid_argument);
  EXPECT_EQ(PsdFitTerminationFromCeres(ceres::CONVERGENCE), PsdFitTermination::kConverged);
  EXPECT_EQ(PsdFitTerminationFromCeres(ceres::NO_CONVERGENCE), PsdFitTermination::kNoConvergence);
  EXPECT_EQ(PsdFitTerminationFromCeres(ceres::FAILURE), PsdFitTermination::kFailed);
  EXPECT_EQ(PsdFitTerminationFromCeres(ceres::USER_FAILURE), PsdFitTermination::kFailed);
  EXPECT_EQ(PsdFitSummary{}.termination, PsdFitTermination::kNotRun);
}

TEST(PsdFit, LogBiasCorrectionsAgreeOnAGaussianRoad) {
  const RoadProfile p = Road(PaperPsd(), 99, true);
  PsdFitOptions o;
  o.log_bias = LogBiasCorrection::kNone;
  const PsdFitSummary none = FitRoadPsd(p, o);
  o.log_bias = LogBiasCorrection::kFromDof;
  const PsdFitSummary dof = FitRoadPsd(p, o);
  o.log_bias = LogBiasCorrection::kFromResiduals;
  const PsdFitSummary res = FitRoadPsd(p, o);
  // The correction moves only S_g(Ω0), by exp(−b).
  EXPECT_DOUBLE_EQ(none.psd.n1, dof.psd.n1);
  EXPECT_DOUBLE_EQ(none.psd.n2, res.psd.n2);
  EXPECT_NEAR(dof.psd.Sg0_m3 / none.psd.Sg0_m3, std::exp(-dof.log_bias), 1e-12);
  EXPECT_LT(dof.log_bias, -0.03);
  EXPECT_NEAR(res.log_bias, dof.log_bias, 0.01);
}

TEST(PsdFit, DigammaAndTrigamma) {
  const double euler = 0.5772156649015329;
  EXPECT_NEAR(Digamma(1.0), -euler, 1e-12);
  EXPECT_NEAR(Digamma(0.5), -euler - 2 * std::log(2.0), 1e-12);
  EXPECT_NEAR(Digamma(10.0), 2.251752589066721, 1e-12);
  EXPECT_NEAR(Trigamma(1.0), 3.141592653589793 * 3.141592653589793 / 6, 1e-12);
  EXPECT_NEAR(Trigamma(0.5), 3.141592653589793 * 3.141592653589793 / 2, 1e-11);
  EXPECT_NEAR(Trigamma(10.0), 0.10516633568168575, 1e-12);
  EXPECT_THROW(Digamma(0.0), std::invalid_argument);
}

TEST(PsdFit, FitOfAGivenEstimate) {
  // FitTwoSlopePsd on the model itself (noise-free bins): exact recovery.
  WelchPsd e;
  e.segment_samples = 40000;
  e.segment_length_m = 2000.0;
  e.dOmega_rad_per_m = kTwoPi / 2000.0;
  e.num_segments = 9;
  e.dof = 17.0;
  const TwoSlopePsd truth{1e-4, 2.5, 1.8, 1.0 / kTwoPi};
  for (int k = 0; k <= 20000; ++k) {
    e.Omega_rad_per_m.push_back(k * e.dOmega_rad_per_m);
    e.S_m3.push_back(truth(k * e.dOmega_rad_per_m));
  }
  PsdFitOptions o;
  o.log_bias = LogBiasCorrection::kNone;
  const PsdFitSummary f = FitTwoSlopePsd(e, o);
  ASSERT_EQ(f.termination, PsdFitTermination::kConverged) << f.FullReport();
  EXPECT_NEAR(f.psd.Sg0_m3 / truth.Sg0_m3, 1.0, 1e-9);
  EXPECT_NEAR(f.psd.n1, 2.5, 1e-9);
  EXPECT_NEAR(f.psd.n2, 1.8, 1e-9);
  EXPECT_LT(f.rms_log_residual, 1e-9);
  EXPECT_EQ(f.num_outliers, 0);
}

}  // namespace
}  // namespace tausynth::roads
