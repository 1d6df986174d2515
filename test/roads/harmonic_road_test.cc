// Tests of the random road of Eq. (32): amplitudes, seeding, the three samplers against each
// other, periodicity, w = ż_r, the variance, CSV output.

#include "tausynth/roads/harmonic_road.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"

namespace tausynth::roads {
namespace {

TEST(HarmonicRoad, AmplitudesFollowEq32) {
  HarmonicRoadParams p;  // the paper's: v0 20 m/s, l 100 m, N_f 200, S_g(Ω0) 256e-6 m³
  const Eigen::VectorXd s = HarmonicAmplitudes(p);
  const Eigen::VectorXd w = HarmonicFrequencies(p);
  ASSERT_EQ(s.size(), 200);
  const double dOmega = 2 * M_PI / 100.0;
  EXPECT_NEAR(p.base_omega_rad_s(), 2 * M_PI / 5.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.period_s(), 5.0);
  for (int n : {1, 2, 10, 200}) {
    EXPECT_NEAR(s(n - 1), std::sqrt(2 * p.psd(n * dOmega) * dOmega), 1e-15);
    EXPECT_NEAR(w(n - 1), n * 2 * M_PI / 5.0, 1e-12);
  }
  // Ω_1 = 0.0628 rad/m < Ω0 = 0.159: slope n1 = 2; Ω_2 = 0.1257 < Ω0, Ω_3 = 0.1885 > Ω0: slope n2.
  EXPECT_NEAR(s(0) / s(1), std::pow(2.0, 1.0), 1e-12);            // sqrt(2^n1)
  EXPECT_NEAR(s(99) / s(199), std::pow(2.0, 0.75), 1e-12);        // sqrt(2^n2)
  // RMS scales with sqrt(S_g(Ω0)).
  HarmonicRoadParams p4 = p;
  p4.psd.Sg0_m3 *= 4;
  EXPECT_LT((HarmonicAmplitudes(p4) - 2 * s).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(HarmonicRoad, SeededPhases) {
  const Eigen::VectorXd a = DrawPhases(200, 42), b = DrawPhases(200, 42), c = DrawPhases(200, 43);
  EXPECT_EQ(a, b);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GE(a.minCoeff(), 0.0);
  EXPECT_LT(a.maxCoeff(), 2 * M_PI);
  // Uniform on [0, 2π): mean π, variance π²/3 (loose: 20000 draws).
  const Eigen::VectorXd big = DrawPhases(20000, 7);
  EXPECT_NEAR(big.mean(), M_PI, 0.05);
  EXPECT_NEAR((big.array() - big.mean()).square().mean(), M_PI * M_PI / 3, 0.1);
  const HarmonicRoad r(HarmonicRoadParams{}, 42);
  EXPECT_EQ(r.phases_rad(), a);
}

TEST(HarmonicRoad, SamplersAgree) {
  const HarmonicRoad r(HarmonicRoadParams{}, 5);
  const double h = 5e-4;  // 10000 per period: FFT path
  long M = 0;
  ASSERT_TRUE(r.PeriodInSteps(h, &M));
  EXPECT_EQ(M, 10000);
  for (RoadQuantity q : {RoadQuantity::kElevation, RoadQuantity::kVelocity}) {
    const double t0 = 3.21;
    const Eigen::VectorXd direct = r.Sample(q, t0, h, 12000, SamplerMethod::kDirect);
    const Eigen::VectorXd fft = r.Sample(q, t0, h, 12000, SamplerMethod::kFft);
    const Eigen::VectorXd phasor = r.Sample(q, t0, h, 12000, SamplerMethod::kPhasor);
    const double scale = direct.cwiseAbs().maxCoeff();
    EXPECT_LT((fft - direct).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((phasor - direct).cwiseAbs().maxCoeff(), 1e-12 * scale);
    // The direct sum at single points.
    for (long k : {0L, 1L, 777L, 11999L}) {
      const double t = t0 + k * h;
      const double v = q == RoadQuantity::kElevation ? r.zr_m(t) : r.w_m_per_s(t);
      EXPECT_NEAR(direct(k), v, 1e-11 * scale);
    }
  }
  // A spacing that does not divide the period: auto falls back to the phasor sampler.
  const double h2 = 7.3e-4;
  EXPECT_FALSE(r.PeriodInSteps(h2, nullptr));
  const Eigen::VectorXd a = r.Sample(RoadQuantity::kVelocity, 0.0, h2, 3000);
  const Eigen::VectorXd d = r.Sample(RoadQuantity::kVelocity, 0.0, h2, 3000, SamplerMethod::kDirect);
  EXPECT_LT((a - d).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff());
  EXPECT_THROW(r.Sample(RoadQuantity::kVelocity, 0.0, h2, 10, SamplerMethod::kFft), std::invalid_argument);
}

TEST(HarmonicRoad, CoarseFftGridFoldsLikeSampling) {
  // M = 250 <= 2 N_f: harmonics above M/2 alias; the FFT must give exactly the sampled values.
  const HarmonicRoad r(HarmonicRoadParams{}, 9);
  const Eigen::VectorXd fft = r.SamplePeriod(RoadQuantity::kVelocity, 250);
  const Eigen::VectorXd direct = r.Sample(RoadQuantity::kVelocity, 0.0, 5.0 / 250, 250, SamplerMethod::kDirect);
  EXPECT_LT((fft - direct).cwiseAbs().maxCoeff(), 1e-11 * direct.cwiseAbs().maxCoeff());
  const Eigen::VectorXd fft_odd = r.SamplePeriod(RoadQuantity::kElevation, 201);
  const Eigen::VectorXd direct_odd = r.Sample(RoadQuantity::kElevation, 0.0, 5.0 / 201, 201, SamplerMethod::kDirect);
  EXPECT_LT((fft_odd - direct_odd).cwiseAbs().maxCoeff(), 1e-11 * direct_odd.cwiseAbs().maxCoeff());
}

TEST(HarmonicRoad, PeriodicVelocityIsDerivativeAndVarianceIsExact) {
  const HarmonicRoad r(HarmonicRoadParams{}, 3);
  EXPECT_NEAR(r.zr_m(1.234), r.zr_m(1.234 + 5.0), 1e-12);
  EXPECT_NEAR(r.w_m_per_s(0.3), r.w_m_per_s(10.3), 1e-11);
  // w = ż_r (central difference, O(h²)).
  for (double t : {0.0, 0.77, 2.5}) {
    const double h = 1e-6;
    EXPECT_NEAR((r.zr_m(t + h) - r.zr_m(t - h)) / (2 * h), r.w_m_per_s(t), 1e-6);
  }
  // Over one period: mean 0 and mean square Σ s_n²/2, for any phases (discrete orthogonality).
  const Eigen::VectorXd z = r.SamplePeriod(RoadQuantity::kElevation, 10000);
  const Eigen::VectorXd w = r.SamplePeriod(RoadQuantity::kVelocity, 10000);
  const double ms_z = r.amplitudes_m().squaredNorm() / 2;
  const double ms_w = r.amplitudes_m().cwiseProduct(r.omegas_rad_s()).squaredNorm() / 2;
  EXPECT_NEAR(z.mean(), 0.0, 1e-15);
  EXPECT_NEAR(z.squaredNorm() / 10000, ms_z, 1e-12 * ms_z);
  EXPECT_NEAR(w.squaredNorm() / 10000, ms_w, 1e-12 * ms_w);
  // s_n²/2 = S_g(nΔΩ) ΔΩ: the variance is the rectangle-rule integral of the PSD over the bins.
  const HarmonicRoadParams& p = r.params();
  const double dO = 2 * M_PI / p.length_m;
  double sum = 0.0;
  for (int n = 1; n <= p.harmonics; ++n) sum += p.psd(n * dO) * dO;
  EXPECT_NEAR(ms_z, sum, 1e-12 * sum);
}

TEST(HarmonicRoad, WritesCsv) {
  const HarmonicRoad r(HarmonicRoadParams{}, 1);
  std::ostringstream s;
  r.WriteCsv(s, 1.0, 0.01);
  std::istringstream in(s.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,zr_m,w_m_per_s");
  int rows = 0;
  double t = 0, z = 0, w = 0;
  while (std::getline(in, line)) {
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &z, &w), 3);
    EXPECT_NEAR(z, r.zr_m(t), 1e-11);
    EXPECT_NEAR(w, r.w_m_per_s(t), 1e-10);
    ++rows;
  }
  EXPECT_EQ(rows, 101);
  EXPECT_NEAR(t, 1.0, 1e-12);
  // The file holds exactly what the stream gets: the header and t = 0, 0.01, …, 0.5.
  const test_support::TestTempDir dir;
  const std::string path = dir.File("harmonic_road.csv");
  r.WriteCsv(path, 0.5, 0.01);
  std::ostringstream expected;
  r.WriteCsv(expected, 0.5, 0.01);
  std::ifstream f(path);
  std::stringstream written;
  written << f.rdbuf();
  EXPECT_EQ(written.str(), expected.str());
  int n = 0;
  for (std::istringstream lines(written.str()); std::getline(lines, line);) ++n;
  EXPECT_EQ(n, 52);
}

TEST(HarmonicRoad, InvalidParamsThrow) {
  HarmonicRoadParams p;
  p.harmonics = 0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("harmonics"), std::string::npos);
  EXPECT_THROW(HarmonicRoad(p, 1), std::invalid_argument);
  p = HarmonicRoadParams{};
  p.v0_m_per_s = -1;
  EXPECT_THROW(HarmonicAmplitudes(p), std::invalid_argument);
  EXPECT_THROW(HarmonicRoad(HarmonicRoadParams{}, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_EQ(SamplerMethodFromString(ToString(SamplerMethod::kPhasor)), SamplerMethod::kPhasor);
  EXPECT_THROW(SamplerMethodFromString("fast"), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::roads
