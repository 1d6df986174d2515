#pragma once
// Where a gain K comes from: `--gain "k11,k12;k21,k22"` (rows separated by ';'), a design file
// (`--gain-file design.json`, its "K"), or the config's [gain] K. The first one given wins in
// that order; each is checked to be m x n and finite.

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "tausynth/contract/config.h"

namespace tausynth::contract {

/// Parse "k11,k12;k21,k22". Throws UsageError naming `option` on a malformed string.
Eigen::MatrixXd ParseGainString(const std::string& text, const std::string& option = "--gain");

/// Read "K" from a JSON file written by `tausynth design` (or any JSON object with "K").
Eigen::MatrixXd ReadGainFile(const std::string& path);

/// Resolve the gain from the options and the config; nullopt if none was given.
std::optional<Eigen::MatrixXd> ResolveGain(const std::string& gain_text, const std::string& gain_file,
                                           const Config& config);

/// As ResolveGain, but a missing gain is a UsageError.
Eigen::MatrixXd RequireGain(const std::string& gain_text, const std::string& gain_file,
                            const Config& config);

}  // namespace tausynth::contract
