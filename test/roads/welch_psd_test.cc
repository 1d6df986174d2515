// Welch PSD: Parseval, the white-noise level, detrending and the option contract.
#include "tausynth/roads/welch_psd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tausynth/roads/pi.h"

namespace tausynth::roads {
namespace {

// A reproducible white-ish sequence (a small LCG, mapped to [-1, 1)).
RoadProfile Noise(std::size_t n, double dx, std::uint64_t seed) {
  RoadProfile p;
  p.dx_m = dx;
  p.z_m.resize(n);
  std::uint64_t s = seed;
  for (auto& z : p.z_m) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    z = static_cast<double>(s >> 11) * 0x1.0p-52 - 1.0;
  }
  return p;
}

TEST(WelchPsd, ParsevalIsExactForOneRectangularSegment) {
  const RoadProfile p = Noise(4096, 0.05, 1);
  WelchOptions w;
  w.segment_length_m = 4096 * 0.05;
  w.window = WelchWindow::kRectangular;
  w.detrend = Detrend::kMean;
  const WelchPsd e = EstimateWelchPsd(p, w);
  ASSERT_EQ(e.num_segments, 1);
  EXPECT_NEAR(e.Integral_m2() / p.Variance_m2(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.dOmega_rad_per_m, kTwoPi / (4096 * 0.05));
  EXPECT_EQ(e.S_m3.size(), 2049u);
  EXPECT_NEAR(e.Omega_rad_per_m.back(), kPi / 0.05, 1e-9);
  EXPECT_NEAR(e.bin_correlation_sum, 1.0, 1e-12);
}

TEST(WelchPsd, ParsevalIsExactForTheWindowedSegments) {
  // With any window and overlap, ∫Ŝ dΩ is the mean window-weighted variance of the detrended
  // segments, Σ (w_j y_j)² / Σ w_j², to rounding.
  const RoadProfile p = Noise(100000, 0.05, 5);
  WelchOptions w;
  w.segment_length_m = 50.0;  // 1000 samples
  w.detrend = Detrend::kMean;
  const WelchPsd e = EstimateWelchPsd(p, w);
  const int m = e.segment_samples, step = m / 2;
  ASSERT_EQ(m, 1000);
  const std::size_t offset = (p.size() - (static_cast<std::size_t>(e.num_segments - 1) * step + m)) / 2;
  double ref = 0.0, u2 = 0.0;
  for (int j = 0; j < m; ++j) u2 += std::pow(std::sin(kPi * j / m), 4);
  for (int k = 0; k < e.num_segments; ++k) {
    const double* z = p.z_m.data() + offset + static_cast<std::size_t>(k) * step;
    double mean = 0.0, s2 = 0.0;
    for (int j = 0; j < m; ++j) mean += z[j];
    mean /= m;
    for (int j = 0; j < m; ++j) s2 += std::pow(std::pow(std::sin(kPi * j / m), 2) * (z[j] - mean), 2);
    ref += s2 / u2;
  }
  ref /= e.num_segments;
  EXPECT_NEAR(e.Integral_m2() / ref, 1.0, 1e-12);
}

TEST(WelchPsd, ParsevalHoldsWithinOnePercentForARoad) {
  // The paper's road (S_g(Ω0) = 256e−6 m³, n1 = 2, n2 = 1.5), 10 km at 0.05 m, generated without
  // the wavelengths longer than a tenth of a segment (their variance cannot be seen by a
  // segment), default Hann / 50 % / linear detrending: ∫Ŝ dΩ equals the profile's variance, and
  // the model's ∫S_g dΩ over the generated band, within 1 %.
  // Both generators: Gaussian amplitudes (the profile's variance scatters about the model's by a
  // few %, so compare with the profile's) and deterministic ones (variance = the model's).
  const double seg = 100.0;
  for (bool gaussian : {true, false}) {
    ProfileGenerationOptions g;
    g.length_m = 10000.0;
    g.dx_m = 0.05;
    g.seed = 11;
    g.random_amplitudes = gaussian;
    g.Omega_min_rad_per_m = 10 * kTwoPi / seg;
    const TwoSlopePsd psd{256e-6, 2.0, 1.5, 1.0 / kTwoPi};
    const RoadProfile p = GenerateRoadProfile(psd, g);
    WelchOptions w;
    w.segment_length_m = seg;
    const WelchPsd e = EstimateWelchPsd(p, w);
    EXPECT_GT(e.num_segments, 150);
    EXPECT_NEAR(e.Integral_m2() / p.Variance_m2(), 1.0, 0.01) << "gaussian " << gaussian;
    if (gaussian) continue;
    const std::size_t n = p.size();
    const double dOmega = kTwoPi / (static_cast<double>(n) * g.dx_m);
    double model = 0.0;
    for (std::size_t k = 1; 2 * k < n; ++k)
      if (k * dOmega >= g.Omega_min_rad_per_m) model += psd(k * dOmega) * dOmega;
    EXPECT_NEAR(e.Integral_m2() / model, 1.0, 0.01);
  }
}

TEST(WelchPsd, WhiteNoiseLevelIsVarianceTimesDxOverPi) {
  // One-sided in rad/m: ∫_0^{π/dx} S dΩ = σ², so a white sequence has S = σ² dx / π.
  const double dx = 0.05;
  const RoadProfile p = Noise(200000, dx, 7);
  const WelchPsd e = EstimateWelchPsd(p, WelchOptions{});
  const double level = p.Variance_m2() * dx / kPi;
  double mean = 0.0;
  int n = 0;
  for (std::size_t k = 10; k + 10 < e.S_m3.size(); ++k, ++n) mean += e.S_m3[k];
  mean /= n;
  EXPECT_NEAR(mean / level, 1.0, 0.01);
  // Default: a fifth of the profile, FFT-friendly, 9 segments at 50 % overlap.
  EXPECT_EQ(e.segment_samples, FftFriendlySizeAtMost(40000));
  EXPECT_EQ(e.num_segments, 9);
  EXPECT_NEAR(e.bin_correlation_sum, 35.0 / 18.0, 1e-9);  // Hann: M Σw⁴ / (Σw²)²
  // ν for 9 Hann segments at 50 %: 2K / (1 + 2 (1 − 1/K) ρ₁) with ρ₁ = (1/6)², i.e. 17.15.
  EXPECT_GT(e.dof, 16.0);
  EXPECT_LT(e.dof, 18.0);
}

TEST(WelchPsd, LinearDetrendRemovesARamp) {
  RoadProfile p = Noise(20000, 0.1, 3);
  RoadProfile ramp = p;
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp.z_m[i] += 0.5 + 0.01 * i;
  WelchOptions w;
  w.segment_length_m = 200.0;
  w.detrend = Detrend::kLinear;
  const WelchPsd a = EstimateWelchPsd(p, w), b = EstimateWelchPsd(ramp, w);
  for (std::size_t k = 0; k < a.S_m3.size(); ++k) EXPECT_NEAR(b.S_m3[k], a.S_m3[k], 1e-9 * (a.S_m3[k] + 1e-12));
  w.detrend = Detrend::kMean;
  const WelchPsd c = EstimateWelchPsd(ramp, w);
  EXPECT_GT(c.S_m3[1], 100 * a.S_m3[1]) << "a ramp left in leaks into the low bins";
}

TEST(WelchPsd, StringsAndOptions) {
  for (auto d : {Detrend::kNone, Detrend::kMean, Detrend::kLinear}) EXPECT_EQ(DetrendFromString(ToString(d)), d);
  for (auto w : {WelchWindow::kHann, WelchWindow::kRectangular}) EXPECT_EQ(WelchWindowFromString(ToString(w)), w);
  EXPECT_THROW(DetrendFromString("quadratic"), std::invalid_argument);
  EXPECT_THROW(WelchWindowFromString("hamming"), std::invalid_argument);
  WelchOptions w;
  std::string why;
  EXPECT_TRUE(w.IsValid(&why));
  w.overlap = 0.99;
  EXPECT_FALSE(w.IsValid(&why));
  EXPECT_NE(why.find("overlap"), std::string::npos);
  const RoadProfile p = Noise(1000, 0.1, 1);
  EXPECT_THROW(EstimateWelchPsd(p, w), std::invalid_argument);
  w = {};
  w.segment_length_m = 1000.0;  // longer than the 100 m profile
  try {
    EstimateWelchPsd(p, w);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("segment_length_m"), std::string::npos);
  }
  EXPECT_EQ(FftFriendlySizeAtMost(40000), 40000);
  EXPECT_EQ(FftFriendlySizeAtMost(40009), 40000);  // 40001 … 40009 have a prime factor > 7
  EXPECT_EQ(FftFriendlySizeAtMost(11), 10);
}

}  // namespace
}  // namespace tausynth::roads
