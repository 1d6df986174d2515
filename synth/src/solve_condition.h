#pragma once
// The multi-start driver behind every entry point of design.h: balance the plant, model the
// condition (condition.h), generate starts (starts.h), solve each with the selected backend,
// certify in the original coordinates, keep the best. And the min-γ procedure on top of it.

#include <chrono>

#include "condition.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {

using DesignClock = std::chrono::steady_clock;

// Solves spec (original coordinates in spec.K_fixed) from the starts of its method. Counts are
// added to *total; the result's summary holds the totals of the call (and wall time from t0).
DesignResult SolveCondition(const Plant& plant, ConditionSpec spec, const DesignOptions& o,
                            const DesignResult* warm, DesignClock::time_point t0, DesignSummary* total);

// Min γ: a max-margin phase at a γ with a positive margin, then minimise γ² from there, then
// re-centre by max-margin solves at slightly larger γ (min_gamma.cc).
DesignResult MinGamma(const Plant& plant, ConditionSpec spec, const DesignOptions& o, const DesignResult* warm);

// Seconds left of the call's time limit (+∞ without one).
double RemainingTime(const DesignOptions& o, DesignClock::time_point t0);

// spec fields that follow from the options (parameterisation, δ, t_min).
void ApplyOptions(const DesignOptions& o, ConditionSpec* spec);

}  // namespace tausynth::synth
