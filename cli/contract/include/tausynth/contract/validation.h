#pragma once
// The JSON form of a gain's validation in the simulator (sim::ValidateGain, which says what
// "validated" means): the `validation` object of design, sweep and check results.

#include <nlohmann/json.hpp>

#include "tausynth/sim/gain_validation.h"

namespace tausynth::contract {

/// {delay_margin_s, margin_exceeds_tau_bar, max_hinf_norm, stable_on_grid, hinf_within_gamma,
/// bump_bounded, bump: {termination, resolved, integrator, dt_s, fastest_rate_per_s}, passed,
/// conclusive (false when every decidable criterion holds but the bump run could not resolve the
/// loop), hinf: [{tau_s, stable, norm, peak_omega_rad_s}]}; non-finite numbers are null.
nlohmann::json ValidationToJson(const sim::GainValidation& v);

}  // namespace tausynth::contract
