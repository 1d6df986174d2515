// The quick subset of the random-plant campaign (campaign.h): 42 plants, six of each family.
// The whole catalogue (210 plants) runs in build/test/campaign_bench.
#include <gtest/gtest.h>

#include "campaign.h"

namespace tausynth::synth::testing {
namespace {

constexpr int QUICK_COUNT = 14, QUICK_STATES = 3, QUICK_MIN_PLANTS = 6;

TEST(RandomPlantCampaign, QuickSubsetHasNoFalseCertificateAndMeetsTheOptimum) {
  const CampaignCounts c = RunCampaign(0, 42, true);
  std::printf("%s\n", c.Report().c_str());
  EXPECT_EQ(c.plants, 42);
  EXPECT_EQ(c.false_certificates, 0);
  EXPECT_EQ(c.errors, 0);
  // Not vacuous: every BRL min γ is certified and meets the independent optimum within 1 % where
  // it is attained (D12 of full column rank), the nearly uncontrollable plants included (their
  // certificates pass in the Lyapunov coordinates; certificate.h).
  EXPECT_EQ(c.brl_certified, c.plants);
  EXPECT_EQ(c.brl_within_1pc, c.brl_attainable);
  EXPECT_GT(c.brl_attainable, 30);
  EXPECT_GE(c.theorem1_certified, c.theorem1_tried / 2);
  EXPECT_GE(c.fixed_gain_certified, c.fixed_gain_tried * 3 / 4);
  // The hierarchy on the same gains: no false certificate (above) and not vacuous.
  EXPECT_EQ(c.bessel_legendre_tried, c.fixed_gain_tried);
  EXPECT_GE(c.bessel_legendre_certified, c.bessel_legendre_tried * 3 / 4);
}

// Output feedback (static, first-order dynamic) and a two-vertex plant set on the plants of at
// most QUICK_STATES states among the first QUICK_COUNT (every family): no false certificate
// (each certified min gamma checked against sim's true norm at 21 delays, the set at 9 plants of
// its segment), and not vacuous. The hierarchy of order 1 with at most 4 pieces keeps it short.
TEST(RandomPlantCampaign, OutputFeedbackAndPlantSetsQuickSubsetHasNoFalseCertificate) {
  OutputFeedbackCampaignOptions opt;
  opt.order = 1;
  opt.max_pieces = 4;
  opt.max_states = QUICK_STATES;
  const OutputFeedbackCounts c = RunOutputFeedbackCampaign(0, QUICK_COUNT, true, opt);
  std::printf("%s\n", c.Report().c_str());
  EXPECT_EQ(c.plants + c.skipped, QUICK_COUNT);
  EXPECT_GE(c.plants, QUICK_MIN_PLANTS);
  EXPECT_EQ(c.false_certificates, 0);
  EXPECT_EQ(c.errors, 0);
  EXPECT_GE(c.certified, c.tried / 2);
}

// The same on 14 plants of every size, two of each family, at order 2 with up to 8 pieces. It
// takes minutes (three min-gamma certificates per plant), beyond a ctest case: run it with
//   build/test/synth_random_plant_campaign_test --gtest_also_run_disabled_tests \
//       --gtest_filter='*OutputFeedbackAndPlantSets*'
TEST(RandomPlantCampaign, DISABLED_OutputFeedbackAndPlantSetsHaveNoFalseCertificate) {
  const OutputFeedbackCounts c = RunOutputFeedbackCampaign(0, 14, true);
  std::printf("%s\n", c.Report().c_str());
  EXPECT_EQ(c.plants, 14);
  EXPECT_EQ(c.false_certificates, 0);
  EXPECT_EQ(c.errors, 0);
  EXPECT_GE(c.tried, 30);
  EXPECT_GE(c.certified, c.tried / 2);
}

}  // namespace
}  // namespace tausynth::synth::testing
