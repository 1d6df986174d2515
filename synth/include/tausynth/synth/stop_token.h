#pragma once
/// \file stop_token.h
/// Cooperative stopping and progress of long work, shared by every entry point of synth (design,
/// the searches, the frontier) and checked inside the backends' iterations (each Newton step of
/// the barrier method, each Ipopt iteration through its intermediate callback), so that a
/// deadline or a cancellation ends a solve within one iteration, not at the end of a call.
///
///  - StopSource is the owner's side: RequestStop() (from a Ctrl-C handler, another thread or
///    Python) marks every token made from it. It is a lock-free atomic store, safe in a signal
///    handler.
///  - StopToken is what the work sees: StopRequested() is true once its source asked or its
///    deadline passed. A token is copied into nested calls; WithTimeLimit() narrows the deadline
///    (never widens it), so a probe of a search gets what is left of the search's time.
///
/// A stopped call is not an error: it returns the best point so far with termination
/// kTimeLimit (deadline) or kUserStop (cancellation), never kConverged.

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <string>

namespace tausynth::synth {

/// Why a token says stop.
enum class StopReason {
  kNone,       ///< not stopped
  kDeadline,   ///< the deadline passed
  kCancelled,  ///< the source requested the stop
};
std::string ToString(StopReason r);

class StopToken;

/// The owner's side of a stop: makes tokens and can cancel them all.
class StopSource {
 public:
  StopSource();
  /// Marks every token of this source. Thread- and async-signal-safe.
  void RequestStop() const { flag_->store(true, std::memory_order_relaxed); }
  bool stop_requested() const { return flag_->load(std::memory_order_relaxed); }
  /// A token of this source without a deadline.
  StopToken token() const;

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// The working side: asks whether to stop. Default-constructed: never stops.
class StopToken {
 public:
  using Clock = std::chrono::steady_clock;

  StopToken() = default;
  /// A token that stops `seconds` from now (seconds > 0), with no source.
  static StopToken AfterSeconds(double seconds);

  /// This token with a deadline at most `seconds` from now: the earlier of its own deadline and
  /// now + seconds. seconds <= 0 or +inf: the token unchanged.
  StopToken WithTimeLimit(double seconds) const;

  /// True once the source requested a stop or the deadline passed.
  bool StopRequested() const { return reason() != StopReason::kNone; }
  StopReason reason() const;
  /// Seconds to the deadline (+inf without one; may be negative once passed).
  double RemainingSeconds() const;
  bool has_deadline() const { return has_deadline_; }

 private:
  friend class StopSource;
  std::shared_ptr<const std::atomic<bool>> flag_;
  bool has_deadline_ = false;
  Clock::time_point deadline_{};
};

/// One progress event of long work. Events are emitted at natural points (a backend solve
/// finished, a start, a probe, a piece, a local solve of the gain search) and may be frequent:
/// a front end throttles what it prints.
struct ProgressEvent {
  /// What kind of event: "solve" (one backend solve finished: exactly one per solve counted in
  /// the summaries' `solves`), "iteration" (inside a long backend solve), "start", "probe",
  /// "piece", "gain_search", "point" (a frontier point).
  std::string kind;
  /// What runs, for people: "tau_bar = 44.1 ms, start brl", "piece 2 [40, 60] ms, order 3".
  std::string detail;
  /// Counts of the current stage where known (done of total; total 0 = unknown).
  int done = 0;
  int total = 0;
  /// Whether the event's unit of work was certified (kind "start", "probe", "point").
  bool certified = false;
  /// The best value so far where the work knows one, else NaN, and what it is (best_name):
  /// "certified tau_bar" (s) or "certified gamma" (a search's probes), "true norm" (the
  /// true-norm gain search's worst-case norm of its best gain, not a certificate).
  double best = std::numeric_limits<double>::quiet_NaN();
  std::string best_name;
  /// Seconds since the event's call started.
  double elapsed_s = 0.0;
};

/// Receives progress events (may be empty). Called on the thread doing the work.
using ProgressSink = std::function<void(const ProgressEvent&)>;

}  // namespace tausynth::synth
