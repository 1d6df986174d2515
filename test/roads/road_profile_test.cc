// Synthesis of profiles from Eq. (31) and removal of spikes.
#include "tausynth/roads/road_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "tausynth/roads/welch_psd.h"

namespace tausynth::roads {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TwoSlopePsd PaperPsd() { return TwoSlopePsd{256e-6, 2.0, 1.5, 1.0 / kTwoPi}; }

TEST(GenerateRoadProfile, GridAndReproducibility) {
  ProfileGenerationOptions g;
  g.length_m = 100.0;
  g.dx_m = 0.05;
  g.seed = 42;
  const RoadProfile a = GenerateRoadProfile(PaperPsd(), g);
  EXPECT_EQ(a.size(), 2001u);
  EXPECT_DOUBLE_EQ(a.dx_m, 0.05);
  EXPECT_DOUBLE_EQ(a.x0_m, 0.0);
  EXPECT_NEAR(a.length_m(), 100.0, 1e-9);
  std::string why;
  EXPECT_TRUE(a.IsValid(&why)) << why;
  const RoadProfile b = GenerateRoadProfile(PaperPsd(), g);
  EXPECT_EQ(a.z_m, b.z_m) << "same seed, same road";
  g.seed = 43;
  const RoadProfile c = GenerateRoadProfile(PaperPsd(), g);
  double diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) diff = std::max(diff, std::fabs(a.z_m[i] - c.z_m[i]));
  EXPECT_GT(diff, 1e-3) << "another seed, another road";
}

TEST(GenerateRoadProfile, VarianceIsTheSumOfTheModelOverTheHarmonics) {
  ProfileGenerationOptions g;
  g.length_m = 500.0;
  g.dx_m = 0.1;
  g.seed = 3;
  const TwoSlopePsd psd = PaperPsd();
  const RoadProfile p = GenerateRoadProfile(psd, g);
  const std::size_t n = p.size();
  const double dOmega = kTwoPi / (static_cast<double>(n) * g.dx_m);
  double expected = 0.0;
  for (std::size_t k = 1; 2 * k < n; ++k) expected += psd(k * dOmega) * dOmega;
  // Deterministic amplitudes: the discrete variance is exactly Σ s_k²/2 (orthogonal harmonics).
  EXPECT_NEAR(p.Variance_m2() / expected, 1.0, 1e-10);
}

TEST(GenerateRoadProfile, WholeProfilePeriodogramIsTheModel) {
  // One rectangular, undetrended Welch segment over the whole (periodic) profile sees every
  // harmonic in its own bin: the estimate must be the model at every bin but Nyquist.
  ProfileGenerationOptions g;
  g.length_m = 99.9;  // 1000 samples at 0.1 m
  g.dx_m = 0.1;
  g.seed = 9;
  const TwoSlopePsd psd = PaperPsd();
  const RoadProfile p = GenerateRoadProfile(psd, g);
  ASSERT_EQ(p.size(), 1000u);
  WelchOptions w;
  w.segment_length_m = p.size() * p.dx_m;
  w.window = WelchWindow::kRectangular;
  w.detrend = Detrend::kNone;
  const WelchPsd e = EstimateWelchPsd(p, w);
  ASSERT_EQ(e.num_segments, 1);
  for (std::size_t k = 1; k + 1 < e.S_m3.size(); ++k)
    EXPECT_NEAR(e.S_m3[k] / psd(e.Omega_rad_per_m[k]), 1.0, 1e-9) << "bin " << k;
  EXPECT_LT(e.S_m3[0], 1e-20);
}

TEST(GenerateRoadProfile, BandLimitsLeaveHarmonicsOut) {
  ProfileGenerationOptions g;
  g.length_m = 99.9;
  g.dx_m = 0.1;
  g.Omega_min_rad_per_m = 0.5;
  g.Omega_max_rad_per_m = 5.0;
  const TwoSlopePsd psd = PaperPsd();
  const RoadProfile p = GenerateRoadProfile(psd, g);
  WelchOptions w;
  w.segment_length_m = p.size() * p.dx_m;
  w.window = WelchWindow::kRectangular;
  w.detrend = Detrend::kNone;
  const WelchPsd e = EstimateWelchPsd(p, w);
  int inside = 0;
  for (std::size_t k = 1; k + 1 < e.S_m3.size(); ++k) {
    const double Om = e.Omega_rad_per_m[k];
    if (Om < 0.5 || Om > 5.0) {
      EXPECT_LT(e.S_m3[k], 1e-12 * psd(Om)) << Om;
    } else {
      EXPECT_NEAR(e.S_m3[k] / psd(Om), 1.0, 1e-9) << Om;
      ++inside;
    }
  }
  EXPECT_GT(inside, 50);
}

