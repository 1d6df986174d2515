// Progress and stopping, through every kind of call: each backend solve sends exactly one
// "solve" progress event, so a front end's running count agrees with the summary's `solves`;
// a cancellation from another thread ends a long call within about a second with the status
// user_stop (a search: cancelled), never converged; and a search stopped by its time limit never
// counts a probe the limit cut short as "not certified".
#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "gaussian_plant.h"
#include "quarter_car_plant.h"

#include "tausynth/synth/search.h"

namespace tausynth::synth {
namespace {

struct Counter {
  std::atomic<int> solves{0}, probes{0}, other{0};
  ProgressSink Sink() {
    return [this](const ProgressEvent& e) {
      if (e.kind == "solve") ++solves;
      else if (e.kind == "probe") ++probes;
      else ++other;
    };
  }
};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(Progress, OneSolveEventPerSolveTheSummaryCounts) {
  const Plant p = testing::QuarterCarPlant();
  struct Case {
    const char* what;
    std::function<DesignResult(const DesignOptions&)> run;
  };
  const std::vector<Case> cases = {
      {"theorem1 design", [&](const DesignOptions& o) { return Design(p, "theorem1", 11.0, 0.026, o); }},
      {"theorem1 min gamma", [&](const DesignOptions& o) { return DesignMinGamma(p, "theorem1", 0.026, o); }},
      {"brl min gamma", [&](const DesignOptions& o) { return DesignMinGamma(p, "brl", 0.0, o); }},
      {"fixed gain", [&](const DesignOptions& o) { return Certify(p, "theorem1", testing::ControllerI(), 11.0, 0.026, o); }},
      {"bessel_legendre certificate",
       [&](const DesignOptions& o) { return Certify(p, "bessel_legendre", testing::ControllerI(), 11.0, 0.08, o); }},
      {"bessel_legendre certificate min gamma",
       [&](const DesignOptions& o) { return CertifyMinGamma(p, "bessel_legendre", testing::ControllerI(), 0.026, o); }},
  };
  for (const Case& c : cases) {
    Counter n;
    DesignOptions o;
    o.seed_gains = {testing::ControllerI()};
    o.progress = n.Sink();
    const DesignResult r = c.run(o);
    EXPECT_TRUE(r.certified) << c.what << ": " << r.summary.message;
    EXPECT_GT(r.summary.solves, 0) << c.what;
    EXPECT_EQ(n.solves.load(), r.summary.solves) << c.what;
  }
}

TEST(Progress, TheGainSearchesCountEverySolveOfTheCall) {
  // The bessel_legendre design at γ and in min γ (starts by the BRL, the true-norm gain search,
  // the certificate over pieces and orders), the Theorem 1 min-γ design without seed gains (the
  // BRL seed and random starts), and the frontier: the summary counts every solve the call made,
  // which is what a progress line counts. (A short gain search keeps the test quick.)
  const Plant p = testing::QuarterCarPlant();
  struct Case {
    const char* what;
    std::function<int(const DesignOptions&)> run;  // the summary's solves
  };
  const std::vector<Case> cases = {
      {"bessel_legendre design",
       [&](const DesignOptions& o) { return Design(p, "bessel_legendre", 11.0, 0.026, o).summary.solves; }},
      {"bessel_legendre min gamma",
       [&](const DesignOptions& o) { return DesignMinGamma(p, "bessel_legendre", 0.026, o).summary.solves; }},
      {"theorem1 min gamma, no seed gain",
       [&](const DesignOptions& o) { return DesignMinGamma(p, "theorem1", 0.026, o).summary.solves; }},
      {"frontier",
       [&](const DesignOptions& o) {
         SearchOptions so;
         so.design = o;
         return Frontier(p, {0.0, 0.01}, so).solves;
       }},
  };
  for (const Case& c : cases) {
    Counter n;
    DesignOptions o;
    o.progress = n.Sink();
    o.order = 1;
    o.true_norm.max_order = 2;
    o.true_norm.theorem1_start = false;
    o.true_norm.tau_points = 2;
    o.true_norm.max_refinements = 1;
    o.true_norm.max_evaluations = 40;
    const int solves = c.run(o);
    EXPECT_GT(solves, 1) << c.what;
    EXPECT_EQ(n.solves.load(), solves) << c.what;
  }
}

TEST(Progress, SearchCountsAgreeWithItsSummary) {
  const Plant p = testing::QuarterCarPlant();
  Counter n;
  SearchOptions so;
  so.design.seed_gains = {testing::ControllerI()};
  so.design.progress = n.Sink();
  int on_probe = 0;
  so.on_probe = [&](const SearchProbe&) { ++on_probe; };
  const SearchSummary s = SearchMaxTauBar(p, 11.0, so);
  ASSERT_TRUE(s.has_certified) << s.FullReport();
  EXPECT_EQ(n.solves.load(), s.solves);
  EXPECT_EQ(n.probes.load(), s.probe_count());
  EXPECT_EQ(on_probe, s.probe_count());
  int probe_solves = 0;
  for (const SearchProbe& q : s.probes) probe_solves += q.solves;
  EXPECT_EQ(probe_solves, s.solves);  // a max-τ̄ search has no estimate: every solve is a probe's
}

TEST(Stop, ACancellationEndsALongSearchPromptly) {
  // A 16-state plant: a Theorem 1 search takes minutes. Cancel after 0.5 s from another thread.
  const Plant p = testing::GaussianPlant(16, 2, 16);
  StopSource source;
  SearchOptions so;
  so.stop = source.token();
  const auto t0 = std::chrono::steady_clock::now();
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    source.RequestStop();
  });
  const SearchSummary s = SearchMaxTauBar(p, 50.0, so);
  const double wall = Seconds(t0);
  canceller.join();
  EXPECT_EQ(s.termination, BracketTermination::kCancelled) << s.FullReport();
  // Honoured within one backend iteration (well under a second for n = 16); loose on purpose.
  EXPECT_LT(wall, 5.0);
}

