#pragma once
/// \file search.h
/// The outer searches over certified designs, for any registered method (design.h,
/// MethodNames()): the largest τ̄ certified at fixed γ, the smallest γ at fixed τ̄, and the
/// frontier γ_min(τ̄). One search engine runs them all: each probe is a design (or, with a fixed
/// gain, a certificate of that gain) followed by the independent certificate; NLopt drives the
/// bracket (bracket_search.h); a method supplies how it certifies a probe (the Bessel–Legendre
/// hierarchy extends its cover of pieces). They return typed summaries; turning them into JSON or
/// text is the caller's business.
///
/// How the searches spend solves (SearchAlgorithm kNlopt): once a certified design exists, each
/// probe is warm-started from the nearest certified design alone (a continuation in τ̄ or γ); the
/// full multi-start of DesignOptions (seed gains, BRL gain, random starts) is spent on the first
/// probes and on the far end of each converged bracket ("rounds": if that far end certifies, the
/// search continues beyond it). kBisection is the baseline: every probe an independent design
/// with the full multi-start, as a loop over `design` would be.
///
/// Brackets. Every end is a probed point: best_certified passed the certificate;
/// not_found_beyond did not. With K free Theorem 1 is non-convex and the solver local, so that
/// end is "not found", never "infeasible"; with a fixed gain the condition is an LMI and the
/// bracket is a true one for that gain.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/bracket_search.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {

/// What a search looks for.
enum class SearchQuantity {
  kTauBar,  ///< "tau_bar": the largest certified τ̄ at fixed γ
  kGamma,   ///< "gamma": the smallest certified γ at fixed τ̄
};
std::string ToString(SearchQuantity q);

/// One probe of a search.
struct SearchProbe {
  double value = 0.0;       ///< τ̄ in s, or γ
  bool certified = false;   ///< the independent certificate passed at this value
  double margin = -1.0;     ///< the margin the search steers by (the relative margin, −1 if none)
  int solves = 0;           ///< backend solves of this probe
  int newton_steps = 0;     ///< barrier Newton steps of this probe
  double wall_s = 0.0;
  std::string kind;         ///< "warm" (continuation), "full" (multi-start), "cold" (baseline)
};

/// Options of the searches.
struct SearchOptions {
  /// Options of every probe's design (its multi-start is the "full" probe's).
  DesignOptions design;
  /// The method: "theorem1" (the paper's, default) or "bessel_legendre" (the hierarchy of order
  /// design.order over design.pieces pieces; with K free, the gain is found on the true norm
  /// first, true_norm.h, and each result carries its true-norm figures).
  std::string method = "theorem1";
  /// Set: certify this gain (m×n) instead of designing K, by the method's certificate for a
  /// given gain (MethodInfo::given_gain_method: Theorem 1's (27), (19), or the hierarchy).
  std::optional<Eigen::MatrixXd> fixed_gain;
  /// Set: certify this controller of any type (controller.h) instead of designing one (for
  /// methods that take it: bessel_legendre). Not together with fixed_gain.
  std::optional<Controller> fixed_controller;
  BracketAlgorithm algorithm = BracketAlgorithm::kNlopt;
  /// τ̄ search: stop when the bracket is this narrow, s. > 0.
  double tau_tolerance_s = 1e-4;
  /// τ̄ search: the first probes, s (expected certified, expected not); 0 < good < bad ≤ limit.
  double tau_bar_good_s = 1e-3;
  double tau_bar_bad_s = 0.1;
  /// τ̄ search: the range is extended geometrically up to this, s; beyond it the result is
  /// all_certified (an open bracket).
  double tau_bar_limit_s = 10.0;
  /// γ search: stop when the bracket is this narrow relative to γ. > 0.
  double gamma_relative_tolerance = 1e-3;
  /// kNlopt: full multi-start probes at the far end of a converged bracket (0 = none). ≥ 0.
  int improvement_rounds = 3;
  /// Wall-clock limit of the whole search in s, checked in every backend iteration: each probe
  /// gets what is left, and a probe the limit cuts short is not counted as "not certified". The
  /// search then ends with termination time_limit and the bracket so far (best certified point
  /// included), never converged; 0 = none. ≥ 0. (design.time_limit_s must be 0: the search's
  /// limit is the one limit.)
  double time_limit_s = 0.0;
  /// Cancellation (and a deadline of its own) for the whole search; the search then ends with
  /// termination cancelled (or time_limit) and the bracket so far.
  StopToken stop;
  /// Called after every probe (progress, logs). May be empty.
  std::function<void(const SearchProbe&)> on_probe;

