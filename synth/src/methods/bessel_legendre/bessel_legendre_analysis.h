#pragma once
/// The certificate of a given gain by the Bessel–Legendre hierarchy (bessel_legendre_certificate.h
/// holds the condition, its derivation and the check). Order N = DesignOptions::order; the
/// interval [0, τ̄] is split into DesignOptions::pieces pieces, each with its own functional
/// (0 = automatic). Each piece is an LMI of its own (the pieces share no variable), solved by
/// the backend of DesignOptions::backend (barrier by default, Ipopt's slack-factor NLP as the
/// cross-check) in balanced coordinates; the result is certified from its matrices in the
/// original coordinates by CheckBesselLegendre, like every other condition.
///
/// How the pieces are placed:
///  - max margin at (γ, τ̄): P > 0 equal pieces; automatic: [0, τ̄], and every piece that does not
///    certify is halved, up to max_pieces;
///  - min γ at τ̄: a bisection on γ (to relative_tolerance) over the max-margin covers above, started from the
///    single-piece minimum (an upper bound) and gamma_start (a lower bound when it is the true
///    worst-case norm, below which nothing certifies);
///  - max τ̄ at γ (bessel_legendre_cover.h): greedy, each piece as long
///    as it certifies from the end of the last one. Since a sub-interval of a certified piece is
///    certified, no cover of [0, τ̄] by P pieces reaches further than the greedy one.

#include <Eigen/Dense>

#include <vector>

#include "tausynth/synth/controller.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

/// Max margin at γ (ignored for a pure-stability plant) over [0, tau_bar_s] for the gain K (m×n).
/// result.method = "bessel_legendre", result.order, result.breakpoints_s, certificate
/// "piece<i>.P/S/R". The caller checks the arguments (design.cc).
DesignResult AnalyzeBesselLegendre(const Plant& plant, const Eigen::MatrixXd& K, double gamma,
                                   double tau_bar_s, const DesignOptions& options, const StopToken& stop);

/// Min γ certified for K over [0, tau_bar_s], to relative_tolerance (> 0). gamma_start (> 0, or
/// 0 = 10): a γ to begin the first feasible solve from (multiplied by 10 until the margin is
/// positive), e.g. the gain's true worst-case norm, which is then also the bisection's lower
/// end. result.summary.solver_min_gamma: the largest γ probed without a certificate. Throws as
/// above, and for a plant without an H∞ channel.
DesignResult AnalyzeBesselLegendreMinGamma(const Plant& plant, const Eigen::MatrixXd& K, double tau_bar_s,
                                           const DesignOptions& options, const StopToken& stop,
                                           double gamma_start = 0.0, double relative_tolerance = 1e-3);

/// The same for a set of closed loops (controller.h, plant_set.h) with one functional per piece
/// common to all of them (the Schur form for more than one loop: the certificate covers their
/// hull). result.K is the first loop's gain.
DesignResult AnalyzeBesselLegendre(const std::vector<ClosedLoop>& loops, double gamma, double tau_bar_s,
                                   const DesignOptions& options, const StopToken& stop);
DesignResult AnalyzeBesselLegendreMinGamma(const std::vector<ClosedLoop>& loops, double tau_bar_s,
                                           const DesignOptions& options, const StopToken& stop,
                                           double gamma_start = 0.0, double relative_tolerance = 1e-3);

}  // namespace tausynth::synth
