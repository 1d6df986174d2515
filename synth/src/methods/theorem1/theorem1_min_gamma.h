#pragma once
// Theorem 1's min γ (theorem1_min_gamma.cc): the bilinear min-γ search of the multi-start driver
// (lmi_min_gamma.cc), from the delay-free optimum's gains too, continued from 10 τ̄ at small τ̄.

#include "methods/lmi_driver.h"

namespace tausynth::synth {

// The smallest certified γ of Theorem 1 at τ̄ > 0 (warm may be null).
DesignResult Theorem1MinGamma(const Plant& plant, double tau_bar_s, const DesignOptions& o, const DesignResult* warm,
                              const StopToken& stop);

}  // namespace tausynth::synth
