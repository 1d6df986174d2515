// Progress of long work on stderr (progress_reporter.h).

#include "progress_reporter.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace tausynth::cli {

ProgressReporter::ProgressReporter(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0) {
  if (!quiet_) heartbeat_ = std::thread([this] { Beat(); });
}

// Destroyed without Finish (bad input or an error unwinding the command): the heartbeat ends and
// nothing more is printed, so that an error is the only output.
ProgressReporter::~ProgressReporter() { Stop(false); }

synth::ProgressSink ProgressReporter::Sink() {
  return [this](const synth::ProgressEvent& e) {
    if (e.kind == "solve") ++solves_;
    if (e.kind == "probe") ++probes_;
    std::lock_guard<std::mutex> lock(mu_);
    if (e.kind == "iteration") {
      iteration_ = e.detail;
    } else {
      stage_ = e.detail;
      iteration_.clear();
    }
    if (std::isfinite(e.best)) best_ = e.best;
  };
}

std::string ProgressReporter::Line() {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  char head[160];
  std::snprintf(head, sizeof head, "%s: %d solves", label_.c_str(), solves_.load());
  std::string s = head;
  if (probes_.load() > 0) s += ", " + std::to_string(probes_.load()) + " probes";
  char t[48];
  std::snprintf(t, sizeof t, ", %.1f s", el);
  s += t;
  if (std::isfinite(best_)) {
    char b[64];
    std::snprintf(b, sizeof b, "; best certified so far %.6g", best_);
    s += b;
  }
  if (!stage_.empty()) s += "; last: " + stage_;
  if (!iteration_.empty()) s += " (" + iteration_ + ")";
  return s;
}

void ProgressReporter::Beat() {
  // On a terminal every 0.5 s, in a log every 5 s (a CI log stays readable, and is never silent
  // longer than that).
  const auto every = std::chrono::milliseconds(tty_ ? 500 : 5000);
  std::unique_lock<std::mutex> lock(mu_);
  while (!cv_.wait_for(lock, every, [this] { return done_; })) {
    const std::string line = Line();
    std::fprintf(stderr, tty_ ? "\r\033[K%s" : "%s\n", line.c_str());
    std::fflush(stderr);
  }
}

void ProgressReporter::Finish() { Stop(true); }

void ProgressReporter::Stop(bool final_line) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (done_) return;
    done_ = true;
  }
  cv_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
  if (quiet_ || !final_line) return;
  std::lock_guard<std::mutex> lock(mu_);
  stage_.clear();
  iteration_.clear();
  const std::string line = Line();
  std::fprintf(stderr, tty_ ? "\r\033[K%s\n" : "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace tausynth::cli
