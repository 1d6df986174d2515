// The outer searches of search.h through the library API: brackets against exact answers, and
// the typed summary's log consistent with itself (every end a probed point, counts that add up).
#include <cmath>

#include <gtest/gtest.h>

#include "plant_families.h"
#include "quarter_car_plant.h"
#include "tausynth/synth/search.h"

namespace tausynth::synth {
namespace {

// ẋ = x + u(t − h), u = −k x: stable exactly for h < acos(1/k)/√(k² − 1).
Plant ScalarUnstable() {
  Plant p;
  p.A = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.B1 = Eigen::MatrixXd::Zero(1, 1);
  p.B2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.C1 = Eigen::MatrixXd::Zero(1, 1);
  p.D12 = Eigen::MatrixXd::Zero(1, 1);
  return p;
}

void ExpectConsistentLog(const SearchSummary& s) {
  ASSERT_TRUE(s.has_certified);
  ASSERT_TRUE(s.design.has_value());
  EXPECT_TRUE(s.design->certified);
  int solves = 0;
  bool saw_best = false, saw_bound = false;
  for (const SearchProbe& p : s.probes) {
    solves += p.solves;
    EXPECT_GT(p.solves, 0);
    EXPECT_FALSE(p.kind.empty());
    if (p.value == s.best_certified && p.certified) saw_best = true;
    if (s.has_bound && p.value == s.not_found_beyond && !p.certified) saw_bound = true;
  }
  // Both ends are probed points (a certified estimate of a γ search is its own good end).
  EXPECT_TRUE(saw_best || (s.estimate && s.estimate->certified && s.estimate->gamma == s.best_certified));
  if (s.has_bound) EXPECT_TRUE(saw_bound);
  EXPECT_LE(solves, s.solves);  // the estimate of a γ search is counted in s.solves too
  EXPECT_EQ(s.probe_count(), static_cast<int>(s.probes.size()));
  EXPECT_FALSE(s.BriefReport().empty());
}

TEST(Search, FixedGainMaxTauBarBracketsBelowTheExactMargin) {
  const double k = 2.0, exact = std::acos(1.0 / k) / std::sqrt(k * k - 1.0);  // 0.6046 s
  SearchOptions o;
  o.fixed_gain = Eigen::MatrixXd::Constant(1, 1, -k);
  o.tau_tolerance_s = 1e-3;
  int calls = 0;
  o.on_probe = [&](const SearchProbe&) { ++calls; };
  const SearchSummary s = SearchMaxTauBar(ScalarUnstable(), 1.0, o);
  EXPECT_EQ(s.termination, BracketTermination::kConverged) << s.FullReport();
  EXPECT_EQ(s.condition, "fixed_gain");
  ExpectConsistentLog(s);
  EXPECT_EQ(calls, s.probe_count());
  // Sound (never at or beyond the exact margin) and not far below it: Theorem 1 with K fixed
  // certifies this scalar loop to about half of its margin.
  EXPECT_LT(s.best_certified, exact);
  EXPECT_GT(s.best_certified, 0.3 * exact);
  EXPECT_LE(s.Width(), 1e-3 + 1e-12);
  EXPECT_NEAR(s.design->tau_bar_s, s.best_certified, 1e-15);
}

TEST(Search, MinGammaOnTheQuarterCarBracketsThePaperPoint) {
  // Theorem 1 at τ̄ = 26 ms: the paper certifies γ = 11; the search must do at least as well and
  // never below the delay-free optimum 5.160 (Riccati, brl_test.cc).
  SearchOptions o;
  o.gamma_relative_tolerance = 1e-2;
  const SearchSummary s = SearchMinGamma(testing::QuarterCarPlant(), 0.026, o);
  EXPECT_EQ(s.quantity, SearchQuantity::kGamma);
  ExpectConsistentLog(s);
  EXPECT_LT(s.best_certified, 11.0);
  EXPECT_GT(s.best_certified, 5.16);
  ASSERT_TRUE(s.has_bound);
  EXPECT_LT(s.not_found_beyond, s.best_certified);
  EXPECT_LE(s.Width(), 1e-2 * s.best_certified * (1 + 1e-9));
  EXPECT_NEAR(s.design->gamma, s.best_certified, 1e-12 * s.best_certified);
}

TEST(Search, FrontierIsMonotoneAndStartsAtTheBrl) {
  SearchOptions o;
  const FrontierSummary f = Frontier(testing::QuarterCarPlant(), {0.0, 0.01, 0.02}, o);
  ASSERT_EQ(f.points.size(), 3u);
  EXPECT_EQ(f.certified_points, 3);
  EXPECT_EQ(f.points[0].design.method, "brl");
  for (size_t i = 1; i < f.points.size(); ++i) {
    EXPECT_EQ(f.points[i].design.method, "theorem1");
    // A larger τ̄ never certifies a smaller γ than the delay-free optimum; the frontier rises.
    EXPECT_GT(f.points[i].design.gamma, f.points[0].design.gamma);
    EXPECT_GE(f.points[i].design.gamma, f.points[i - 1].design.gamma);
  }
}

TEST(Search, MinGammaAtZeroIsTheDelayFreeOptimum) {
  // τ̄ = 0: the frontier's own point, the BRL optimum (one convex solve, one probe), not a bracket.
  const SearchSummary s = SearchMinGamma(testing::QuarterCarPlant(), 0.0, SearchOptions());
  const DesignResult brl = DesignMinGamma(testing::QuarterCarPlant(), "brl", 0.0, DesignOptions());
  ASSERT_TRUE(s.has_certified) << s.FullReport();
  ASSERT_TRUE(brl.certified);
  EXPECT_EQ(s.condition, "brl");
  EXPECT_EQ(s.probe_count(), 1);
  EXPECT_NEAR(s.best_certified, brl.gamma, 1e-9 * brl.gamma);
  ASSERT_TRUE(s.design.has_value());
  EXPECT_EQ(s.design->tau_bar_s, 0.0);
}

TEST(Search, InvalidCallsThrow) {
  SearchOptions o;
  EXPECT_THROW(SearchMaxTauBar(testing::QuarterCarPlant(), -1.0, o), std::invalid_argument);
  EXPECT_THROW(SearchMinGamma(testing::QuarterCarPlant(), -0.01, o), std::invalid_argument);
  EXPECT_THROW(SearchMinGamma(ScalarUnstable(), 0.1, o), std::invalid_argument);  // no H∞ channel
  SearchOptions bad = o;
  bad.tau_tolerance_s = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("tau_tolerance_s"), std::string::npos) << why;
  // A frontier over a repeated (empty) range is refused, not computed twice.
  EXPECT_THROW(Frontier(testing::QuarterCarPlant(), {0.0, 0.0}, o), std::invalid_argument);
  EXPECT_THROW(Frontier(testing::QuarterCarPlant(), {}, o), std::invalid_argument);
  bad = o;
  bad.fixed_gain = Eigen::MatrixXd::Ones(2, 4);
  EXPECT_THROW(SearchMaxTauBar(testing::QuarterCarPlant(), 11.0, bad), std::invalid_argument);
}

}  // namespace
TEST(Search, MaxTauBarOnIntegratorChainsDoesNotStopAtOneFailedProbe) {
  // Integrator chains (A nilpotent): at τ̄ = 1 ms the blocks of (27) differ in scale by many
  // decades, and a search used to stop after one uncertified first probe there. Here, for every
  // chain where a Theorem 1 design certifies τ̄ = 30 ms at γ, the max-τ̄ search at the same γ
  // must certify a τ̄ of at least 30 ms (each probe a full multi-start until one certifies).
  int checked = 0;
  for (int i = 0; i < 8; ++i) {
    const testing::FamilyPlant fp = testing::DrawPlant(testing::Family::kIntegratorChain, i);
    DesignOptions d;
    const DesignResult at30 = DesignMinGamma(fp.plant, "theorem1", 0.03, d);
    if (!at30.certified) continue;
    const double gamma = 1.05 * at30.gamma;
    SearchOptions o;
    o.tau_tolerance_s = 1e-3;
    const SearchSummary s = SearchMaxTauBar(fp.plant, gamma, o);
    ASSERT_TRUE(s.has_certified) << fp.name() << "\n" << s.FullReport();
    EXPECT_GE(s.best_certified, 0.03 - 1e-3) << fp.name() << "\n" << s.FullReport();
    EXPECT_TRUE(s.design->certified);
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

}  // namespace
