// Progress of long work on stderr (progress_reporter.h).

#include "progress_reporter.h"

#include <unistd.h>

#include <algorithm>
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
    if (e.kind == "stage" && !solved_) solved_ = std::chrono::steady_clock::now();
    if (e.kind == "iteration") {
      iteration_ = e.detail;
    } else {
      stage_ = e.detail;
      iteration_.clear();
    }
    if (std::isfinite(e.best) && !e.best_name.empty()) {
      auto it = std::find_if(best_.begin(), best_.end(), [&](const auto& b) { return b.first == e.best_name; });
      if (it == best_.end()) best_.emplace_back(e.best_name, e.best);
      else it->second = e.best;
    }
  };
}

void ProgressReporter::Stage(const std::string& what) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!solved_) solved_ = std::chrono::steady_clock::now();
  stage_ = what;
  iteration_.clear();
}

std::string ProgressReporter::Line() {
  const auto now = std::chrono::steady_clock::now();
  const double el = std::chrono::duration<double>((solved_ ? *solved_ : now) - t0_).count();
  char head[160];
  std::snprintf(head, sizeof head, "%s: %d solves", label_.c_str(), solves_.load());
  std::string s = head;
  if (probes_.load() > 0) s += ", " + std::to_string(probes_.load()) + " probes";
  char t[96];
  if (solved_)
    std::snprintf(t, sizeof t, ", %.1f s, then %.1f s checking the result", el,
                  std::chrono::duration<double>(now - *solved_).count());
  else
    std::snprintf(t, sizeof t, ", %.1f s", el);
  s += t;
  for (const auto& [name, value] : best_) {
    char b[96];
    std::snprintf(b, sizeof b, "; best %s so far %.6g%s", name.c_str(), value, name == "certified tau_bar" ? " s" : "");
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
