#pragma once
/// \file validation_policy.h
/// What a validation in the simulator and the gain's true figures say about a design, as the
/// file contract states them: the `validation` object, the policy that a certified design
/// failing validation is a bug (reported loudly), and the conservatism figures (the certified
/// γ over the true worst-case norm, the certified τ̄ over the delay where the true norm reaches
/// γ, τ̄ over the exact delay margin).

#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/sim/gain_validation.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::contract {

/// Validate a design in sim and attach `validation`; returns false when a certified design fails
/// validation (a bug: printed loudly on stderr). A validation whose bump run could not resolve
/// the loop while every other criterion holds is inconclusive, not a failure (a note on stderr).
/// Under a stop token with a deadline (a command's --time-limit) the bump run gets the time that
/// is left, at least 0.5 s; one stopped by it is inconclusive too.
bool AttachValidation(const Config& config, const synth::DesignResult& r, nlohmann::json* j,
                      sim::GainValidation* out = nullptr, const synth::StopToken& stop = {});

/// Certify a given gain (analyze --certify, Python's certify): synth::Certify by `method`
/// ("theorem1" = Theorem 1 with K fixed, or "bessel_legendre", with settings.order / pieces) at
/// (tau_bar > 0, gamma > 0); adds "certified", "margin", "certify" to *j. Returns the exit code
/// (0 certified, 1 not). Throws UsageError for a bad argument.
/// `stop` and `progress` go to the certificate's solves (synth::DesignOptions).
int CertifyGainJson(const Config& config, const Eigen::MatrixXd& K, double tau_bar_s, double gamma,
                    nlohmann::json* j, const std::string& method = "theorem1", const SolverSettings& settings = {},
                    const synth::StopToken& stop = {}, const synth::ProgressSink& progress = {});

/// The conservatism of a result against the gain's true figures (sim's exact norm, through
/// synth::EvaluateTrueNorm): {"true_max_hinf_norm", "true_tau_limit_s" (where the norm reaches
/// γ), "delay_margin_s", "tau_bar_over_true_limit", "gamma_over_true_norm"}; null without an H∞
/// channel or a gain. Past the deadline of `stop` (a command's --time-limit) the scan for where
/// the norm reaches γ is left out: true_tau_limit_s and tau_bar_over_true_limit are null.
/// `figures` (may be null) receives the figures the JSON was made from.
nlohmann::json TrueNormJson(const Config& config, const synth::DesignResult& r, const synth::StopToken& stop = {},
                            synth::TrueNormFigures* figures = nullptr);

/// The conservatism of a validated design's JSON against its validation: {"delay_margin_s",
/// "max_true_hinf_norm", "tau_bar_over_delay_margin", "gamma_over_true_norm"}; null without a
/// validation.
nlohmann::json DelayMarginConservatism(const nlohmann::json& design);

}  // namespace tausynth::contract