TEST(Stop, AnInterruptedProbeNeverBoundsTheBracket) {
  // With a limit that ends the search mid-probe, the bracket's far end must be a probe that ran
  // to its end: an interrupted probe is no evidence that the value is not certifiable.
  const Plant p = testing::GaussianPlant(8, 2, 8);
  for (double limit : {0.3, 1.0, 2.5}) {
    SearchOptions so;
    so.time_limit_s = limit;
    const SearchSummary s = SearchMaxTauBar(p, 50.0, so);
    // Converged only if it finished inside the limit; otherwise the limit's status.
    if (s.termination == BracketTermination::kConverged)
      EXPECT_LT(s.wall_s, limit) << s.FullReport();
    else
      EXPECT_EQ(s.termination, BracketTermination::kTimeLimit) << limit << ": " << s.FullReport();
    if (!s.has_bound) continue;
    bool found = false;
    for (const SearchProbe& q : s.probes)
      if (q.value == s.not_found_beyond && !q.certified) {
        found = true;
        EXPECT_EQ(q.kind.find("interrupted"), std::string::npos) << limit << ": " << s.FullReport();
      }
    EXPECT_TRUE(found) << limit << ": the bound is not a probe";
  }
}

TEST(Stop, ADesignStoppedOnRequestSaysSo) {
  const Plant p = testing::GaussianPlant(16, 2, 16);
  StopSource source;
  source.RequestStop();  // before the call: the first start still returns its point and verdict
  DesignOptions o;
  o.stop = source.token();
  const DesignResult r = Design(p, "theorem1", 50.0, 0.01, o);
  EXPECT_EQ(r.summary.termination, SolveTermination::kUserStop) << r.summary.FullReport();
  EXPECT_EQ(r.K.rows(), 2);
}

}  // namespace
}  // namespace tausynth::synth
