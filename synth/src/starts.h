#pragma once
// Starting points of the conditions (condition.h), in balanced coordinates: from a previous
// result (warm start of a τ̄ or γ continuation), from gains (the seed gains, the BRL gain) with a
// Lyapunov shape, and seeded random ones. Every generator sizes its start by the best starting
// margin over a grid of scales: the LMIs are not homogeneous (C1ᵀ, −I, −γ²), so a start of the
// wrong size begins with a hugely negative margin.

#include <random>
#include <vector>

#include <Eigen/Dense>

#include "condition.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/plant_scaling.h"

namespace tausynth::synth {

// A seeded random symmetric positive-definite n×n matrix (eigenvalues ≳ 0.5).
Eigen::MatrixXd RandomSpd(int n, std::mt19937_64* rng);

// A Theorem 1 / fixed-gain start from a gain K (balanced) with the Lyapunov shape P_in (empty:
// the closed-loop Lyapunov solution, else I), scaled for the best starting margin of `cond`.
Start Theorem1Start(const Condition& cond, const Eigen::MatrixXd& K, const Eigen::MatrixXd& P_in,
                    const std::string& label);

// The start a previous result (original coordinates, any method) gives for `cond`; false if
// it has none (wrong sizes, no matrices).
bool StartFromResult(const DesignResult& r, const PlantScaling& sc, const Condition& cond, Start* s);

// The cheap Theorem 1 / fixed-gain starts: the warm start (may be null), then, for Theorem 1
// the seed gains of the options; for the fixed gain the Lyapunov start and the random ones.
std::vector<Start> EarlyTheorem1Starts(const Condition& cond, const PlantScaling& sc,
                                       const DesignOptions& o, const DesignResult* warm);
// The Theorem 1 starts spent only when the early ones fail: the BRL gain (balanced; empty if
// there is none) and the random starts (perturbations of the BRL gain when there is one).
std::vector<Start> LateTheorem1Starts(const Condition& cond, const DesignOptions& o,
                                      const Eigen::MatrixXd& brl_gain);

// BRL starts: the warm start, L = c I with V = 0, and the random ones.
std::vector<Start> BrlStarts(const Condition& cond, const PlantScaling& sc, const DesignOptions& o,
                             const DesignResult* warm);

}  // namespace tausynth::synth
