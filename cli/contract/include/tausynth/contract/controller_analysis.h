#pragma once
/// \file controller_analysis.h
/// What a given controller of [controller] does (`tausynth analyze`, Python's analyze and
/// certify): the loop it closes (a dynamic output feedback is state feedback on the plant
/// augmented with its state, controller.h), that loop's gain analysis, its worst case over the
/// plant set of [robust], and its certificate over the set.

#include <string>

#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/contract/gain_analysis.h"
#include "tausynth/synth/controller.h"
#include "tausynth/synth/design.h"

namespace tausynth::contract {

/// AnalyzeGainJson of the controller's closed loop (K = F C2 for a static output feedback, the
/// augmented loop's gain for a dynamic one), with "controller" when the config has [controller]
/// or [robust], and with [robust] "worst_case" {plant, plant_index, tau_s, norm, tau_bar_s} over
/// [0, worst_case_tau_bar_s] and "robust" {description}. The request's plant and performance are
/// set here. Throws InputError at design.tau_bar when [robust] is given and the bound is not > 0.
nlohmann::json AnalyzeControllerJson(const Config& config, const synth::Controller& controller,
                                     GainAnalysisRequest request, double worst_case_tau_bar_s);

/// The certificate of a given controller over the config's problem (ProblemOf: its plant set and
/// controller spec) by `method` at (gamma, tau_bar): the design's JSON object with the problem's
/// objects (AttachProblem). *certified: the verdict.
nlohmann::json CertifyControllerJson(const Config& config, const std::string& method, const synth::Controller& controller,
                                     double gamma, double tau_bar_s, const synth::DesignOptions& options, bool* certified);

}  // namespace tausynth::contract
