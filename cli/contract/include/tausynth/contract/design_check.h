#pragma once
/// \file design_check.h
/// Re-verify stored designs from their matrices alone (`tausynth check`, Python's check): a
/// design.json or a sweep's JSON Lines, on the plant each design embeds (or the config's). For
/// every design its method's certificate is rebuilt by synth (stored_design.h) and its worst
/// margin compared with min_margin; with a config, the file must belong to it (a design's plant
/// the config's; a sweep every point of the config's grid once); with a baseline, a point that
/// lost its certificate or whose margin (or searched value) fell by more than max_margin_drop
/// fails.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tausynth/synth/stop_token.h"

namespace tausynth::contract {

/// What to check.
struct CheckRequest {
  std::string design_path;
  std::string config_path;      ///< "" = none
  double min_margin = 0.0;      ///< least acceptable certificate margin, ≥ 0
  bool validate = false;        ///< also re-validate the gain in the simulator
  double eps = 1e-7;            ///< the certificate's tolerance, in (0, 0.1]
  std::string baseline_path;    ///< "" = none
  double max_margin_drop = 0.5; ///< with a baseline: the largest relative fall, ≥ 0
  /// Checked before each design: once a stop is requested no further design is checked and the
  /// outcome is empty (no report; Python's check raises KeyboardInterrupt instead).
  synth::StopToken stop;
  /// Called after each design with kind "design", detail its place in the file, done of total.
  synth::ProgressSink progress;
};

/// The checked result of one design (or of a missing point).
struct CheckedDesign {
  nlohmann::json result;      ///< the design's entry of the report's "designs"
  bool certified = false;     ///< the certificate re-verified
  double margin = NAN;        ///< the worst certificate margin (−λ_max, scaled)
  bool failed = false;
  bool allowed = false;       ///< uncertified, and uncertified in the baseline too
  std::string type, reason;   ///< the first failure ("uncertified", "margin", "validation", "foreign", …)
  std::string name;           ///< the test case's name
  std::string key;            ///< matches the same point of a baseline
  const nlohmann::json* doc = nullptr;  ///< the design's JSON while the file is loaded (null for a missing point)
  double time_s = 0.0;                  ///< to re-verify it
  void Fail(const std::string& type, const std::string& why);
};

/// What a check found.
struct CheckOutcome {
  /// The JSON report (the envelope, "file", "kind", "designs", "passed", "failed", "allowed",
  /// "complete", "missing", "duplicated", "foreign", "baseline", "dropped_partial_line").
  nlohmann::json report;
  std::vector<CheckedDesign> designs;  ///< the file's designs, then the missing points
  bool sweep = false;
  int passed = 0, failed = 0, allowed = 0;
  bool has_grid = false;  ///< a config gave the grid
  size_t missing = 0, duplicated = 0, foreign = 0;
  long grid_points = 0;
  std::string grid_hash;
  bool dropped_partial_line = false;
  int partial_line = 0;
};

/// Runs the checks. Throws InputError naming the file, line and key for a file or a design that
/// cannot be read (a missing or malformed field, a claim its method cannot make).
CheckOutcome RunChecks(const CheckRequest& request);

}  // namespace tausynth::contract
