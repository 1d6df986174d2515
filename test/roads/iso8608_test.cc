// ISO 8608 classes, the G_d ↔ S_g conversion and the paper's separate convention (../shared/paper/NOTES.md item 4).
#include "tausynth/roads/iso8608.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tausynth::roads {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TEST(Iso8608, ReferenceValuesAreTheStandardOnes) {
  const double expected[] = {16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6};
  for (int i = 0; i < kNumIso8608Classes; ++i)
    EXPECT_NEAR(Iso8608Gd0_m3(Iso8608ClassFromIndex(i)), expected[i], 1e-15) << i;
  EXPECT_DOUBLE_EQ(kIso8608N0_cycles_per_m, 0.1);
  EXPECT_DOUBLE_EQ(kIso8608Waviness, 2.0);
}

TEST(Iso8608, BoundsAreGeometricMeansOfNeighbours) {
  for (int i = 0; i < kNumIso8608Classes; ++i) {
    const auto c = Iso8608ClassFromIndex(i);
    const auto [lo, hi] = Iso8608Bounds_m3(c);
    // The reference value is the geometric mean of its range.
    EXPECT_NEAR(std::sqrt(lo * hi), Iso8608Gd0_m3(c), 1e-18);
    if (i + 1 < kNumIso8608Classes) {
      const auto next = Iso8608ClassFromIndex(i + 1);
      EXPECT_NEAR(hi, std::sqrt(Iso8608Gd0_m3(c) * Iso8608Gd0_m3(next)), 1e-18);
      EXPECT_DOUBLE_EQ(hi, Iso8608Bounds_m3(next).first);
    }
  }
  EXPECT_NEAR(Iso8608Bounds_m3(Iso8608Class::kA).second, 32e-6, 1e-18);
}

TEST(Iso8608, ClassifyReferenceValuesAndBounds) {
  for (int i = 0; i < kNumIso8608Classes; ++i) {
    const auto c = Iso8608ClassFromIndex(i);
    EXPECT_EQ(ClassifyIso8608(Iso8608Gd0_m3(c)), c);
    const auto [lo, hi] = Iso8608Bounds_m3(c);
    EXPECT_EQ(ClassifyIso8608(lo), c) << "ranges are closed below";
    EXPECT_EQ(ClassifyIso8608(lo * (1 + 1e-12)), c);
    EXPECT_EQ(ClassifyIso8608(hi * (1 - 1e-12)), c);
    if (i + 1 < kNumIso8608Classes) EXPECT_EQ(ClassifyIso8608(hi), Iso8608ClassFromIndex(i + 1));
  }
  // Outside the table: clamp to A and H.
  EXPECT_EQ(ClassifyIso8608(1e-9), Iso8608Class::kA);
  EXPECT_EQ(ClassifyIso8608(10.0), Iso8608Class::kH);
  EXPECT_THROW(ClassifyIso8608(0.0), std::invalid_argument);
  EXPECT_THROW(ClassifyIso8608(std::nan("")), std::invalid_argument);
  EXPECT_THROW(ClassifyIso8608(-1e-6), std::invalid_argument);
}

TEST(Iso8608, StringRoundTrips) {
  for (int i = 0; i < kNumIso8608Classes; ++i) {
    const auto c = Iso8608ClassFromIndex(i);
    const std::string s = ToString(c);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0], 'A' + i);
    EXPECT_EQ(Iso8608ClassFromString(s), c);
    EXPECT_EQ(Iso8608ClassFromString(std::string(1, static_cast<char>('a' + i))), c);
    EXPECT_EQ(Iso8608ClassFromString("k" + s), c);
    EXPECT_EQ(Iso8608ClassIndex(c), i);
  }
  EXPECT_THROW(Iso8608ClassFromString("I"), std::invalid_argument);
  EXPECT_THROW(Iso8608ClassFromString(""), std::invalid_argument);
  EXPECT_THROW(Iso8608ClassFromString("AB"), std::invalid_argument);
  EXPECT_THROW(Iso8608ClassFromIndex(8), std::invalid_argument);
  EXPECT_THROW(Iso8608ClassFromIndex(-1), std::invalid_argument);
}

