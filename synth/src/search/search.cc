// The entry points of the max-τ̄ and min-γ searches (search.h): the arguments checked, the
// method found in the registry (its certificate for a given gain when options.fixed_gain is
// set), and the search run by the method through the one engine (search_engine.h; the defaults
// in design_search.cc).

#include "tausynth/synth/search.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "diagnosis.h"
#include "methods/method.h"

namespace tausynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckCommon(const Plant& plant, const SearchOptions& o) {
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (o.fixed_gain && (o.fixed_gain->rows() != plant.m() || o.fixed_gain->cols() != plant.n()))
    throw std::invalid_argument("options.fixed_gain must be m x n (" + std::to_string(plant.m()) + " x " +
                                std::to_string(plant.n()) + ")");
}

// The method of a search: the options' method, or its certificate for a given gain.
const Method& SearchMethod(const SearchOptions& o) {
  return o.fixed_gain || o.fixed_controller ? FindGivenGainMethod(o.method) : FindMethod(o.method);
}

// The problem and a given controller must suit the method.
void CheckSearchProblem(const Problem& problem, const SearchOptions& o, const MethodInfo& m) {
  std::string why;
  if (!problem.IsValid(&why, &m)) throw std::invalid_argument(why);
  if (o.fixed_gain && o.fixed_controller) throw std::invalid_argument("options: fixed_gain and fixed_controller are exclusive");
  if (o.fixed_controller && !o.fixed_controller->IsValid(problem.nominal(), &why, &problem.controller))
    throw std::invalid_argument("options.fixed_controller: " + why);
}

// A state-feedback design names its controller too.
void CompleteController(const Plant& plant, std::optional<DesignResult>& d) {
  if (!d) return;
  const Controller& c = d->controller;
  if (c.type == ControllerType::kState && c.K.size() == 0 && d->K.rows() == plant.m() && d->K.cols() == plant.n())
    d->controller = Controller::State(d->K);
}

// The search's stop: the options' own, narrowed by their time limit.
StopToken SearchStop(const SearchOptions& o) { return o.stop.WithTimeLimit(o.time_limit_s); }

// Before any probe: a plant that no controller (or not the given one) stabilises ends the search
// with the reason, no solve run (Diagnose, design.h).
std::optional<SearchSummary> DiagnosedSearch(const Problem& problem, const SearchOptions& o, const Method& m,
                                             SearchQuantity q, double fixed_value) {
  std::optional<Controller> given;
  if (o.fixed_gain) given = Controller::State(*o.fixed_gain);
  if (o.fixed_controller) given = *o.fixed_controller;
  const double gamma = q == SearchQuantity::kTauBar ? fixed_value : kNaN;
  const double tau = q == SearchQuantity::kGamma ? fixed_value : kNaN;
  std::optional<DesignResult> d = Diagnosed(problem, m.info().name, gamma, tau, o.design, given ? &*given : nullptr);
  if (!d) return std::nullopt;
  SearchSummary s;
  s.quantity = q;
  s.condition = m.info().name;
  s.algorithm = o.algorithm;
  s.termination = BracketTermination::kNoCertifiedPoint;
  s.message = d->summary.message;
  s.fixed_value = fixed_value;
  s.design = std::move(d);
  return s;
}

