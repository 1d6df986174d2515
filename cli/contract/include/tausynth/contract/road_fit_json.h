#pragma once
/// \file road_fit_json.h
/// The JSON of a road fit (`tausynth road fit`, Python's road.fit): the fitted (S_g(Ω0), n1, n2)
/// of Eq. (31) with their standard errors, the ISO 8608 class, the band, bins, residuals,
/// despiking and the Welch PSD.

#include <nlohmann/json.hpp>

#include "tausynth/roads/psd_fit.h"
#include "tausynth/roads/road_profile.h"

namespace tausynth::contract {

/// {"samples", "dx_m", "length_m", "termination", "message", "Sg0", "n1", "n2", "Omega0", "stderr",
///  "iso8608_class", "period_m", "Gd_n0_m3", "band", "bins", "residuals", "despike", "psd", "wall_s"}.
nlohmann::json RoadFitJson(const roads::RoadProfile& profile, const roads::PsdFitOptions& options,
                           const roads::PsdFitSummary& s);

}  // namespace tausynth::contract
