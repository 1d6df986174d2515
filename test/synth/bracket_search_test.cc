// The NLopt-driven bracket search on oracles whose answer is known exactly.
#include "tausynth/synth/bracket_search.h"

#include <cmath>
#include <iostream>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace tausynth::synth {
namespace {

// Certified exactly below `edge`, with a smooth margin (edge − x) · scale.
BracketOracle SmoothEdge(double edge, double scale = 1.0) {
  return [=](double x) { return BracketProbe{x < edge, (edge - x) * scale}; };
}

TEST(BracketSearch, LargestBracketsTheEdgeWithinTolerance) {
  for (auto alg : {BracketAlgorithm::kNlopt, BracketAlgorithm::kBisection}) {
    BracketSearchOptions o;
    o.good = 0.0;
    o.bad = 0.1;
    o.abs_tol = 1e-4;
    o.algorithm = alg;
    const auto s = BracketSearch(SmoothEdge(0.0443), BracketGoal::kLargest, o);
    ASSERT_EQ(s.termination, BracketTermination::kConverged) << s.BriefReport();
    EXPECT_LT(s.best_certified, 0.0443);
    EXPECT_GE(s.not_found_beyond, 0.0443);
    EXPECT_LE(s.Width(), 1e-4);
    // Every reported end was probed, with the stated result.
    bool saw_good = false, saw_bad = false;
    for (const auto& p : s.probes) {
      if (p.value == s.best_certified) saw_good = p.result.certified;
      if (p.value == s.not_found_beyond) saw_bad = !p.result.certified;
    }
    EXPECT_TRUE(saw_good && saw_bad);
  }
}

TEST(BracketSearch, NloptNeedsNoMoreSolvesThanBisectionOnASmoothMargin) {
  BracketSearchOptions o;
  o.good = 0.0;
  o.bad = 0.1;
  o.abs_tol = 1e-4;
  int solves[2];
  for (int i = 0; i < 2; ++i) {
    o.algorithm = i == 0 ? BracketAlgorithm::kNlopt : BracketAlgorithm::kBisection;
    // A curved margin, as the NLP's is.
    const BracketOracle f = [](double x) {
      const double m = std::tanh(40.0 * (0.0517 - x));
      return BracketProbe{m > 0, m};
    };
    const auto s = BracketSearch(f, BracketGoal::kLargest, o);
    ASSERT_EQ(s.termination, BracketTermination::kConverged);
    EXPECT_LE(s.Width(), 1e-4);
    solves[i] = s.solves;
  }
  std::cout << "solves: nlopt " << solves[0] << ", bisection " << solves[1] << "\n";
  EXPECT_LE(solves[0], solves[1]) << "nlopt " << solves[0] << " vs bisection " << solves[1];
}

// The range and tolerance of the τ̄ search (1 ms to 100 ms, to 0.1 ms).
BracketSearchOptions TauBarRange(BracketAlgorithm alg) {
  BracketSearchOptions o;
  o.good = 0.001;
  o.bad = 0.1;
  o.abs_tol = 1e-4;
  o.algorithm = alg;
  return o;
}

TEST(BracketSearch, CertificateStricterThanTheMarginIsBracketedAtItsOwnEdge) {
  // As with Theorem 1: the NLP margin t is smooth and crosses 0 at 0.0447, but the certificate
  // passes only where t > tanh(0.021) (at x < 0.0440). The bracket must close on the certificate's
  // edge, and the shifted interpolation must still beat bisection.
  const BracketOracle f = [](double x) {
    const double t = std::tanh(30.0 * (0.0447 - x));
    return BracketProbe{t > std::tanh(30.0 * 7e-4), t};
  };
  int solves[2];
  for (int i = 0; i < 2; ++i) {
    const auto s = BracketSearch(f, BracketGoal::kLargest, TauBarRange(i == 0 ? BracketAlgorithm::kNlopt
                                                                             : BracketAlgorithm::kBisection));
    ASSERT_EQ(s.termination, BracketTermination::kConverged) << s.BriefReport();
    EXPECT_LT(s.best_certified, 0.0440);
    EXPECT_GE(s.not_found_beyond, 0.0440);
    EXPECT_LE(s.Width(), 1e-4);
    solves[i] = s.solves;
  }
  std::cout << "stricter certificate: nlopt " << solves[0] << ", bisection " << solves[1] << " solves\n";
  EXPECT_LE(solves[0], solves[1]);
}

TEST(BracketSearch, UninformativeMarginBeyondTheEdgeCostsAtMostTwoSolvesMore) {
  // A degenerate NLP returns a margin of ~0- wherever it fails; only the certified side is
  // informative. NLopt must not be pulled to the far end, and repeated values are not re-solved.
  const BracketOracle f = [](double x) {
    const bool ok = x < 0.0461;
    return BracketProbe{ok, ok ? 2e-4 * (0.0461 - x) / 0.0461 : -1e-11};
  };
  int solves[2];
  for (int i = 0; i < 2; ++i) {
    const auto s = BracketSearch(f, BracketGoal::kLargest, TauBarRange(i == 0 ? BracketAlgorithm::kNlopt
                                                                             : BracketAlgorithm::kBisection));
    ASSERT_EQ(s.termination, BracketTermination::kConverged);
    EXPECT_LT(s.best_certified, 0.0461);
    EXPECT_GE(s.not_found_beyond, 0.0461);
    solves[i] = s.solves;
    for (size_t a = 0; a < s.probes.size(); ++a)
      for (size_t b = a + 1; b < s.probes.size(); ++b) EXPECT_NE(s.probes[a].value, s.probes[b].value);
  }
  std::cout << "uninformative margin: nlopt " << solves[0] << ", bisection " << solves[1] << " solves\n";
  // The hand-over bounds the overhead of a useless margin at two solves.
  EXPECT_LE(solves[0], solves[1] + 2);
}

TEST(BracketSearch, SmallestWithRelativeToleranceAndRangeExtension) {
  BracketSearchOptions o;
  o.good = 100.0;  // certified
  o.bad = 50.0;    // also certified: the search must extend toward the limit
  o.limit = 0.0;
  o.abs_tol = 0.0;
  o.rel_tol = 1e-3;
  const auto s = BracketSearch([](double g) { return BracketProbe{g > 8.61, g - 8.61}; },
                               BracketGoal::kSmallest, o);
  ASSERT_EQ(s.termination, BracketTermination::kConverged) << s.BriefReport();
  EXPECT_GT(s.best_certified, 8.61);
  EXPECT_LE(s.not_found_beyond, 8.61);
  EXPECT_LE(s.Width(), 1e-3 * s.best_certified + 1e-12);
}

TEST(BracketSearch, ReportsNoCertifiedPointAndAllCertified) {
  BracketSearchOptions o;
  o.good = 0.0;
  o.bad = 1.0;
  o.limit = 4.0;
  auto none = BracketSearch([](double) { return BracketProbe{false, -1.0}; }, BracketGoal::kLargest, o);
  EXPECT_EQ(none.termination, BracketTermination::kNoCertifiedPoint);
  EXPECT_FALSE(none.IsUsable());
  auto all = BracketSearch([](double) { return BracketProbe{true, 1.0}; }, BracketGoal::kLargest, o);
  EXPECT_EQ(all.termination, BracketTermination::kAllCertified);
  EXPECT_TRUE(all.has_certified);
  EXPECT_FALSE(all.has_bound);
  EXPECT_DOUBLE_EQ(all.best_certified, 4.0);
}

TEST(BracketSearch, AFailedProbeBelowTheBestIsNotABound) {
  // A non-monotone oracle (a local solver that fails at one interior point): the bound must stay a
  // probed uncertified point above the best certified one.
  const BracketOracle f = [](double x) {
    const bool hole = std::abs(x - 0.05) < 0.004;
    return BracketProbe{x < 0.07 && !hole, 0.07 - x};
  };
  BracketSearchOptions o;
  o.good = 0.0;
  o.bad = 0.1;
  o.abs_tol = 1e-4;
  o.algorithm = BracketAlgorithm::kBisection;
  const auto s = BracketSearch(f, BracketGoal::kLargest, o);
  ASSERT_TRUE(s.has_certified && s.has_bound);
  EXPECT_GT(s.not_found_beyond, s.best_certified);
  EXPECT_TRUE(f(s.best_certified).certified);
  EXPECT_FALSE(f(s.not_found_beyond).certified);
}

TEST(BracketSearch, EndsOnNonMonotoneOraclesWithAProbedBracket) {
  // Oracles certified on a union of random intervals (a local solver's luck), with margins that
  // mislead the interpolation: each search must end within its solve limit (a value probed twice
  // is answered from the record and must still move the ends), and what it reports must be what
  // the oracle said at those points.
  std::mt19937 g(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::pair<double, double>> on{{0.0, 0.05 + 0.3 * u(g)}};
    for (int k = 0; k < 3; ++k) {
      const double a = u(g) * 1.5;
      on.push_back({a, a + 0.2 * u(g)});
    }
    const double slope = u(g) < 0.5 ? 1.0 : -1.0;
    int calls = 0;
    const BracketOracle f = [&](double x) {
      ++calls;
      bool c = false;
      for (const auto& [a, b] : on) c = c || (x >= a && x <= b);
      const double m = slope * (0.5 - x) + 0.01 * std::sin(40.0 * x);
      return BracketProbe{c, c ? std::abs(m) + 1e-6 : -std::abs(m) - 1e-6};
    };
    BracketSearchOptions o;
    o.good = 0.0;
    o.bad = 0.4;
    o.limit = 2.0;
    o.abs_tol = 1e-3;
    o.max_solves = 80;
    o.algorithm = trial % 2 ? BracketAlgorithm::kNlopt : BracketAlgorithm::kBisection;
    const auto s = BracketSearch(f, BracketGoal::kLargest, o);
    ASSERT_LE(calls, o.max_solves) << "trial " << trial;
    ASSERT_TRUE(s.has_certified) << "trial " << trial;
    EXPECT_TRUE(f(s.best_certified).certified) << "trial " << trial;
    if (s.has_bound) {
      EXPECT_GT(s.not_found_beyond, s.best_certified) << "trial " << trial;
      EXPECT_FALSE(f(s.not_found_beyond).certified) << "trial " << trial;
    }
    if (s.termination == BracketTermination::kConverged)
      EXPECT_LE(s.not_found_beyond - s.best_certified, o.abs_tol + 1e-12) << "trial " << trial;
  }
}

TEST(BracketSearch, InvalidOptionsThrow) {
  BracketSearchOptions o;
  o.good = o.bad = 1.0;
  EXPECT_THROW(BracketSearch(SmoothEdge(1), BracketGoal::kLargest, o), std::invalid_argument);
  o.bad = 0.5;  // below good for kLargest
  EXPECT_THROW(BracketSearch(SmoothEdge(1), BracketGoal::kLargest, o), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
