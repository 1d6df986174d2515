#pragma once
/// \file problem_results.h
/// The results of a design for a controller of [controller] over the plant set of [robust]: the
/// certificate over cells of the box (each cell with its own common functional), the design
/// file's `controller`, `robust`, `worst_case` and `cells` objects, and their text.

#include <string>

#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/synth/design.h"

namespace tausynth::contract {

/// The controller of `design` certified cell by cell over the [robust] box (CellCount(config)
/// cells): at γ (min_gamma false) or the smallest γ per cell (min_gamma true; the set's γ is the
/// largest, and a certificate at γ_c ≤ γ holds at γ). The result is certified when every cell is;
/// its checks are the cells' ("cell<c>." prefixed), *cells_json one object per cell with its
/// vertices, γ, order, breakpoints and certificate matrices (what `check` re-verifies).
synth::DesignResult CertifyCells(const Config& config, const std::string& method, const synth::DesignResult& design,
                                 bool min_gamma, double gamma, double tau_bar_s, const synth::DesignOptions& options,
                                 nlohmann::json* cells_json);

/// The min-γ design over the [robust] box of intervals at τ̄ (bessel_legendre): the controller
/// designed on the true norm at τ̄ × 1.0, 1.1, 1.2 (and further by 0.1 × τ̄, up to 1.5 × τ̄, while
/// the largest one wins), each certified at τ̄ by the cells' ladder of CertifyCells, the ladders
/// run best first (the smallest γ of any candidate next); the smallest certified γ is kept. The
/// result is at τ̄ (its true figures and worst case too); *gain_design says at which τ̄ the kept
/// gain was designed and what each candidate reached {design_tau_bar_s, rule, candidates}.
synth::DesignResult DesignMinGammaOverCells(const Config& config, const std::string& method, double tau_bar_s,
                                            const synth::DesignOptions& options, nlohmann::json* cells_json,
                                            nlohmann::json* gain_design);

/// Adds `controller`, `robust` {claim, description, vertices, proved}, `worst_case` and `cells`
/// to a design's JSON object (`K` null for a dynamic controller); gain_design (when not null, from
/// DesignMinGammaOverCells) as `robust.gain_design`.
void AttachProblem(const Config& config, const synth::DesignResult& r, const nlohmann::json& cells,
                   nlohmann::json* design, const nlohmann::json& gain_design = nullptr);

/// The design's `worst_case` {plant, plant_index, tau_s, norm} by the true norm (sim's exact norm):
/// over a set its worst plant and delay; for one plant its worst delay on [0, τ̄] (the method's own
/// true figures, else sim's norm of u = K x(t − τ) at 21 delays, refined; τ = 0 for the BRL). Null
/// when there is nothing to evaluate (no H∞ channel, no valid gain).
nlohmann::json WorstCaseJson(const Config& config, const synth::DesignResult& r);
/// Its text line ("worst case (true norm): plant nominal, tau ... s, norm ..."), empty when null.
std::string WorstCaseText(const nlohmann::json& design);

/// Text lines of those objects for the terminal.
std::string ProblemText(const nlohmann::json& design);

}  // namespace tausynth::contract
