#pragma once
/// \file design_text.h
/// The one-line texts of a design's JSON object, shared by the command line (what `design`
/// prints) and Python (a result's repr).

#include <string>

#include <nlohmann/json.hpp>

namespace tausynth::contract {

/// One-line text summary of a design for the terminal.
std::string DesignBrief(const nlohmann::json& design);
/// "certificate margin M (solver margin raw R, relative Q)": M is certificate_margin.scaled, the
/// margin `check` recomputes and --min-margin gates on.
std::string MarginText(const nlohmann::json& design);

}  // namespace tausynth::contract
