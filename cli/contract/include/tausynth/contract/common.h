#pragma once
/// \file common.h
/// Small pieces every front end uses: the config or the paper's defaults, delay lists, evenly
/// spaced values, the road of Eq. (32) from a config, the data folder, milliseconds for text.

#include <string>
#include <vector>

#include "tausynth/contract/config.h"
#include "tausynth/roads/harmonic_road.h"

namespace tausynth::contract {

/// LoadConfig(path), or the paper's defaults when path is empty.
Config LoadConfigOrDefault(const std::string& path);
/// InputError naming the file, line and key for a [design] key that only `design` uses
/// (min_margin) in a config given to `command`.
void RefuseDesignOnlyKeys(const Config& config, const std::string& command);
/// Validate a list of delays in seconds (finite, >= 0); `option` names the flag in messages.
void CheckDelays(const std::vector<double>& tau_s, const std::string& option);
/// `count` evenly spaced points on [lo, hi] (count >= 2), or {lo} for count = 1.
std::vector<double> Linspace(double lo, double hi, int count);
/// The road of Eq. (32) from the config's [road] section (type "random").
roads::HarmonicRoadParams HarmonicRoadFromConfig(const RoadConfig& road);
/// The default data folder (the source tree's data/, baked in at build time).
std::string DataDir();
/// Format seconds as milliseconds for text output (digits decimals; more below 1 ms, for two
/// significant digits).
std::string Ms(double seconds, int digits = 2);
/// A number for text output with 4 significant digits (%.4g).
std::string FormatNumber(double v);

}  // namespace tausynth::contract
