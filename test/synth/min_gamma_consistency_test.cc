// One smallest γ for every entry point: `design --min-gamma` (DesignMinGamma), `search
// --min-gamma` (SearchMinGamma) and the frontier report the same routine's answer
// (Method::CertifiedMinGamma), and the frontier is nondecreasing in τ̄ (a controller certified on
// [0, τ̄₂] is certified on [0, τ̄₁] ⊂ [0, τ̄₂]). Checked on the quarter car and on random plants
// of several families, each frontier point against the true worst-case norm of its gain (sim's
// characteristic-root delay margin and frequency sweep, independent of the certificate).
#include <cmath>

#include <gtest/gtest.h>

#include "plant_families.h"
#include "quarter_car_plant.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::synth {
namespace {

TEST(MinGammaConsistency, DesignAndSearchGiveOneAnswerOnTheQuarterCar) {
  // Before: design 8.655 (the min-γ solve alone) against search 8.556 at τ̄ = 26 ms.
  const Plant p = testing::QuarterCarPlant();
  const DesignResult d = DesignMinGamma(p, "theorem1", 0.026, DesignOptions());
  const SearchSummary s = SearchMinGamma(p, 0.026, SearchOptions());
  ASSERT_TRUE(d.certified) << d.summary.FullReport();
  ASSERT_TRUE(s.has_certified) << s.FullReport();
  EXPECT_NEAR(d.gamma, s.best_certified, 1e-9 * s.best_certified);
  ASSERT_TRUE(s.design.has_value());
  EXPECT_LT((d.K - s.design->K).norm(), 1e-9 * s.design->K.norm());
  // The design's counts are the search's: every probe's solves.
  EXPECT_EQ(d.summary.solves, s.solves);
  EXPECT_LT(d.gamma, 8.6);
}

TEST(MinGammaConsistency, DesignAndSearchAgreeOnRandomPlants) {
  int compared = 0;
  for (testing::Family f : {testing::Family::kStable, testing::Family::kUnstable}) {
    const testing::FamilyPlant fp = testing::DrawPlant(f, 0);
    const DesignResult d = DesignMinGamma(fp.plant, "theorem1", 0.02, DesignOptions());
    const SearchSummary s = SearchMinGamma(fp.plant, 0.02, SearchOptions());
    EXPECT_EQ(d.certified, s.has_certified) << fp.name();
    if (!d.certified || !s.has_certified) continue;
    ++compared;
    EXPECT_NEAR(d.gamma, s.best_certified, 1e-9 * s.best_certified) << fp.name();
  }
  EXPECT_GE(compared, 2);
}

// Each certified point: γ at least that of every certified point to its left, its design
// certified on an interval that contains [0, τ̄] (its own τ̄ or a larger one), and its gain's true
// worst-case norm on [0, τ̄] at most γ.
void ExpectSoundMonotone(const Plant& p, const FrontierSummary& f, const std::string& name) {
  double last = 0.0;
  int certified = 0;
  for (const FrontierPoint& pt : f.points) {
    if (!pt.design.certified) continue;
    ++certified;
    EXPECT_GE(pt.design.gamma, last) << name << " tau_bar " << pt.tau_bar_s;
    last = pt.design.gamma;
    EXPECT_GE(pt.design.tau_bar_s, pt.tau_bar_s) << name;
    if (pt.tau_bar_s > 0.0) {
      const TrueNormFigures t = EvaluateTrueNorm(p, pt.design.K, pt.design.gamma, pt.tau_bar_s, 21);
      EXPECT_LE(t.max_norm, pt.design.gamma * (1.0 + 1e-6)) << name << " tau_bar " << pt.tau_bar_s;
    }
  }
  EXPECT_EQ(certified, f.certified_points) << name;
}

TEST(MinGammaConsistency, FrontiersAreNondecreasingAndSound) {
  const FrontierSummary q = Frontier(testing::QuarterCarPlant(), {0.0, 0.01, 0.02}, SearchOptions());
  EXPECT_EQ(q.certified_points, 3);
  ExpectSoundMonotone(testing::QuarterCarPlant(), q, "quarter car");
  for (testing::Family f : {testing::Family::kLightlyDamped, testing::Family::kBadlyScaled}) {
    const testing::FamilyPlant fp = testing::DrawPlant(f, 1);
    const FrontierSummary r = Frontier(fp.plant, {0.0, 0.005, 0.01, 0.02}, SearchOptions());
    ExpectSoundMonotone(fp.plant, r, fp.name());
  }
}

}  // namespace
}  // namespace tausynth::synth
