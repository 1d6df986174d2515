#pragma once
/// \file bessel_legendre_certificate.h
/// The Bessel–Legendre hierarchy of Seuret & Gouaisbaut ("Hierarchy of LMI conditions for the
/// stability analysis of time-delay systems", Systems & Control Letters 81, 2015) for a fixed
/// gain, with the H∞ supply rate, and its independent certificate check.
///
/// With K fixed the loop is the state-delay system
///
///   ẋ = A x + A_d x(t − τ) + B1 w,   z = C1 x + C_d x(t − τ),   A_d = B2 K, C_d = D12 K.
///
/// Order N ≥ 0. With the Legendre polynomials ℓ_k shifted to [t − τ, t] (ℓ_k(t) = 1,
/// ℓ_k(t − τ) = (−1)^k) and Ω_k = (1/τ) ∫_{t−τ}^{t} ℓ_k(s) x(s) ds, the augmented vector is
///
///   ζ = [x(t); x(t − τ); Ω_0; …; Ω_{N−1}; w]            ((N+2) n + p entries),
///
/// and the functional (for one constant delay τ)
///
///   V_τ = ξᵀ P ξ + ∫_{t−τ}^{t} xᵀ S x ds + τ ∫_{−τ}^{0} ∫_{t+θ}^{t} ẋᵀ R ẋ ds dθ,
///   ξ = [x; τ Ω_0; …; τ Ω_{N−1}] = G(τ) ζ,   P ∈ S^{(N+1)n}, S, R ∈ S^n.
///
/// d(τ Ω_k)/dt = ∫ ℓ_k ẋ = Γ_k ζ with Γ_k = e_x − (−1)^k e_xτ − 2 Σ_{j<k, k−j odd} (2j+1) e_Ωj
/// (integration by parts and ℓ_k' = (2/τ) Σ_{j<k, k−j odd} (2j+1) ℓ_j), so ξ̇ = H ζ with
/// H = [F; Γ_0; …; Γ_{N−1}], F = A e_x + A_d e_xτ + B1 e_w. The Bessel–Legendre inequality
/// τ ∫ ẋᵀRẋ ≥ Σ_{k=0}^{N} (2k+1) (Γ_k ζ)ᵀ R (Γ_k ζ) (N = 0 is Jensen's, N = 1 the Wirtinger-based
/// one) gives V̇_τ + zᵀz − γ² wᵀw ≤ ζᵀ Φ(τ) ζ with
///
///   Φ(τ) = He(G(τ)ᵀ P H) + e_xᵀ S e_x − e_xτᵀ S e_xτ + τ² Fᵀ R F − Σ_{k=0}^{N} (2k+1) Γ_kᵀ R Γ_k
///          − γ² e_wᵀ e_w + C_zᵀ C_z,          C_z = C1 e_x + C_d e_xτ,
///
/// taken with the output block as a Schur complement: [Φ(τ) − C_zᵀC_z, C_zᵀ; C_z, −I] ≺ 0.
///
/// One functional over an interval of delays. P, S, R do not depend on τ; τ enters Φ through
/// G(τ) (affine) and τ² Fᵀ R F (matrix-convex in τ, since R ≻ 0). Hence for τ = λ a + (1−λ) b,
/// Φ(τ) ⪯ λ Φ(a) + (1−λ) Φ(b): Φ(a) ≺ 0 and Φ(b) ≺ 0 with the same matrices give Φ(τ) ≺ 0 on
/// all of [a, b]. The delay is an unknown *constant*, so each τ in [a, b] needs one functional,
/// V_τ, built with that τ and the shared P, S, R; with P, S, R ≻ 0 it is positive definite, and
/// Φ(τ) ≺ 0 proves asymptotic stability and ‖T_τ‖∞ < γ at that τ. At τ = 0 (a = 0) the vector
/// ζ = [x; x; x; 0; …; 0; w] makes every Γ_k ζ vanish and Φ(0) ≺ 0 reduces to the delay-free
/// bounded real lemma with Lyapunov matrix P_11, so τ = 0 is covered too.
///
/// Pieces. [0, τ̄] = ∪ [τ_i, τ_{i+1}], each piece with its own (P, S, R), imposed at its two
/// ends: every τ lies in some piece, whose functional proves it. The pieces share nothing, so
/// each is an LMI of its own.
///
/// Certificate matrices are named per piece: "piece0.P", "piece0.S", "piece0.R", "piece1.P", …
/// (original coordinates). CheckBesselLegendre rebuilds every block from the plant, the gain,
/// γ, N, the breakpoints and these matrices alone: Φ(τ_i), Φ(τ_{i+1}), −P, −S, −R per piece.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/certificate.h"
#include "tausynth/synth/controller.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

/// The name of a piece's matrix in a certificate: "piece<i>.<name>" (name P, S or R).
std::string BesselLegendreMatrixName(int piece, const std::string& name);

/// The matrix of the Bessel–Legendre condition of order N ≥ 0 at delay tau_s ≥ 0 for the gain
/// K (m×n), [Φ(τ) − C_zᵀC_z, C_zᵀ; C_z, −I] (blocks w and z omitted when absent, see
/// HasDisturbanceBlock), of size (N+2) n + p + q. P is (N+1)n square, S and R n×n. Throws
/// std::invalid_argument for mis-sized arguments.
/// schur: the Schur form of the term τ² Fᵀ R F, its own block row [Φ − τ²FᵀRF, τ Fᵀ R; τ R F,
/// −R] (size (N+3) n + p + q; negative definite exactly when Φ is, given R ≻ 0), which is affine
/// in the loop's data F = A e_x + A_d e_xτ + B1 e_w for fixed (P, S, R, τ): the form whose
/// certificate at the vertices of a plant set covers their hull (plant_set.h).
Eigen::MatrixXd BesselLegendreLmi(const Plant& plant, const Eigen::MatrixXd& K, double gamma, int order,
                                  double tau_s, const Eigen::MatrixXd& P, const Eigen::MatrixXd& S,
                                  const Eigen::MatrixXd& R, bool schur = false);

/// The certificate of the piecewise condition over [breakpoints_s.front(), breakpoints_s.back()]:
/// for each piece i, "Phi(tau_i)" and "Phi(tau_i+1)" (named with the piece and the delay) and
/// −P, −S, −R of "piece<i>.*" in m. breakpoints_s: ≥ 2 values, 0 ≤ τ_0 < τ_1 < … (s). Throws
/// std::invalid_argument for a missing or mis-sized matrix, order < 0 or bad breakpoints.
CertificateReport CheckBesselLegendre(const Plant& plant, const Eigen::MatrixXd& K, double gamma, int order,
                                      const std::vector<double>& breakpoints_s, const MatrixMap& m,
                                      const CertificateOptions& options);

/// The same over a set of closed loops (controller.h: any controller as augmented state
/// feedback; plant_set.h: its vertices) with one functional common to all: for each piece, Φ at
/// both ends at every loop, in the Schur form when there is more than one loop (so that the
/// certificate covers the loops' hull); −P, −S, −R once per piece.
CertificateReport CheckBesselLegendre(const std::vector<ClosedLoop>& loops, double gamma, int order,
                                      const std::vector<double>& breakpoints_s, const MatrixMap& m,
                                      const CertificateOptions& options);

}  // namespace tausynth::synth
