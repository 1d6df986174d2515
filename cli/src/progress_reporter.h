#pragma once
// Progress of long work on stderr (design, search, analyze --certify): the library's progress
// events (synth/stop_token.h) update what runs and the counts, and a heartbeat prints them at
// least every 5 s whatever the work is doing: on a terminal one line redrawn in place (\r), in a
// log plain lines. Its solve count is the number of "solve" events, which is the summary's
// `solves` by construction, so the last line agrees with the result.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tausynth/synth/stop_token.h"

namespace tausynth::cli {

class ProgressReporter {
 public:
  // label: "design", "search", …; quiet: prints nothing (the sink still counts).
  ProgressReporter(std::string label, bool quiet);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // The sink to hand to DesignOptions::progress. Thread-safe.
  synth::ProgressSink Sink();
  // Stops the heartbeat and prints the last line ("design: 62 solves, 14.1 s"), unless quiet.
  void Finish();
  int solves() const { return solves_.load(); }
  // What runs now when no solver event says it (e.g. "validating the gain"), shown by the
  // heartbeat until the next event.
  // The first stage (or an event of kind "stage") ends the solving: the last line then gives the
  // solving time, which the result's wall time reports, and the stage's time beside it.
  void Stage(const std::string& what);

 private:
  void Beat();
  /// Ends the heartbeat; with `final_line`, prints the last line (the call's counts).
  void Stop(bool final_line);
  std::string Line();

  std::string label_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> solved_;  // when the first stage began
  std::atomic<int> solves_{0}, probes_{0};
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_ = false;
  std::string stage_, iteration_;  // the latest non-iteration event, and the latest iteration
  // The latest best value of each kind (synth::ProgressEvent::best_name), printed by name: a
  // bessel_legendre design's inner τ̄ cover and its outer γ are different quantities.
  std::vector<std::pair<std::string, double>> best_;
  std::thread heartbeat_;
};

}  // namespace tausynth::cli
