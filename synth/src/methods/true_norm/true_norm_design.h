#pragma once
// The bessel_legendre design with K free: a gain search on the true delayed-loop norm
// (true_norm_search.h) paired with the Bessel–Legendre certificate of the gain it finds
// (bessel_legendre_analysis.h, bessel_legendre_cover.h). Every backend solve of the call (the
// starts' BRL and Theorem 1 designs, the certificate's pieces) is counted in its summary.

#include <vector>

#include "methods/true_norm/true_norm_search.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// The starts of the search at (γ, τ̄) (γ ≤ 0: at the delay-free optimum's 1.5 γ): the BRL gain,
// options.seed_gains, and with options.true_norm.theorem1_start the best Theorem 1 design (at
// τ̄: the min-γ design if γ ≤ 0, else the design of the max-τ̄ search at γ). The solves spent
// are added to *spent.
std::vector<TrueNormStart> TrueNormStarts(const Plant& plant, double gamma, double tau_bar_s, const DesignOptions& o,
                                          const StopToken& stop, DesignSummary* spent);
std::vector<TrueNormStart> StateFeedbackStarts(const Plant& plant, double gamma, double tau_bar_s,
                                               const DesignOptions& o, const StopToken& stop, DesignSummary* spent);

// The design at (γ, τ̄): K = argmin J at τ̄, certified at γ by the hierarchy (the order raised up
// to max_order while not certified). result.true_norm holds the gain's figures.
DesignResult DesignTrueNorm(const Plant& plant, double gamma, double tau_bar_s, const DesignOptions& o,
                            const StopToken& stop);

// The min-γ design at τ̄: K = argmin J at τ̄, then the smallest γ the hierarchy certifies for it,
// the order raised up to max_order until it is within gamma_tolerance of J(K). starts (may be
// null): the gain search's starts instead of TrueNormStarts (e.g. the gain of the previous point
// of a frontier).
DesignResult DesignTrueNormMinGamma(const Plant& plant, double tau_bar_s, const DesignOptions& o,
                                    const StopToken& stop, const std::vector<TrueNormStart>* starts = nullptr);

// The largest τ̄ at γ with K free: J*(τ̄) = min over K of the true worst-case norm on [0, τ̄]
// grows with τ̄; the largest τ̄ with J*(τ̄) ≤ γ (1 − gamma_tolerance) is bracketed and closed by
// regula falsi on log(J*/γ), each probe's gain search warm-started from the last gain that met
// it; the gain at the good end is then certified by the greedy cover, the order raised until the
// certified τ̄ is within tau_tolerance of that gain's true limit. Every probe in one run.
SearchSummary TrueNormMaxTauBar(const Plant& plant, double gamma, const SearchOptions& o, const StopToken& stop);

// The same for a problem (a plant set, output feedback, structure masks): the gain search over
// the controller's parameters on the worst plant of the set, the certificate with one functional
// common to the set's vertices (plant_set.h); result.controller, worst_case and set_claim set.
DesignResult DesignTrueNorm(const Problem& problem, double gamma, double tau_bar_s, const DesignOptions& o,
                            const StopToken& stop);
DesignResult DesignTrueNormMinGamma(const Problem& problem, double tau_bar_s, const DesignOptions& o,
                                    const StopToken& stop, const std::vector<TrueNormStart>* starts = nullptr);
SearchSummary TrueNormMaxTauBar(const Problem& problem, double gamma, const SearchOptions& o, const StopToken& stop);

}  // namespace tausynth::synth
