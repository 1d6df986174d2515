#pragma once
// The largest τ̄ the Bessel–Legendre hierarchy certifies for a given gain at γ: the greedy cover
// of [0, τ̄] by pieces (bessel_legendre_cover.cc), each piece's end bracketed by the search
// engine, its probes recorded in the search's run.

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "search/search_engine.h"
#include "tausynth/synth/controller.h"
#include "tausynth/synth/search.h"

namespace tausynth::synth {

// A cover's outcome.
struct CoverResult {
  BracketTermination termination = BracketTermination::kNotRun;
  std::string message;
  bool certified = false;  // the assembled cover certified
  double reach = 0.0;      // its τ̄ (valid when certified), s
  bool has_bound = false;
  double bound = 0.0;      // the first right end not certified, s
  std::optional<DesignResult> design;  // the assembled cover (certified or not)
};

// The greedy cover of K at γ, the order raised from options.design.order up to
// true_norm.max_order until the certified τ̄ is within true_norm.tau_tolerance of `target` (the
// gain's true limit; NaN: the options' order only). The best cover (furthest certified).
CoverResult CoverMaxTauBar(const Plant& plant, const Eigen::MatrixXd& K, double gamma, const SearchOptions& options,
                           double target, SearchRun* run);

// The same for a set of closed loops with one functional per piece common to all.
CoverResult CoverMaxTauBar(const std::vector<ClosedLoop>& loops, double gamma, const SearchOptions& options,
                           double target, SearchRun* run);

// The search summary of a cover: the run's probes and counts, the cover's bracket and design.
SearchSummary CoverSummary(const CoverResult& cover, const SearchRun& run);

}  // namespace tausynth::synth
