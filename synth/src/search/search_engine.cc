// The search engine (search_engine.h).

#include "search/search_engine.h"

#include <algorithm>
#include <cmath>

namespace tausynth::synth {

SearchRun::SearchRun(const SearchOptions& options, SearchQuantity quantity, double fixed_value, StopToken stop)
    : o_(options), q_(quantity), fixed_(fixed_value), stop_(std::move(stop)) {}

double SearchRun::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

DesignOptions SearchRun::ProbeOptions(const DesignOptions& given) const {
  DesignOptions d = given;
  d.stop = stop_;
  d.time_limit_s = 0.0;  // the search's stop carries its deadline
  if (!d.progress) d.progress = o_.design.progress;
  return d;
}

BracketProbe SearchRun::Record(double value, const std::string& kind, const ProbeOutcome& out, double wall_s) {
  SearchProbe p;
  p.value = value;
  p.certified = out.certified;
  p.margin = out.margin;
  p.solves = out.solves;
  p.newton_steps = static_cast<int>(out.newton_steps);
  p.wall_s = wall_s;
  p.kind = kind;
  solves_ += out.solves;
  newton_steps_ += out.newton_steps;
  const bool interrupted = !out.certified && stop_.StopRequested();
  if (interrupted) p.kind += " (interrupted)";
  probes_.push_back(p);
  const bool further = !best_ || (q_ == SearchQuantity::kTauBar ? value > best_value_ : value < best_value_);
  if (out.certified && out.design && further) {
    best_ = out.design;
    best_value_ = value;
  }
  if (o_.on_probe) o_.on_probe(p);
  if (o_.design.progress) {
    ProgressEvent ev;
    ev.kind = "probe";
    char b[160];
    std::snprintf(b, sizeof b, q_ == SearchQuantity::kTauBar ? "tau_bar = %.6g s (%s)" : "gamma = %.6g (%s)", value,
                  p.kind.c_str());
    ev.detail = b;
    ev.done = static_cast<int>(probes_.size());
    ev.certified = out.certified;
    ev.best = best_ ? best_value_ : std::numeric_limits<double>::quiet_NaN();
    ev.best_name = q_ == SearchQuantity::kTauBar ? "certified tau_bar" : "certified gamma";
    ev.elapsed_s = elapsed_s();
    o_.design.progress(ev);
  }
  BracketProbe b;
  b.certified = out.certified;
  b.margin = out.margin;
  b.interrupted = interrupted;
  return b;
}

void SearchRun::Count(int solves, long newton_steps) {
  solves_ += solves;
  newton_steps_ += newton_steps;
}

void SearchRun::SetBest(const DesignResult& r, double value) {
  best_ = std::make_shared<DesignResult>(r);
  best_value_ = value;
}

SearchSummary SearchRun::Finish(const BracketSearchSummary& s, const std::string& condition) const {
  SearchSummary out;
  if (stop_.StopRequested() && s.termination != BracketTermination::kConverged) {
    const bool cancelled = stop_.reason() == StopReason::kCancelled;
    out.termination = cancelled ? BracketTermination::kCancelled : BracketTermination::kTimeLimit;
    const std::string detail = s.termination == BracketTermination::kNotRun
                                   ? std::string("before the bracket search began")
                                   : std::string(ToString(s.termination)) + ": " + s.message;
    out.message = std::string(cancelled ? "stopped on request" : "time limit") + " (" + detail + ")";
  } else {
    out.termination = s.termination;
    out.message = s.message;
  }
  out.quantity = q_;
  out.condition = condition;
  out.algorithm = o_.algorithm;
  out.fixed_value = fixed_;
  out.has_certified = s.has_certified;
  out.best_certified = s.best_certified;
  out.has_bound = s.has_bound;
  out.not_found_beyond = s.not_found_beyond;
  out.probes = probes_;
  out.solves = solves_;
  out.newton_steps = newton_steps_;
  out.nlopt_result = s.nlopt_result;
  out.wall_s = elapsed_s();
  if (best_) out.design = *best_;
  return out;
}

void LimitBracket(const StopToken& stop, BracketSearchOptions* bo) {
  const double r = stop.RemainingSeconds();
  bo->time_limit_s = std::isfinite(r) ? std::max(1e-3, r) : 0.0;
}

BracketSearchSummary BracketWithContinuation(
    const BracketOracle& oracle, BracketGoal goal, BracketSearchOptions bo, const SearchRun& run,
    const std::function<bool(const BracketSearchSummary&, BracketSearchOptions*)>& next) {
  LimitBracket(run.stop(), &bo);
  BracketSearchSummary s = BracketSearch(oracle, goal, bo);
  while (next && !run.stop().StopRequested()) {
    BracketSearchOptions b2 = bo;
    if (!next(s, &b2) || run.stop().StopRequested()) break;
    bo = b2;
    LimitBracket(run.stop(), &bo);
    s = BracketSearch(oracle, goal, bo);
  }
  return s;
}

}  // namespace tausynth::synth
