// --time-limit: a design, a min-γ design and a search on a plant too large to finish in the
// limit end with the status time_limit and the best point so far, instead of running on.
#include <chrono>

#include <gtest/gtest.h>

#include "gaussian_plant.h"

#include "tausynth/synth/search.h"

namespace tausynth::synth {
namespace {

// A seeded random 16-state, 2-input plant (Theorem 1 takes minutes on it without a limit).
Plant LargePlant() { return testing::GaussianPlant(16, 2, 16); }

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(TimeLimit, DesignEndsWithTheStatusAndTheBestPointSoFar) {
  DesignOptions o;
  o.time_limit_s = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const DesignResult r = Design(LargePlant(), "theorem1", 50.0, 0.01, o);
  const double wall = Seconds(t0);
  EXPECT_EQ(r.summary.termination, SolveTermination::kTimeLimit) << r.summary.FullReport();
  EXPECT_NE(r.summary.message.find("time limit"), std::string::npos) << r.summary.message;
  // Stopped near the limit (one Newton step of a 16-state problem is well under a second here);
  // the bound is loose on purpose: this checks that the limit is honoured, not a speed.
  EXPECT_LT(wall, 15.0);
  // The point so far is returned with its own certificate verdict (certified or not).
  EXPECT_EQ(r.K.rows(), 2);
  EXPECT_EQ(r.K.cols(), 16);
  if (r.certified) EXPECT_TRUE(CheckTheorem1(LargePlant(), r.K, r.gamma, r.tau_bar_s, r.certificate, CertificateOptions()).certified);
}

TEST(TimeLimit, MinGammaAndSearchEndWithTheStatus) {
  DesignOptions o;
  o.time_limit_s = 1.0;
  auto t0 = std::chrono::steady_clock::now();
  const DesignResult r = DesignMinGamma(LargePlant(), "theorem1", 0.01, o);
  EXPECT_EQ(r.summary.termination, SolveTermination::kTimeLimit) << r.summary.FullReport();
  EXPECT_LT(Seconds(t0), 15.0);
  SearchOptions so;
  so.time_limit_s = 1.5;
  t0 = std::chrono::steady_clock::now();
  const SearchSummary s = SearchMaxTauBar(LargePlant(), 50.0, so);
  EXPECT_EQ(s.termination, BracketTermination::kTimeLimit) << s.FullReport();
  EXPECT_LT(Seconds(t0), 20.0);
  // Invalid limits are refused.
  o.time_limit_s = -1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("time_limit_s"), std::string::npos);
}

}  // namespace
}  // namespace tausynth::synth
