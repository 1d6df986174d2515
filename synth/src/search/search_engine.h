#pragma once
// The one search engine of every method (search.h): the bookkeeping of a search's probes
// (SearchRun) and the bracket continued past convergence (BracketWithContinuation), over the
// bracket of bracket_search.h. A method says how one probe is computed (Method::MaxTauBar's
// defaults in design_search.cc probe MaxMargin designs; the Bessel–Legendre cover probes one
// piece at a time); the engine records every probe the same way, reports it, honours the stop,
// and never counts a probe that the stop cut short as "not certified".

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tausynth/synth/bracket_search.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// What one probe gave.
struct ProbeOutcome {
  bool certified = false;
  double margin = -1.0;  // the margin the bracket steers by (−1 if none)
  int solves = 0;
  long newton_steps = 0;
  std::shared_ptr<DesignResult> design;  // the probe's design, if it has one
};

class SearchRun {
 public:
  using Clock = std::chrono::steady_clock;

  // fixed_value: γ of a τ̄ search, τ̄ of a γ search.
  SearchRun(const SearchOptions& options, SearchQuantity quantity, double fixed_value, StopToken stop);

  const SearchOptions& options() const { return o_; }
  const StopToken& stop() const { return stop_; }
  SearchQuantity quantity() const { return q_; }
  double fixed_value() const { return fixed_; }
  double elapsed_s() const;

  // Records a probe at `value` of kind `kind` that took wall_s: appends it to the log, keeps
  // its design as the best if it is certified and furthest toward the goal, reports it
  // (options.on_probe, and a "probe" progress event), and returns the bracket's view of it
  // (interrupted when the stop cut it short).
  BracketProbe Record(double value, const std::string& kind, const ProbeOutcome& outcome, double wall_s);
  // Counts solves that are not a probe (a first estimate).
  void Count(int solves, long newton_steps);
  // The certified design furthest toward the goal (null if none).
  const DesignResult* best() const { return best_.get(); }
  double best_value() const { return best_value_; }
  void SetBest(const DesignResult& r, double value);
  // A probe's design options: the search's own, with its stop and progress.
  DesignOptions ProbeOptions(const DesignOptions& given) const;

  // The summary of a finished bracket: termination (time_limit or cancelled when the stop
  // ended it before convergence), the bracket, every probe, the counts, the best design.
  SearchSummary Finish(const BracketSearchSummary& s, const std::string& condition) const;
  const std::vector<SearchProbe>& probes() const { return probes_; }
  int solves() const { return solves_; }
  long newton_steps() const { return newton_steps_; }

 private:
  const SearchOptions& o_;
  SearchQuantity q_;
  double fixed_;
  StopToken stop_;
  Clock::time_point t0_ = Clock::now();
  std::vector<SearchProbe> probes_;
  std::shared_ptr<DesignResult> best_;
  double best_value_ = std::numeric_limits<double>::quiet_NaN();
  int solves_ = 0;
  long newton_steps_ = 0;
};

// The bracket search (bracket_search.h) with its time limit from the run's stop, continued
// while `next` says so: after each bracket, next(summary, &options) may set the options of a
// further bracket (beyond the far end of a converged one) and return true.
BracketSearchSummary BracketWithContinuation(
    const BracketOracle& oracle, BracketGoal goal, BracketSearchOptions options, const SearchRun& run,
    const std::function<bool(const BracketSearchSummary&, BracketSearchOptions*)>& next = {});

// The bracket's time limit from a stop token (0 = none).
void LimitBracket(const StopToken& stop, BracketSearchOptions* bo);

}  // namespace tausynth::synth
