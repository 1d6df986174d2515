#pragma once
// What a design's numbers do not say by themselves: a min-γ whose infimum needs unbounded gains,
// and a gain that tolerates almost no input delay. Warnings, never a change of the result.

#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/synth/design.h"

namespace tausynth::contract {

/// The warnings of a design (an array of {"code", "message"}; empty when none):
///  - "unbounded_gain_infimum" (a min-γ design): D12 has no full column rank (e.g. D12 = 0,
///    cheap control), so the control effort is not weighted in z and the infimum of γ is
///    approached only by gains that grow without bound; the returned gain is one point of that
///    sequence, and γ at the tolerance says little about the gain.
///  - "low_delay_margin": the loop's exact delay margin (validation.delay_margin_s) is below 1 %
///    of the open loop's fastest time scale 1/ρ(A) (1/‖A‖_F if A is nilpotent): the guarantee
///    breaks at a delay the actuator may well have (the quarter car's BRL optimum: 0.072 ms
///    against 1/ρ(A) ≈ 33 ms).
/// validation may be null (not validated): then only the structural warning is given.
nlohmann::json DesignWarnings(const PlantConfig& plant, const synth::DesignResult& r, bool min_gamma,
                              const nlohmann::json& validation);

/// Prints each warning to stderr as "tausynth: warning: ..." (unless quiet).
void PrintWarnings(const nlohmann::json& warnings, bool quiet);

}  // namespace tausynth::contract
