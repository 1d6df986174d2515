#pragma once
/// \file certificate.h
/// The independent certificate check. It never looks at the NLP: from the plant, the gain and
/// the returned matrices alone it rebuilds every matrix inequality of the condition and computes
/// its largest eigenvalue.
///
/// Theorem 1 is proven by its form (27), (19) in (P, X, Y, Z, Q) with the gain K itself: (27) ≺ 0,
/// −(19) ≺ 0, −P, −Z, −Q ≺ 0 are the Lyapunov–Krasovskii conditions of the closed loop. The
/// paper's (7), (8) in (L, R, W, M, N, V) are the same condition after the congruence
/// L = P⁻¹ (the synthesis form); they are recovered numerically from (P, X, Y, Z, Q) and
/// checked as well, as diagnostics (CertificateCheck::required = false): a failure there measures
/// the error of the derived inverses (R = Z⁻¹ and L R⁻¹ L when Z spans many decades), not of the
/// proof. The gain consistency K = V L⁻¹ is reported the same way. The bounded real lemma: its
/// LMI ≺ 0 in (L, K L), the closed loop of K itself, and −L ≺ 0; the stored V (the synthesis
/// variable) enters only the diagnostic K = V L⁻¹.
///
/// Strictness. Every inequality is certified strictly, (19) included. The paper states (19) as
/// ≥ 0, and non-strict (19) with strict (27) suffices for the proof; but if (27) holds strictly
/// and (19) non-strictly, adding ε I to X and Z keeps (27) strict for small ε and makes (19)
/// strict, so asking for (19) ≻ 0 loses nothing and avoids a tolerance on the wrong side of zero.
///
/// Tolerance. For each symmetric G the check computes
///  - max_eig_raw = λ_max(G),
///  - max_eig_relative = λ_max(G) / max|G_ij| (dimensionless),
///  - max_eig_scaled = λ_max(D G D) with D = diag(|G_ii|^{−1/2}) (|G_ii| = 0 → 1): a
///    congruence, so D G D ≺ 0 exactly when G ≺ 0 (Sylvester's law of inertia), and the scaled
///    value is insensitive to badly balanced coordinates (the quarter car's P spans many decades).
/// A check passes when max_eig_scaled < −eps_scaled (the margin asked for) and a floating-point
/// proof succeeds: G is assembled with a rigorous bound on its rounding error (products,
/// sums, the enclosure of R⁻¹ in (8)), and a Cholesky factorisation of the power-of-two
/// Jacobi-scaled −G shifted by that bound plus the factorisation's own error bound (Rump's
/// test; Higham, Accuracy and Stability, Thm 10.3) runs to completion. The proof shows that
/// the exact matrix built from the stored (double) matrices is negative definite; the shift is
/// reported as rounding_bound, in the units of max_eig_scaled. This replaces a relative floor
/// on λ_max(G) / max|G_ij|, which rejected well-conditioned certificates whose blocks differ in
/// scale by many decades (small τ̄, cheap control) and proved nothing in the other direction.
///
/// Lyapunov coordinates. Definiteness is invariant under any congruence G ↦ Sᵀ G S with S
/// nonsingular, and a proof that Sᵀ G S ≺ 0 needs no separate proof that S is nonsingular (a
/// singular S would make Sᵀ G S singular). So each inequality of the proof (BRL, −L; (27), −(19),
/// −P, −Z, −Q) is also tested, by the same two tests, after the congruence of the state
/// coordinates x = T x̃ in which the Lyapunov matrix is the identity (T⁻¹ L T⁻ᵀ = I for the
/// BRL, Tᵀ P T = I for Theorem 1; S = T on every state-sized block, T⁻ᵀ in the L-form, I on w
/// and z), assembled with its rounding bound from G's. The check passes if either test passes,
/// and reports the margin of the one that passed (the larger margin when both do): the
/// margin of the closed loop in the coordinates of its own Lyapunov function, which no
/// diagonal scaling reaches when a mode is weakly controllable and not aligned with the state
/// axes (L then spans 10¹⁰ along it; the state margin is 10⁻⁹, the Lyapunov one 10⁻⁴).
/// CertificateCheck::coordinates says which. S comes from the stored matrices themselves (a
/// Cholesky factor), so check recomputes it.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth {

/// Named matrices of a certificate, e.g. "P", "X", "L", "V".
using MatrixMap = std::map<std::string, Eigen::MatrixXd>;

/// Options of the certificate check.
struct CertificateOptions {
  /// A check passes only if λ_max(D G D) < −eps_scaled (D the Jacobi congruence above). > 0.
  double eps_scaled = 1e-7;
  /// Theorem 1: the returned K must equal V L⁻¹ to this relative accuracy. > 0.
  double gain_consistency_tol = 1e-6;
  /// Also test each inequality of the proof in its Lyapunov coordinates (above).
  bool lyapunov_coordinates = true;

