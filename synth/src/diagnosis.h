#pragma once
// The result of an entry point that Diagnose (design.h) stops before any solve.

#include <optional>
#include <string>

#include "tausynth/synth/design.h"

namespace tausynth::synth {

/// An uncertified result of `method` at (γ, τ̄) carrying Diagnose(problem, given) when that is not
/// empty (no solve run: termination kNotRun, no solves); nullopt when the plant allows a design.
std::optional<DesignResult> Diagnosed(const Problem& problem, const std::string& method, double gamma,
                                      double tau_bar_s, const DesignOptions& options, const Controller* given);

}  // namespace tausynth::synth