TEST(Iso8608, GdAndSgDescribeTheSameVariance) {
  // ∫ G_d dn over [n_a, n_b] must equal ∫ S_g dΩ over [2π n_a, 2π n_b] (trapezoid in log space).
  const auto c = Iso8608Class::kC;
  const TwoSlopePsd sg = Iso8608Psd(c);
  const double na = 0.011, nb = 2.83;
  const int n = 20000;
  double var_d = 0.0, var_g = 0.0;
  for (int i = 0; i < n; ++i) {
    const double n0 = na * std::pow(nb / na, static_cast<double>(i) / n);
    const double n1 = na * std::pow(nb / na, static_cast<double>(i + 1) / n);
    var_d += 0.5 * (Iso8608Gd_m3(c, n0) + Iso8608Gd_m3(c, n1)) * (n1 - n0);
    const double O0 = OmegaFromN(n0), O1 = OmegaFromN(n1);
    var_g += 0.5 * (sg(O0) + sg(O1)) * (O1 - O0);
  }
  EXPECT_NEAR(var_g / var_d, 1.0, 1e-9);
  // Point conversion.
  EXPECT_NEAR(SgFromGd(GdFromSg(3.7e-5)), 3.7e-5, 1e-20);
  EXPECT_NEAR(NFromOmega(OmegaFromN(0.37)), 0.37, 1e-15);
  EXPECT_NEAR(OmegaFromN(0.1), kTwoPi * 0.1, 1e-15);
  EXPECT_NEAR(sg(OmegaFromN(0.1)), Iso8608Gd0_m3(c) / kTwoPi, 1e-18);
}

TEST(Iso8608, ClassAsTwoSlopePsdRoundTripsAtAnyOmega0) {
  for (double Omega0 : {kPaperOmega0_rad_per_m, 0.628, 1.0, 0.05}) {
    for (int i = 0; i < kNumIso8608Classes; ++i) {
      const auto c = Iso8608ClassFromIndex(i);
      const TwoSlopePsd p = Iso8608Psd(c, Omega0);
      EXPECT_DOUBLE_EQ(p.n1, 2.0);
      EXPECT_DOUBLE_EQ(p.n2, 2.0);
      EXPECT_DOUBLE_EQ(p.Omega0_rad_per_m, Omega0);
      EXPECT_NEAR(Iso8608Gd0_m3(p) / Iso8608Gd0_m3(c), 1.0, 1e-12);
      EXPECT_EQ(ClassifyIso8608(p), c);
      // Same PSD at every frequency.
      for (double n : {0.01, 0.1, 1.0, 5.0})
        EXPECT_NEAR(GdFromSg(p(OmegaFromN(n))) / Iso8608Gd_m3(c, n), 1.0, 1e-12);
    }
  }
  EXPECT_THROW(Iso8608Psd(Iso8608Class::kA, 0.0), std::invalid_argument);
}

TEST(Iso8608, PaperConventionIsKeptSeparately) {
  // The paper's "grades" B–E are S_g(Ω0) = 16…1024e−6 m³ at Ω0 = 1/(2π), n1 = 2, n2 = 1.5.
  const char grades[] = {'B', 'C', 'D', 'E'};
  const double sg0[] = {16e-6, 64e-6, 256e-6, 1024e-6};
  for (int i = 0; i < 4; ++i) {
    const TwoSlopePsd p = PaperRoadPsd(grades[i]);
    EXPECT_NEAR(p.Sg0_m3, sg0[i], 1e-18);
    EXPECT_DOUBLE_EQ(p.n1, 2.0);
    EXPECT_DOUBLE_EQ(p.n2, 1.5);
    EXPECT_DOUBLE_EQ(p.Omega0_rad_per_m, 1.0 / kTwoPi);
    // The same number is ISO's G_d(n0) of class A–D, but applied to S_g at Ω0 it is another road.
    EXPECT_NEAR(sg0[i], Iso8608Gd0_m3(Iso8608ClassFromIndex(i)), 1e-18);
  }
  // Paper grade D: G_d(n0) = 2π · 256e−6 · (2π·0.1 / (1/2π))^−1.5 ≈ 2.05e−4 m³ → ISO class C.
  const double gd = Iso8608Gd0_m3(PaperRoadPsd('D'));
  EXPECT_NEAR(gd, kTwoPi * 256e-6 * std::pow(kTwoPi * 0.1 * kTwoPi, -1.5), 1e-15);
  EXPECT_NEAR(gd, 2.05e-4, 0.01e-4);
  EXPECT_EQ(ClassifyIso8608(PaperRoadPsd('D')), Iso8608Class::kC);
  EXPECT_EQ(ClassifyIso8608(PaperRoadPsd('d')), Iso8608Class::kC);
  EXPECT_THROW(PaperRoadPsd('A'), std::invalid_argument);
  EXPECT_THROW(PaperRoadPsd('F'), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::roads