// τ̄ = 0: the frontier's own point (the delay-free optimum, the BRL; with a fixed gain, its
// certificate at a tiny τ̄), one convex min-γ solve rather than a bracket.
SearchSummary DelayFreeMinGamma(const Plant& plant, const SearchOptions& o) {
  const FrontierSummary f = Frontier(plant, {0.0}, o);
  SearchSummary s;
  s.quantity = SearchQuantity::kGamma;
  s.condition = f.condition;
  s.algorithm = o.algorithm;
  s.fixed_value = 0.0;
  s.solves = f.solves;
  s.wall_s = f.wall_s;
  if (f.points.empty()) {
    s.termination = o.stop.reason() == StopReason::kCancelled ? BracketTermination::kCancelled
                                                                : BracketTermination::kTimeLimit;
    s.message = "tau_bar = 0: the stop ended the delay-free solve";
    return s;
  }
  const DesignResult& r = f.points[0].design;
  s.condition = r.method;
  s.termination = r.certified ? BracketTermination::kConverged : BracketTermination::kNoCertifiedPoint;
  if (r.summary.termination == SolveTermination::kTimeLimit) s.termination = BracketTermination::kTimeLimit;
  if (r.summary.termination == SolveTermination::kUserStop) s.termination = BracketTermination::kCancelled;
  s.message = "tau_bar = 0: the delay-free optimum, one min-gamma solve of the " + r.method +
              " condition (convex: no bracket)";
  s.has_certified = r.certified;
  s.best_certified = r.gamma;
  s.newton_steps = r.summary.newton_steps;
  s.probes.push_back({r.gamma, r.certified, std::isfinite(r.margin.relative) ? r.margin.relative : -1.0,
                      r.summary.solves, r.summary.newton_steps, r.summary.wall_time_s, "delay_free"});
  s.design = r;
  return s;
}

}  // namespace

std::string ToString(SearchQuantity q) { return q == SearchQuantity::kTauBar ? "tau_bar" : "gamma"; }

bool SearchOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  std::string sub;
  if (!design.IsValid(&sub)) return fail(sub);
  if (fixed_gain && !fixed_gain->allFinite()) return fail("options.fixed_gain has a non-finite entry");
  if (!(tau_tolerance_s > 0.0) || !std::isfinite(tau_tolerance_s)) return fail("options.tau_tolerance_s must be > 0");
  if (!(tau_bar_good_s > 0.0 && tau_bar_good_s < tau_bar_bad_s && tau_bar_bad_s <= tau_bar_limit_s) ||
      !std::isfinite(tau_bar_limit_s))
    return fail("options: need 0 < tau_bar_good_s < tau_bar_bad_s <= tau_bar_limit_s < inf");
  if (!(gamma_relative_tolerance > 0.0) || !std::isfinite(gamma_relative_tolerance))
    return fail("options.gamma_relative_tolerance must be > 0");
  if (improvement_rounds < 0) return fail("options.improvement_rounds must be >= 0");
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) return fail("options.time_limit_s must be >= 0");
  bool known = false;
  for (const std::string& n : MethodNames()) known = known || n == method;
  if (!known) return fail("options.method: unknown method '" + method + "'");
  if (design.time_limit_s != 0.0) return fail("options.design.time_limit_s must be 0 (the search's time_limit_s is the limit)");
  return true;
}

double SearchSummary::Width() const {
  return has_certified && has_bound ? std::abs(not_found_beyond - best_certified) : kNaN;
}

std::string SearchSummary::BriefReport() const {
  char buf[400];
  auto show = [&](bool has, double v) {
    if (!has) return std::string("none");
    char b[64];
    std::snprintf(b, sizeof b, quantity == SearchQuantity::kTauBar ? "%.6g s" : "%.6g", v);
    return std::string(b);
  };
  std::snprintf(buf, sizeof buf, "%s search (%s, %s): best certified %s, not found beyond %s; %s, %d probes, %d solves, %.2f s",
                ToString(quantity).c_str(), condition.c_str(), ToString(algorithm),
                show(has_certified, best_certified).c_str(), show(has_bound, not_found_beyond).c_str(),
                ToString(termination), probe_count(), solves, wall_s);
  return buf;
}

std::string SearchSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  if (!message.empty()) s << "  message: " << message << "\n";
  s << "  NLopt: " << nlopt_result << ", Newton steps " << newton_steps << "\n";
  s << "  probes (value, certified, margin, solves, kind):\n";
  for (const auto& p : probes)
    s << "    " << p.value << "  " << (p.certified ? "certified" : "not certified") << "  " << p.margin << "  "
      << p.solves << "  " << p.kind << "\n";
  return s.str();
}

