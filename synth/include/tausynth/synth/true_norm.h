#pragma once
/// \file true_norm.h
/// What a gain truly does on the delayed loop, from sim's exact delay margin and H∞ norm: the
/// figures that the conservatism of a certificate is measured against (the certified γ over the
/// true worst-case norm, the certified τ̄ over the delay at which the true norm reaches γ). synth
/// calls sim here; no certificate uses these figures, and sim never depends on synth.

#include <Eigen/Dense>

#include "tausynth/synth/controller.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/plant_set.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

/// The true figures of a gain K at (γ, τ̄) from sim: the exact delay margin, the max norm over
/// [0, τ̄] (sim::HinfNormOverDelays over `points` equally spaced delays, ≥ 2, the worst refined
/// between its neighbours; +∞ if the loop is unstable somewhere on [0, τ̄]), and the true limit at γ (the first delay at which the
/// norm reaches γ, by a 40-point scan up to the delay margin and bisection to 1e-7; NaN for γ ≤ 0
/// or NaN). The ratios are τ̄ / limit and γ / max norm. Throws std::invalid_argument for a plant without an
/// H∞ channel or mis-sized K.
TrueNormFigures EvaluateTrueNorm(const Plant& plant, const Eigen::MatrixXd& K, double gamma, double tau_bar_s,
                                 int points = 21);

/// The same for any controller (controller.h): the figures of its closed loop.
TrueNormFigures EvaluateTrueNorm(const Plant& plant, const Controller& controller, double gamma, double tau_bar_s,
                                 int points = 21);

/// The worst plant of a set (its vertices and interior) and its worst delay on [0, τ̄] for a
/// controller, by EvaluateTrueNorm of each plant.
WorstCase EvaluateWorstCase(const PlantSet& set, const Controller& controller, double tau_bar_s, int points = 21);

}  // namespace tausynth::synth
