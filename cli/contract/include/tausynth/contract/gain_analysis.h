#pragma once
/// \file gain_analysis.h
/// What a given gain does under delay (`tausynth analyze`, Python's analyze): the exact delay
/// margin and the stable intervals of τ (crossing analysis, cross-checked with the rightmost
/// characteristic roots), the closed-loop poles at τ = 0, and the true H∞ norm of the delayed
/// loop at each τ (sim's one norm routine).

#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"

namespace tausynth::contract {

struct GainAnalysisRequest {
  /// Delays (s) of the norms; empty: `points` evenly spaced on [0, the delay margin) (or on
  /// [0, tau_max] for a loop stable at every delay).
  std::vector<double> tau_s;
  /// Range [0, tau_max] of the stable intervals, s; 0 = max(1 s, 2 x the margin, the largest τ).
  double tau_max_s = 0.0;
  int points = 11;
  /// The loop's plant and performance outputs when they are not the config's: a dynamic output
  /// feedback is state feedback K on the plant augmented with the controller's state (x, x_c).
  const sim::DelayedPlant* plant = nullptr;
  const sim::PlantOutputs* performance = nullptr;
};

/// {"K", "tau_max_s", "delay_margin_s", "stable_at_zero", "stable_intervals_s",
///  "unstable_roots_at_zero", "zero_frequency_root", "crossings", "margin_summary",
///  "closed_loop_poles_at_zero", "open_loop_poles", "roots_check", "hinf": [{tau_s, stable, norm,
///  peak_omega_rad_s}]}. The request's values are used as given (the caller checks them).
nlohmann::json AnalyzeGainJson(const Config& config, const Eigen::MatrixXd& K, const GainAnalysisRequest& request);

}  // namespace tausynth::contract