TEST(GenerateRoadProfile, GaussianAmplitudesHaveTheModelVariance) {
  // A flat PSD spreads the variance over 10⁵ harmonics: the sample variance of a Gaussian road
  // is then within a fraction of a percent of the model's.
  ProfileGenerationOptions g;
  g.length_m = 10000.0;
  g.dx_m = 0.05;
  g.random_amplitudes = true;
  const TwoSlopePsd flat{1e-6, 0.0, 0.0, 1.0};
  double sum = 0.0;
  const int runs = 3;
  for (int s = 0; s < runs; ++s) {
    g.seed = 100 + s;
    sum += GenerateRoadProfile(flat, g).Variance_m2();
  }
  const std::size_t n = 200001;
  const double dOmega = kTwoPi / (n * g.dx_m);
  const double expected = 1e-6 * dOmega * static_cast<double>((n - 1) / 2);
  EXPECT_NEAR(sum / runs / expected, 1.0, 0.01);
}

TEST(GenerateRoadProfile, InvalidArgumentsThrowNamingTheField) {
  ProfileGenerationOptions g;
  g.dx_m = 0.0;
  try {
    GenerateRoadProfile(PaperPsd(), g);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dx_m"), std::string::npos) << e.what();
  }
  g = {};
  g.length_m = -1;
  EXPECT_THROW(GenerateRoadProfile(PaperPsd(), g), std::invalid_argument);
  g = {};
  TwoSlopePsd bad = PaperPsd();
  bad.Sg0_m3 = 0.0;
  EXPECT_THROW(GenerateRoadProfile(bad, g), std::invalid_argument);
}

// Adds ±amp spikes to every 'every'-th sample (starting at 'first') and returns their count.
int AddSpikes(RoadProfile* p, double amp, std::size_t first, std::size_t every) {
  int n = 0;
  for (std::size_t i = first; i < p->size(); i += every, ++n) p->z_m[i] += (n % 2 ? amp : -amp);
  return n;
}

TEST(RemoveSpikes, FindsAndRepairsIsolatedSpikes) {
  ProfileGenerationOptions g;
  g.length_m = 1000.0;
  g.seed = 5;
  const RoadProfile clean = GenerateRoadProfile(PaperPsd(), g);
  const double sd = std::sqrt(clean.Variance_m2());
  RoadProfile spiky = clean;
  const int added = AddSpikes(&spiky, 10 * sd, 17, 101);
  // A pair of adjacent spikes (a run shorter than half_window + 1).
  spiky.z_m[5000] += 10 * sd;
  spiky.z_m[5001] += 10 * sd;
  const DespikeSummary s = RemoveSpikes(&spiky);
  EXPECT_TRUE(s.applied) << s.message;
  EXPECT_EQ(s.flagged, static_cast<std::size_t>(added + 2)) << s.message;
  // Repaired samples are back near the road: within a few times the short-wave roughness
  // (the robust scale), far below the 10 sd spikes; untouched samples are unchanged.
  double worst = 0.0;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const double d = std::fabs(spiky.z_m[i] - clean.z_m[i]);
    worst = std::max(worst, d);
    if (d > 0) ++changed;
  }
  std::printf("despike: worst repair error %.4f m = %.3f sd = %.2f robust scales\n", worst, worst / sd,
              worst / s.robust_scale_m);
  EXPECT_LE(changed, s.flagged);
  EXPECT_LT(worst, 0.02 * 10 * sd);
  EXPECT_LT(worst, 8 * s.robust_scale_m);
}

TEST(RemoveSpikes, LeavesACleanRoadAlone) {
  ProfileGenerationOptions g;
  g.length_m = 2000.0;
  g.random_amplitudes = true;
  g.seed = 6;
  RoadProfile p = GenerateRoadProfile(PaperPsd(), g);
  const RoadProfile before = p;
  const DespikeSummary s = RemoveSpikes(&p);
  EXPECT_EQ(s.flagged, 0u) << s.message;
  EXPECT_FALSE(s.applied);
  EXPECT_EQ(p.z_m, before.z_m);
  EXPECT_GT(s.robust_scale_m, 0.0);
}

TEST(RemoveSpikes, TooManyOutliersAreNotSpikes) {
  ProfileGenerationOptions g;
  g.length_m = 100.0;
  RoadProfile p = GenerateRoadProfile(PaperPsd(), g);
  AddSpikes(&p, 1.0, 0, 10);  // 10 %: above max_fraction = 5 %
  const RoadProfile before = p;
  const DespikeSummary s = RemoveSpikes(&p);
  EXPECT_FALSE(s.applied);
  EXPECT_GT(s.flagged, 0u);
  EXPECT_EQ(p.z_m, before.z_m);
  DespikeOptions bad;
  bad.half_window = 0;
  EXPECT_THROW(RemoveSpikes(&p, bad), std::invalid_argument);
  EXPECT_THROW(RemoveSpikes(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::roads
