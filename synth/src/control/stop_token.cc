// StopSource and StopToken (stop_token.h).

#include "tausynth/synth/stop_token.h"

#include <cmath>

namespace tausynth::synth {

std::string ToString(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "none";
    case StopReason::kDeadline: return "deadline";
    case StopReason::kCancelled: return "cancelled";
  }
  return "none";
}

StopSource::StopSource() : flag_(std::make_shared<std::atomic<bool>>(false)) {}

StopToken StopSource::token() const {
  StopToken t;
  t.flag_ = flag_;
  return t;
}

StopToken StopToken::AfterSeconds(double seconds) { return StopToken().WithTimeLimit(seconds); }

StopToken StopToken::WithTimeLimit(double seconds) const {
  StopToken t = *this;
  if (!(seconds > 0.0) || !std::isfinite(seconds)) return t;
  const auto d = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  if (!t.has_deadline_ || d < t.deadline_) {
    t.deadline_ = d;
    t.has_deadline_ = true;
  }
  return t;
}

StopReason StopToken::reason() const {
  if (flag_ && flag_->load(std::memory_order_relaxed)) return StopReason::kCancelled;
  if (has_deadline_ && Clock::now() >= deadline_) return StopReason::kDeadline;
  return StopReason::kNone;
}

double StopToken::RemainingSeconds() const {
  if (!has_deadline_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(deadline_ - Clock::now()).count();
}

}  // namespace tausynth::synth
