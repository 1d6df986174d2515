#pragma once
// Starting points of Theorem 1 (K free, or K given: the fixed-gain analysis), in balanced
// coordinates: from a previous result (warm start of a τ̄ or γ continuation), from gains (the
// seed gains, the BRL gain) with a Lyapunov shape, and seeded random ones. Every generator sizes
// its start by the best starting margin over a grid of scales: the LMIs are not homogeneous
// (C1ᵀ, −I, −γ²), so a start of the wrong size begins with a hugely negative margin.

#include <random>
#include <vector>

#include <Eigen/Dense>

#include "methods/lmi_condition.h"
#include "modelling/plant_scaling.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {

// A seeded random symmetric positive-definite n×n matrix (eigenvalues ≳ 0.5).
Eigen::MatrixXd RandomSpd(int n, std::mt19937_64* rng);

// A Theorem 1 / fixed-gain start from a gain K (balanced) with the Lyapunov shape P_in (empty:
// the closed-loop Lyapunov solution, else I), scaled for the best starting margin of `cond`.
Start Theorem1Start(const LmiCondition& cond, const Eigen::MatrixXd& K, const Eigen::MatrixXd& P_in,
                    const std::string& label);

// The Theorem 1 start a previous result (original coordinates, any method) gives for `cond`;
// false if it has none (wrong sizes, no matrices).
bool Theorem1StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond, Start* s);

// The cheap Theorem 1 starts (K free): the warm start (may be null), then the seed gains.
std::vector<Start> EarlyTheorem1Starts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                       const DesignResult* warm);
// The fixed-gain starts: the warm start, the gain's Lyapunov start, the random ones.
std::vector<Start> FixedGainStarts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                   const DesignResult* warm);
// The Theorem 1 starts spent only when the early ones fail: the BRL gain (balanced; empty if
// there is none) and the random starts (perturbations of the BRL gain when there is one).
std::vector<Start> LateTheorem1Starts(const LmiCondition& cond, const DesignOptions& o, const Eigen::MatrixXd& brl_gain);

}  // namespace tausynth::synth
