// The quick subset of the random-plant campaign (campaign.h): 42 plants, six of each family.
// The whole catalogue (210 plants) runs in build/test/campaign_bench.
#include <gtest/gtest.h>

#include "campaign.h"

namespace tausynth::synth::testing {
namespace {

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

// Output feedback (static, first-order dynamic) and a two-vertex plant set on 14 plants, two of
// each family: no false certificate, and not vacuous. It takes minutes (three min-gamma
// certificates per plant), beyond a ctest case: run it with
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
