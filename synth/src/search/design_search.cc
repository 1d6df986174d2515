// The searches of the methods whose probe is a design (Method's defaults, method.h): the largest
// certified τ̄ at γ and the smallest certified γ at τ̄, each probe a MaxMargin design or
// certificate, the bracket driven by bracket_search.h through the engine (search_engine.h),
// continued from the nearest certified design, with full multi-start rounds at the far end for a
// non-convex method; and the default frontier point.
//
// How the searches spend solves (SearchAlgorithm kNlopt): once a certified design exists, each
// probe is warm-started from the nearest certified design alone (a continuation in τ̄ or γ); the
// full multi-start of DesignOptions (seed gains, BRL gain, random starts) is spent on the first
// probes and on the far end of each converged bracket ("rounds": if that far end certifies, the
// search continues beyond it). kBisection is the baseline: every probe an independent design
// with the full multi-start, as a loop over `design` would be.

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "methods/lmi_driver.h"
#include "methods/method.h"
#include "search/search_engine.h"

namespace tausynth::synth {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The margin the search steers by: the relative margin t of the solve, which varies smoothly
// with τ̄ and γ on both sides of the edge (the certificate's scaled eigenvalues do not: at an
// infeasible point the matrices derived for (7), (8) jump by orders of magnitude). Where the
// certificate's strictness makes t > 0 points uncertified, the search shifts its target
// (bracket_search.h).
double SteeringMargin(const DesignResult& r) {
  const double m = r.margin.relative;
  return std::isfinite(m) ? m : -1.0;
}

// The multi-start of the options without it: the warm start alone.
DesignOptions WarmOnly(DesignOptions o) {
  o.seed_gains.clear();
  o.brl_seed = false;
  o.random_starts = 0;
  return o;
}

// Probes of a design method: MaxMargin at one value of the searched quantity.
class DesignProber {
 public:
  DesignProber(const Method& m, const Problem& problem, const SearchOptions& o, SearchRun* run)
      : m_(m), problem_(problem), o_(o), run_(run), full_(run->ProbeOptions(o.design)), warm_only_(WarmOnly(full_)) {}

  // A probe at `value` with the full multi-start (full) or the warm start alone, from `warm`.
  BracketProbe Probe(double value, bool full, const DesignResult* warm, const char* kind) {
    const auto t0 = Clock::now();
    MethodCall c;
    c.plant = &problem_.nominal();
    c.problem = &problem_;
    const bool tau = run_->quantity() == SearchQuantity::kTauBar;
    c.gamma = tau ? run_->fixed_value() : value;
    c.tau_bar_s = tau ? value : run_->fixed_value();
    c.gain = o_.fixed_gain ? &*o_.fixed_gain : nullptr;
    c.controller = o_.fixed_controller ? &*o_.fixed_controller : nullptr;
    c.options = full ? &full_ : &warm_only_;
    c.stop = run_->stop();
    c.warm = warm;
    auto r = std::make_shared<DesignResult>(m_.MaxMargin(c));
    ProbeOutcome out;
    out.certified = r->certified;
    out.margin = SteeringMargin(*r);
    out.solves = r->summary.solves;
    out.newton_steps = r->summary.newton_steps;
    out.design = r;
    return run_->Record(value, kind, out, std::chrono::duration<double>(Clock::now() - t0).count());
  }

 private:
  const Method& m_;
  const Problem& problem_;
  const SearchOptions& o_;
  SearchRun* run_;
  DesignOptions full_, warm_only_;
};

// The far end of each converged bracket, up to `rounds` times, by the full multi-start
// (full_probe); if that certifies, the search continues from it, the bracket reopened just
// beyond (twice the old width, extended geometrically while certified).
std::function<bool(const BracketSearchSummary&, BracketSearchOptions*)> Rounds(
    int rounds, BracketGoal goal, const BracketOracle& full_probe) {
  auto left = std::make_shared<int>(rounds);
  return [left, goal, full_probe](const BracketSearchSummary& s, BracketSearchOptions* bo) {
    if (*left <= 0 || s.termination != BracketTermination::kConverged || !s.has_bound) return false;
    --*left;
    const double sign = goal == BracketGoal::kLargest ? 1.0 : -1.0;
    const double far = s.not_found_beyond;
    const BracketProbe p = full_probe(far);
    if (!p.certified) return false;
    const double step = std::max(2.0 * (bo->abs_tol + bo->rel_tol * std::abs(far)), 2.0 * s.Width());
    bo->good = far;
    bo->good_known_margin = std::max(p.margin, 1e-300);
    bo->bad = far + sign * step;
    if (goal == BracketGoal::kSmallest) bo->bad = std::max(bo->bad, 0.5 * (far + bo->limit));
    return true;
  };
}

}  // namespace

