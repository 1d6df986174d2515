#pragma once
/// \file bracket_search.h
/// A one-dimensional certified bracket search, driven by NLopt: the largest value (for example
/// τ̄ at fixed γ) or the smallest value (γ at fixed τ̄) at which an oracle certifies a design.
///
/// The oracle is a full synthesis or analysis solve followed by the independent certificate
/// check. It returns whether the point is certified and a continuous feasibility margin (the
/// NLP's relative margin t, positive where feasible). The search keeps a bracket
/// [best_certified, not_found_beyond]: every end is a point that was actually probed. For a
/// non-convex condition (Theorem 1) a failed probe proves nothing, so the far end is "not found",
/// never "infeasible".
///
/// Algorithm kNlopt runs NLopt's COBYLA on  max x  s.t.  margin(x) >= 0  inside the bracket: in
/// one dimension its linear models of the margin make secant steps toward the boundary, which
/// needs fewer solves than bisection when the margin is smooth. Two uncertified COBYLA steps that fail to
/// halve the bracket (a margin without information beyond the edge, as a degenerate local NLP gives)
/// hand over to safeguarded bisection, which closes the bracket to the tolerance; so kNlopt costs
/// at most about two solves more than kBisection. A value already probed is never solved again.
/// Algorithm kBisection is the baseline.

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace tausynth::synth {

/// What one oracle call returns.
struct BracketProbe {
  bool certified = false;  ///< independent certificate passed at this value
  double margin = -1.0;    ///< continuous margin, > 0 where the solver found a feasible point
  /// The probe was cut short by a stop (a deadline, a cancellation): if not certified, it says
  /// nothing about the value, and the search ends with kTimeLimit without using it.
  bool interrupted = false;
};

using BracketOracle = std::function<BracketProbe(double value)>;

enum class BracketGoal { kLargest, kSmallest };
enum class BracketAlgorithm { kNlopt, kBisection };
enum class BracketTermination {
  kNotRun,
  kConverged,         ///< bracket width <= tolerance
  kNoCertifiedPoint,  ///< not even the good end of the initial range was certified
  kAllCertified,      ///< certified up to the range limit: the bracket is open
  kSolveLimit,        ///< max_solves reached before the tolerance
  kTimeLimit,         ///< time_limit_s reached (or a probe was interrupted) before the tolerance (the bracket so far is kept)
  kCancelled,         ///< stopped on request before the tolerance (the bracket so far is kept)
};
const char* ToString(BracketTermination t);
const char* ToString(BracketAlgorithm a);
bool FromString(const std::string& s, BracketAlgorithm* a);

struct BracketSearchOptions {
  /// The end of the range expected to be certified (kLargest: the low end, e.g. τ̄ = 0;
  /// kSmallest: the high end, e.g. a large γ).
  double good = 0.0;
  /// If finite: `good` is already known to be certified, with this margin (> 0), and is not
  /// probed again (a search continued from an earlier one's result).
  double good_known_margin = std::numeric_limits<double>::quiet_NaN();
  /// The end expected not to be certified. If it is certified, the range is extended
  /// geometrically (by `growth`) up to `limit`.
  double bad = 0.1;
  /// Hard limit of the extension (kLargest: an upper bound; kSmallest: a lower bound >= 0).
  double limit = 10.0;
  /// Extension factor applied to the distance from `good` when `bad` is certified.
  double growth = 2.0;
  /// Stop when |not_found_beyond − best_certified| <= abs_tol + rel_tol·|best_certified|.
  double abs_tol = 1e-4;
  double rel_tol = 0.0;
  /// Upper bound on oracle calls.
  int max_solves = 60;
  /// Wall-clock limit in s, checked between probes (a probe is not interrupted); 0 = none. ≥ 0.
  double time_limit_s = 0.0;
  BracketAlgorithm algorithm = BracketAlgorithm::kNlopt;
  /// kNlopt: COBYLA steps that fail to halve the bracket before the hand-over. >= 1.
  int poor_steps_limit = 2;

  bool IsValid(std::string* why) const;
};

struct BracketSearchSummary {
  BracketTermination termination = BracketTermination::kNotRun;
  std::string message;
  double best_certified = 0.0;     ///< valid when has_certified
  bool has_certified = false;
  double not_found_beyond = 0.0;   ///< valid when has_bound
  bool has_bound = false;
  int solves = 0;                  ///< oracle calls
  int nlopt_evaluations = 0;       ///< of which inside NLopt
  std::string nlopt_result;        ///< NLopt's return code, as a string
  double wall_s = 0.0;
  struct Probe {
    double value;
    BracketProbe result;
  };
  std::vector<Probe> probes;       ///< every oracle call, in order

  double Width() const;
  std::string BriefReport() const;
  bool IsUsable() const { return has_certified; }
};

/// Run the search. Throws std::invalid_argument for invalid options.
BracketSearchSummary BracketSearch(const BracketOracle& oracle, BracketGoal goal,
                                   const BracketSearchOptions& options);

}  // namespace tausynth::synth
