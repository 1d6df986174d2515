#pragma once
/// The gain search of the bessel_legendre design method on the *true* worst-case norm of the
/// delayed loop,
///
///   J(K) = max over τ ∈ [0, τ̄] of ‖T_τ(K)‖∞,   the loop required stable on all of [0, τ̄],
///
/// then certify that gain with the Bessel–Legendre hierarchy (bessel_legendre.h), raising the
/// order until the certified value is within a tolerance of the gain's true value.
///
/// The norm is sim's exact H∞ norm of the delayed loop (hinf_norm.h) and the stability test its
/// exact delay margin (delay_margin.h): synth calls sim here, for the search only. Nothing of
/// it enters a certificate, which is checked from the returned matrices and the plant alone
/// (bessel_legendre_certificate.h); sim never depends on synth.
///
/// The search. J is nonsmooth (a max over τ and, inside each norm, over ω). It is minimised in
/// epigraph form, min t s.t. ‖T_τi(K)‖∞ ≤ t on a grid of delays τ_i, by NLopt's SLSQP over the
/// gain in balanced coordinates. Each constraint's gradient is that of σ_max(T_τi(jω*)) at the
/// peak ω* that sim found, Re(e^{−jω*τ} r_i b_j) with r = u*(D12 + C_K M⁻¹ B2), b = M⁻¹ B1 v,
/// M = jω*I − A − e^{−jω*τ} B2 K, C_K = C1 + e^{−jω*τ} D12 K, (u, v) the top singular pair: it
/// exists where the peak is simple. An unstable iterate gets a large constraint value, so that
/// the line search steps back. After each local solve the norm is scanned on a grid 8 times
/// finer and its largest local maxima refined (golden section): narrow peaks in τ, where a root
/// passes close to the imaginary axis, are what a coarse grid misses and the optimiser exploits.
/// Those worse than the grid by more than the tolerance join it and the solve is repeated. Several starts: the warm gain, the BRL gain, the seed gains
/// (the published ones), the best Theorem 1 design.

#include <string>
#include <utility>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/controller.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

/// ‖T_τ(K)‖∞ (sim's norm, the loop assumed stable at tau_s) and, if grad is not null, its
/// gradient in K (m×n) at the peak, the one the search uses (zero for a peak at ω = ∞).
double TrueNormAndGradient(const Plant& plant, const Eigen::MatrixXd& K, double tau_s, Eigen::MatrixXd* grad);

/// A start of the search: a state-feedback gain K (m×n, original coordinates), or any controller
/// (when controller is set, K is ignored).
struct TrueNormStart {
  std::string label;
  Eigen::MatrixXd K;
  std::optional<Controller> controller;
  Controller Of() const { return controller ? *controller : Controller::State(K); }
};

/// What the gain search did.
struct TrueNormGain {
  bool found = false;     ///< a gain stable on [0, τ̄] with a finite norm
  Controller controller;  ///< the best controller
  Eigen::MatrixXd K;      ///< its state gain (K, or F C2; empty for dynamic output feedback)
  double max_norm = std::numeric_limits<double>::infinity();  ///< J(K) on the refined grid
  std::vector<double> tau_grid_s;  ///< the final grid (refinements included)
  std::string start;      ///< which start gave it
  int evaluations = 0;    ///< J evaluations (each a delay margin and a norm per grid delay)
  int local_solves = 0;   ///< NLopt runs
  double wall_s = 0.0;
  std::string message;
  bool stopped = false;   ///< the stop ended the search before every start ran
};

/// min over K of J(K) at tau_bar_s > 0 from the starts (those not stable on [0, τ̄] are skipped).
/// Throws std::invalid_argument for a plant without an H∞ channel, invalid options or a
/// mis-sized start.
/// `stop` ends the search (within one NLopt evaluation) with the best gain so far; `progress`
/// receives a "gain_search" event after every local solve.
TrueNormGain MinimizeTrueNorm(const Plant& plant, double tau_bar_s, const std::vector<TrueNormStart>& starts,
                              const TrueNormOptions& options, const StopToken& stop = {},
                              const ProgressSink& progress = {});

/// The same over a problem: J(θ) = max over the set's plants (vertices and interior) and the
/// delays of ‖T_τ‖∞ of the closed loop of the controller of θ (its spec's free entries; the
/// masked ones stay exactly zero). Each start is projected onto the spec's structure.
TrueNormGain MinimizeTrueNorm(const Problem& problem, double tau_bar_s, const std::vector<TrueNormStart>& starts,
                              const TrueNormOptions& options, const StopToken& stop = {},
                              const ProgressSink& progress = {});

}  // namespace tausynth::synth