SearchSummary Method::MaxTauBar(const Problem& problem, double gamma, const SearchOptions& o, const StopToken& stop) const {
  SearchRun run(o, SearchQuantity::kTauBar, gamma, stop);
  DesignProber prober(*this, problem, o, &run);
  const bool cold = o.algorithm == BracketAlgorithm::kBisection;
  // kNlopt: a continuation in τ̄ from the nearest certified design, the full multi-start until
  // there is one. kBisection: independent probes with the full multi-start.
  const BracketOracle oracle = [&](double tau_bar) {
    if (cold) return prober.Probe(tau_bar, true, nullptr, "cold");
    return run.best() ? prober.Probe(tau_bar, false, run.best(), "warm") : prober.Probe(tau_bar, true, nullptr, "full");
  };
  const BracketOracle full_probe = [&](double tau_bar) { return prober.Probe(tau_bar, true, run.best(), "full"); };
  BracketSearchOptions bo;
  bo.good = o.tau_bar_good_s;
  bo.bad = o.tau_bar_bad_s;
  bo.limit = o.tau_bar_limit_s;
  bo.abs_tol = o.tau_tolerance_s;
  bo.algorithm = o.algorithm;
  // The rounds are not for a convex condition (a fixed gain): a multi-start finds the same point.
  const int rounds = cold || info().convex ? 0 : o.improvement_rounds;
  BracketSearchSummary s =
      BracketWithContinuation(oracle, BracketGoal::kLargest, bo, run, Rounds(rounds, BracketGoal::kLargest, full_probe));
  if (s.termination == BracketTermination::kNoCertifiedPoint) {
    // One failed probe is no answer: Theorem 1's design is not monotone in τ̄ in practice (a
    // start may fail at 1 ms and succeed at 30 ms). Probe a ladder with the full multi-start,
    // down by 4× (to 1/256 of the start) and up by 4× to the limit, nearest first; from the
    // first certified rung the bracket runs again.
    std::vector<double> ladder;
    for (double f = 4.0; f <= 256.0; f *= 4.0) {
      ladder.push_back(bo.good / f);
      if (bo.good * f < bo.limit) ladder.push_back(bo.good * f);
    }
    for (double tau : ladder) {
      if (stop.StopRequested()) break;
      const BracketProbe p = prober.Probe(tau, true, nullptr, "ladder");
      if (!p.certified) continue;
      BracketSearchOptions b2 = bo;
      b2.good = tau;
      b2.good_known_margin = std::max(p.margin, 1e-300);
      b2.bad = std::min(std::max(bo.bad, 2.0 * tau), bo.limit);
      if (!(b2.bad > b2.good)) b2.bad = std::min(bo.limit, b2.good * 1.5);
      s = BracketWithContinuation(oracle, BracketGoal::kLargest, b2, run,
                                  Rounds(rounds, BracketGoal::kLargest, full_probe));
      break;
    }
  }
  return run.Finish(s, info().name);
}

