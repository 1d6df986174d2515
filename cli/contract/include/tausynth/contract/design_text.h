#pragma once
/// \file design_text.h
/// The one-line texts of a design's (and a search's) JSON object, shared by the command line (what `design`
/// prints) and Python (a result's repr).

#include <string>

#include <nlohmann/json.hpp>

namespace tausynth::contract {

/// One-line text summary of a design for the terminal.
std::string DesignBrief(const nlohmann::json& design);
/// "certificate margin M (solver margin raw R, relative Q)": M is certificate_margin.scaled, the
/// margin `check` recomputes and --min-margin gates on.
std::string MarginText(const nlohmann::json& design);
/// The first line of a search's text: "largest tau_bar (theorem1, nlopt): best certified …, not
/// found beyond …; converged, N probes, M NLP solves, T s" (or "smallest gamma …"), or for a
/// frontier "gamma_min(tau_bar) (theorem1): C of P points certified, M solves, T s".
std::string SearchBrief(const nlohmann::json& search);

}  // namespace tausynth::contract