  /// Names the first invalid field.
  bool IsValid(std::string* why) const;
};

/// What a max-τ̄ or min-γ search did.
struct SearchSummary {
  SearchQuantity quantity = SearchQuantity::kTauBar;
  /// The method that certified the probes: "theorem1", "fixed_gain" (Theorem 1 with a fixed
  /// gain) or "bessel_legendre".
  std::string condition = "theorem1";
  BracketAlgorithm algorithm = BracketAlgorithm::kNlopt;
  BracketTermination termination = BracketTermination::kNotRun;
  std::string message;
  /// γ of a τ̄ search, τ̄ (s) of a γ search.
  double fixed_value = 0.0;
  bool has_certified = false;
  double best_certified = 0.0;    ///< valid when has_certified
  bool has_bound = false;
  double not_found_beyond = 0.0;  ///< valid when has_bound
  std::vector<SearchProbe> probes;  ///< every probe, in order
  int solves = 0;                 ///< backend solves over every probe (and the estimate)
  long newton_steps = 0;          ///< barrier Newton steps over every probe
  std::string nlopt_result;       ///< NLopt's return code of the last bracket
  double wall_s = 0.0;
  /// The best certified design (at best_certified).
  std::optional<DesignResult> design;
  /// γ search: the min-γ solve (γ² as a variable) that gives the first estimate.
  std::optional<DesignResult> estimate;

  /// |not_found_beyond − best_certified|, NaN unless both ends exist.
  double Width() const;
  int probe_count() const { return static_cast<int>(probes.size()); }
  /// A certified design was found.
  bool IsUsable() const { return has_certified; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

/// The largest τ̄ certified at γ (> 0; ignored for a pure-stability plant). Throws
/// std::invalid_argument for an invalid plant, options or γ.
SearchSummary SearchMaxTauBar(const Plant& plant, double gamma, const SearchOptions& options);

/// The smallest γ certified at τ̄ (≥ 0 s; τ̄ = 0 is the frontier's own point: the delay-free
/// optimum of the method's delay-free counterpart, or a given gain's certificate at 1 µs, one
/// convex solve and one probe "delay_free"). Throws std::invalid_argument as above, and for a plant
/// without an H∞ channel.
SearchSummary SearchMinGamma(const Plant& plant, double tau_bar_s, const SearchOptions& options);

/// The same for a Problem (design.h: a plant set, output feedback, structure masks), for methods
/// that take it.
SearchSummary SearchMaxTauBar(const Problem& problem, double gamma, const SearchOptions& options);
SearchSummary SearchMinGamma(const Problem& problem, double tau_bar_s, const SearchOptions& options);

/// One point of the frontier.
struct FrontierPoint {
  double tau_bar_s = 0.0;
  DesignResult design;  ///< the min-γ design at tau_bar_s (the BRL at τ̄ = 0)
};

/// γ_min(τ̄) over a list of τ̄.
struct FrontierSummary {
  std::string condition = "theorem1";  ///< the method of the points (search options' method, or its given-gain method)
  std::vector<FrontierPoint> points;
  int certified_points = 0;
  int solves = 0;
  double wall_s = 0.0;
  bool time_limit = false;  ///< stopped by SearchOptions::time_limit_s (or its stop) before the last point
  std::string BriefReport() const;
};

/// The frontier at each τ̄ of tau_bars_s (SearchOptions::time_limit_s bounds the whole frontier:
/// points not reached are left out and `time_limit` is set) (≥ 0 s; τ̄ = 0 is the delay-free optimum, the BRL, since
/// Theorem 1 at τ̄ → 0 differs: ../shared/paper/NOTES.md item 10). Each point continues from the
/// last certified one; an uncertified min-γ point is backed off in γ a little (up to 3 times).
/// progress(done, total) after every point (may be empty). Throws std::invalid_argument for an
/// empty list, a repeated or negative τ̄, or a plant without an H∞ channel.
FrontierSummary Frontier(const Plant& plant, const std::vector<double>& tau_bars_s, const SearchOptions& options,
                         const std::function<void(int, int)>& progress = {});

}  // namespace tausynth::synth