SearchSummary SearchMaxTauBar(const Plant& plant, double gamma, const SearchOptions& o) {
  return SearchMaxTauBar(Problem::Of(plant), gamma, o);
}

SearchSummary SearchMinGamma(const Plant& plant, double tau_bar_s, const SearchOptions& o) {
  return SearchMinGamma(Problem::Of(plant), tau_bar_s, o);
}

// The backend solves of a search: one "solve" progress event each (lmi_driver.h, RunSolve), counted
// on the way to the caller's sink, so that the summary's `solves` is what the progress lines count.
std::shared_ptr<std::atomic<int>> CountSolves(SearchOptions* o) {
  auto n = std::make_shared<std::atomic<int>>(0);
  ProgressSink inner = o->design.progress;
  o->design.progress = [inner, n](const ProgressEvent& e) {
    if (e.kind == "solve") ++*n;
    if (inner) inner(e);
  };
  return n;
}

// A given state-feedback controller is a given gain (every certificate for a given gain takes it).
SearchOptions Normalised(const SearchOptions& o) {
  SearchOptions so = o;
  if (so.fixed_controller && so.fixed_controller->type == ControllerType::kState && !so.fixed_gain) {
    so.fixed_gain = so.fixed_controller->K;
    so.fixed_controller.reset();
  }
  return so;
}

SearchSummary SearchMaxTauBar(const Problem& problem, double gamma, const SearchOptions& given) {
  SearchOptions o = Normalised(given);
  const std::shared_ptr<std::atomic<int>> solves = CountSolves(&o);
  const Plant& plant = problem.nominal();
  CheckCommon(plant, o);
  if (!plant.IsPureStability() && (!(gamma > 0.0) || !(gamma <= kMaxGamma)))
    throw std::invalid_argument("gamma must be in (0, " + std::to_string(kMaxGamma) + "] (kMaxGamma)");
  const Method& m = SearchMethod(o);
  CheckSearchProblem(problem, o, m.info());
  if (!m.info().delay_dependent)
    throw std::invalid_argument("method " + m.info().name + " is delay-free: it has no tau_bar to search");
  if (auto d = DiagnosedSearch(problem, o, m, SearchQuantity::kTauBar, gamma)) return *d;
  SearchSummary s = m.MaxTauBar(problem, plant.IsPureStability() ? 1.0 : gamma, o, SearchStop(o));
  CompleteController(plant, s.design);
  s.solves = solves->load();
  return s;
}

SearchSummary SearchMinGamma(const Problem& problem, double tau_bar_s, const SearchOptions& given) {
  SearchOptions o = Normalised(given);
  const std::shared_ptr<std::atomic<int>> solves = CountSolves(&o);
  const Plant& plant = problem.nominal();
  CheckCommon(plant, o);
  if (!(tau_bar_s >= 0.0) || !std::isfinite(tau_bar_s)) throw std::invalid_argument("tau_bar_s must be >= 0 and finite");
  if (plant.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  const Method& m = SearchMethod(o);
  CheckSearchProblem(problem, o, m.info());
  if (auto d = DiagnosedSearch(problem, o, m, SearchQuantity::kGamma, tau_bar_s)) return *d;
  SearchSummary s;
  if (tau_bar_s == 0.0) {
    if (!problem.IsPlainStateFeedback())
      throw std::invalid_argument("min gamma at tau_bar = 0 is the delay-free optimum of state feedback for one plant");
    s = DelayFreeMinGamma(plant, o);
  } else {
    if (!m.info().delay_dependent)
      throw std::invalid_argument("method " + m.info().name + " is delay-free: its smallest gamma is at tau_bar = 0");
    s = m.MinGammaSearch(problem, tau_bar_s, o, SearchStop(o));
  }
  CompleteController(plant, s.design);
  s.solves = solves->load();
  return s;
}

}  // namespace tausynth::synth