namespace {

// The default min-γ search of a method, its first estimate continued from `warm` (may be null).
SearchSummary MinGammaBracket(const Method& m, const Problem& problem, double tau_bar_s, const SearchOptions& o,
                              const StopToken& stop, const DesignResult* warm) {
  SearchRun run(o, SearchQuantity::kGamma, tau_bar_s, stop);
  DesignProber prober(m, problem, o, &run);
  // A first estimate from the min-γ solve (γ² as a variable), then a certified bracket.
  const DesignOptions estimate_options = run.ProbeOptions(o.design);
  MethodCall c;
  c.plant = &problem.nominal();
  c.problem = &problem;
  c.tau_bar_s = tau_bar_s;
  c.gain = o.fixed_gain ? &*o.fixed_gain : nullptr;
  c.controller = o.fixed_controller ? &*o.fixed_controller : nullptr;
  c.options = &estimate_options;
  c.stop = stop;
  c.warm = warm;
  const DesignResult first = m.MinGamma(c);
  run.Count(first.summary.solves, first.summary.newton_steps);
  const double g0 = std::isfinite(first.gamma) && first.gamma > 0 ? first.gamma : 100.0;
  if (first.certified) run.SetBest(first, g0);
  const bool cold = o.algorithm == BracketAlgorithm::kBisection;
  // As for τ̄: kNlopt continues from the nearest certified design (or the estimate), with the full
  // multi-start at the far end of each converged bracket; kBisection solves independent probes.
  const BracketOracle oracle = [&](double gamma) {
    if (cold) return prober.Probe(gamma, true, nullptr, "cold");
    return prober.Probe(gamma, false, run.best() ? run.best() : &first, "warm");
  };
  const BracketOracle full_probe = [&](double gamma) {
    return prober.Probe(gamma, true, run.best() ? run.best() : &first, "full");
  };
  BracketSearchOptions bo;
  // A certified estimate is the good end as it is (not solved again).
  bo.good = first.certified ? g0 : 2 * g0;
  if (first.certified) bo.good_known_margin = std::max(SteeringMargin(first), 1e-300);
  bo.bad = g0 * (1 - 2 * o.gamma_relative_tolerance);
  bo.limit = 0.0;
  bo.growth = 2.0;
  bo.abs_tol = 0.0;
  bo.rel_tol = o.gamma_relative_tolerance;
  bo.algorithm = o.algorithm;
  const int rounds = cold || m.info().convex ? 0 : o.improvement_rounds;
  BracketSearchSummary s =
      stop.StopRequested()
          ? BracketSearchSummary{}
          : BracketWithContinuation(oracle, BracketGoal::kSmallest, bo, run,
                                    Rounds(rounds, BracketGoal::kSmallest, full_probe));
  if (s.termination == BracketTermination::kNoCertifiedPoint && !stop.StopRequested()) {
    // The estimate was off: widen once toward large γ.
    bo.good = 100 * g0;
    bo.good_known_margin = kNaN;
    bo.bad = g0;
    s = BracketWithContinuation(oracle, BracketGoal::kSmallest, bo, run,
                                Rounds(rounds, BracketGoal::kSmallest, full_probe));
  }
  if (first.certified && !s.has_certified) {
    // Stopped before any probe: the certified estimate is the answer so far.
    s.has_certified = true;
    s.best_certified = g0;
  }
  SearchSummary out = run.Finish(s, m.info().name);
  out.estimate = first;
  return out;
}

}  // namespace

SearchSummary Method::MinGammaSearch(const Problem& problem, double tau_bar_s, const SearchOptions& o,
                                     const StopToken& stop) const {
  return MinGammaBracket(*this, problem, tau_bar_s, o, stop, nullptr);
}

DesignResult Method::CertifiedMinGamma(const MethodCall& call) const {
  if (info().convex || call.gain || call.controller) return MinGamma(call);
  // The search's defaults (search.h: relative tolerance 1e-3, 3 improvement rounds), its probes
  // under the call's stop and progress; so `design --min-gamma` is `search --min-gamma`.
  SearchOptions o;
  o.method = info().name;
  o.design = call.O();
  const Problem own = call.problem ? Problem() : Problem::Of(call.P());
  const Problem& problem = call.problem ? *call.problem : own;
  const SearchSummary s = MinGammaBracket(*this, problem, call.tau_bar_s, o, call.stop, call.warm);
  DesignResult r = s.design ? *s.design : s.estimate ? *s.estimate : DesignResult();
  r.summary.solves = s.solves;
  r.summary.newton_steps = static_cast<int>(s.newton_steps);
  r.summary.wall_time_s = s.wall_s;
  if (s.has_bound) r.summary.solver_min_gamma = s.not_found_beyond;
  MarkStopped(call.stop, &r.summary);
  return r;
}

DesignResult Method::FrontierPoint(const MethodCall& call, int* solves) const {
  DesignResult r = CertifiedMinGamma(call);
  *solves += r.summary.solves;
  // If the min-γ point is not certified, back off γ a little (up to 3 times).
  for (int k = 0; k < 3 && !r.certified && std::isfinite(r.gamma) && r.gamma > 0 && !call.stop.StopRequested(); ++k) {
    MethodCall c = call;
    c.gamma = r.gamma * (1 + 0.002 * (k + 1));
    c.warm = &r;
    DesignResult again = MaxMargin(c);
    *solves += again.summary.solves;
    r = std::move(again);
  }
  return r;
}

}  // namespace tausynth::synth