  bool IsValid(std::string* why) const;
};

/// The eigenvalue test of one matrix inequality G ≺ 0.
struct CertificateCheck {
  std::string name;                ///< e.g. "(7)", "-(19)", "-P", "BRL"
  int size = 0;                    ///< rows of G
  double max_eig_raw = 0.0;        ///< λ_max(G)
  double max_eig_relative = 0.0;   ///< λ_max(G) / max|G_ij|
  double max_eig_scaled = 0.0;     ///< λ_max(D G D), D = diag(|G_ii|^{−1/2})
  /// The shift of the floating-point proof (the assembly's and the factorisation's rounding
  /// bound, Jacobi-scaled units): G_exact ≺ 0 is proven when −D G D − rounding_bound·I factors.
  double rounding_bound = 0.0;
  bool proven = false;             ///< the floating-point proof of G_exact ≺ 0 succeeded
  /// Whether the condition's proof needs this check. Theorem 1's (7), −(8), −L, −R, −W are not
  /// required: they are the (L, R, W, M, N, V) form derived numerically from (P, X, Y, Z, Q)
  /// (AddTheorem1LForm: L = P⁻¹, R = Z⁻¹, …), reported as a diagnostic of that derivation.
  bool required = true;
  bool passed = false;
  /// Where max_eig_scaled, rounding_bound and proven come from: "state" (D G D) or "lyapunov"
  /// (D Sᵀ G S D, S the congruence of the Lyapunov coordinates above).
  std::string coordinates = "state";
};

/// All checks of one condition.
struct CertificateReport {
  bool certified = false;
  std::vector<CertificateCheck> checks;
  /// ‖K − V L⁻¹‖ / max(1, ‖K‖) (Frobenius), NaN when not applicable.
  double gain_consistency = 0.0;
  /// Why it was not certified (empty when certified).
  std::string message;
};

/// The eigenvalue test of G ≺ 0 (G is symmetrised first).
CertificateCheck CheckNegativeDefinite(const std::string& name, const Eigen::MatrixXd& G,
                                       const CertificateOptions& options);

/// Whether the disturbance block w and the output block z take part in the inequalities:
/// w iff B1 ≠ 0, z iff C1 ≠ 0 or D12 ≠ 0. Without either the problem is pure stability.
bool HasDisturbanceBlock(const Plant& plant);
bool HasOutputBlock(const Plant& plant);

/// Eq. (27), Theorem 1's analysis form: the 5×5 block matrix in (P, X, Y, Z, Q) with K fixed (blocks w and z omitted when
/// absent, see HasDisturbanceBlock). tau_bar_s > 0.
Eigen::MatrixXd AnalysisLmi27(const Plant& plant, const Eigen::MatrixXd& K, double gamma,
                      double tau_bar_s, const MatrixMap& m);
/// Eq. (19), the bound of the free-weighting terms: [X Y; Yᵀ Z].
Eigen::MatrixXd FreeWeightingLmi19(const MatrixMap& m);
/// Eq. (7), Theorem 1's synthesis form in (L, V, W, M, N, R).
Eigen::MatrixXd SynthesisLmi7(const Plant& plant, double gamma, double tau_bar_s, const MatrixMap& m);
/// Eq. (8), the synthesis form of (19): [M N; Nᵀ L R⁻¹ L].
Eigen::MatrixXd SynthesisLmi8(const MatrixMap& m);
/// The state-feedback bounded real lemma in (L, V), K = V L⁻¹:
/// [A L + L Aᵀ + B2 V + Vᵀ B2ᵀ, B1, (C1 L + D12 V)ᵀ; *, −γ² I, 0; *, *, −I].
Eigen::MatrixXd BrlLmi(const Plant& plant, double gamma, const MatrixMap& m);

/// The matrices of (7)/(8) from those of (27)/(19): L = P⁻¹, V = K L, M = L X L, N = L Y L,
/// W = L Q L, R = Z⁻¹ (inserted into *m next to P, X, Y, Z, Q).
void AddTheorem1LForm(const Eigen::MatrixXd& K, MatrixMap* m);

/// Theorem 1: (7), −(8), (27), −(19), −P, −L, −R, −W, −Z, −Q, and K = V L⁻¹. m must hold
/// P, X, Y, Z, Q, L, R, W, M, N, V (throws std::invalid_argument naming a missing or mis-sized
/// matrix).
CertificateReport CheckTheorem1(const Plant& plant, const Eigen::MatrixXd& K, double gamma,
                                double tau_bar_s, const MatrixMap& m,
                                const CertificateOptions& options);
/// The bounded real lemma: "BRL" (with V = K L) and "-L"; K = V L⁻¹ as a diagnostic. m must
/// hold L and V.
CertificateReport CheckBrl(const Plant& plant, const Eigen::MatrixXd& K, double gamma,
                           const MatrixMap& m, const CertificateOptions& options);

}  // namespace tausynth::synth
