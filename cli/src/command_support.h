#pragma once
// Small pieces every subcommand uses: config loading, τ lists, progress lines, road building.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "config.h"
#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::cli {

/// LoadConfig(path), or the paper's defaults when path is empty.
Config LoadConfigOrDefault(const std::string& path);

/// Validate a list of delays in seconds (finite, >= 0); `option` names the flag in messages.
void CheckDelays(const std::vector<double>& tau_s, const std::string& option);

/// `count` evenly spaced points on [lo, hi] (count >= 2), or {lo} for count = 1.
std::vector<double> Linspace(double lo, double hi, int count);

/// A progress printer for long runs: "label: done/total" on stderr, at most every ~0.5 s, and a
/// final line. Silent when quiet.
std::function<void(int, int)> ProgressPrinter(const std::string& label, bool quiet);

/// The road of Eq. (32) from the config's [road] section (type "random").
roads::HarmonicRoadParams HarmonicRoadFromConfig(const RoadConfig& road);

/// The default data folder (the source tree's data/, baked in at build time).
std::string DataDir();

/// Format seconds as milliseconds for text output (digits decimals; more below 1 ms, for two
/// significant digits).
std::string Ms(double seconds, int digits = 2);

}  // namespace tausynth::cli
