#pragma once
/// \file design.h
/// The public entry points of synth: delay-dependent H∞ state feedback by Theorem 1 of the paper
/// (Eqs. 7, 8), the delay-free bounded real lemma (the paper's Controller II), and the analysis
/// of a fixed gain by Theorem 1 (Eqs. 27, 19 with K fixed, an LMI). Each solve transcribes the
/// matrix inequalities into an NLP over Cholesky factors (lmi_problem.h), solves it with Ipopt
/// (ipopt_adapter.h) from several starts, maps the result back to the original coordinates and
/// certifies it independently (certificate.h). `certified` is the certificate's verdict, never
/// Ipopt's.
///
/// Two modes for each condition:
///  - max margin at fixed γ (Design, AnalyzeFixedGain): maximise t in G_k + t I + S_k S_kᵀ = 0;
///  - min γ at fixed τ̄ (DesignMinGamma, AnalyzeFixedGainMinGamma): minimise γ² with t ≥ t_min.
///
/// Formulation of Theorem 1. We solve (27), (19) in (P, X, Y, Z, Q, K), not (7), (8) in
/// (L, R, W, M, N, V). Both are exact, but (8) needs L R⁻¹ L, i.e. an extra Z with R Z = I (n²
/// more bilinear equalities) and then L Z L, of degree 6 in the Cholesky factors. In (27) the
/// only non-convex products are P B2 K and Kᵀ B2ᵀ Z (degree 3 with P = C Cᵀ, Z = D Dᵀ), there are
/// fewer variables and constraints, and with K fixed the same problem is the fixed-gain LMI.
///
/// How they are solved. With K fixed, (27), (19) are LMIs in (P, X, Y, Z, Q) (P a free
/// symmetric matrix, −P ≺ 0 an inequality): the fixed-gain analysis is solved to its global
/// optimum by the barrier method of lmi_barrier.h (the slack-factor NLP had spurious t ≈ 0
/// stationary points there). Theorem 1 with K free alternates the two convex problems "K fixed"
/// and "P, Z fixed" (affine in K, X, Y, Q), each by the barrier method, from every start
/// (alternating_rounds; 0 = the slack-factor NLP with Ipopt). Each step improves the margin (or
/// γ in min mode) and every iterate is exactly feasible. Min γ re-centres its last point by a
/// max-margin solve at γ (1 + 10⁻³ …) so that the (7), (8) form certifies too.
/// The (7), (8) matrices are returned too, via L = P⁻¹, V = K L, M = L X L, N = L Y L, W = L Q L, R = Z⁻¹, and are checked independently.
///
/// Scaling. The NLP is solved in balanced coordinates (plant_scaling.h); the block row of the
/// disturbance is congruence-scaled by 1/γ_ref and the ẋ block of (27) by 1/√τ̄, so that its
/// diagonal blocks read −I, −Z. Every returned matrix is in the original coordinates.
///
/// Pure stability (B1 = 0 and C1 = D12 = 0, e.g. ẋ = A x + A_d x(t − h) as B2 = I, K = A_d): the
/// disturbance and output blocks are dropped and the inequalities are homogeneous, so the
/// Lyapunov variables are normalised: Σ trace of the positive-definite variables ≤ n per
/// variable (trace P + trace Z + trace Q ≤ 3n, trace L ≤ n for the BRL). γ is then ignored.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/certificate.h"
#include "tausynth/synth/ipopt_adapter.h"
#include "tausynth/synth/lmi_barrier.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

/// Which condition.
enum class Method {
  kTheorem1,   ///< "theorem1": Eqs. (7), (8) ⇔ (27), (19), K free
  kBrl,        ///< "brl": state-feedback bounded real lemma, delay ignored
  kFixedGain,  ///< "fixed_gain": (27), (19) with K given (an LMI)
};
std::string ToString(Method m);
/// Throws std::invalid_argument for an unknown name.
Method MethodFromString(const std::string& s);

/// Options of every entry point.
struct DesignOptions {
  /// Ipopt settings of every solve.
  IpoptOptions ipopt;
  /// The independent check.
  CertificateOptions certificate;
  /// The barrier method of the convex problems (fixed-gain analysis; Theorem 1 starts).
  LmiBarrierOptions barrier;
  /// Lower bound on diag of every Cholesky factor, in balanced coordinates. > 0.
  double cholesky_delta = 1e-7;
  /// Balance states and inputs before solving (strongly recommended; false for tests).
  bool balance = true;
  /// Min-γ mode: the margin floor t ≥ t_min (the block-scaled LMI, where the output block is −I).
  /// Larger values leave more room for the certificate, at a slightly larger γ. > 0.
  double min_gamma_margin = 1e-5;
  /// Min-γ mode: γ of the first (max-margin) phase that provides the start; if its margin is not
  /// positive, γ is multiplied by 10 (up to 4 times). 0 = the warm start's γ, else 10.
  double min_gamma_start = 0.0;
  /// Theorem 1 starts: gains (m×n, original coordinates) tried after the warm start, e.g. the
  /// paper's Controller I.
  std::vector<Eigen::MatrixXd> seed_gains;
  /// Theorem 1: also start from the BRL design at the same γ (solved first).
  bool brl_seed = true;
  /// Solve the convex conditions (BRL; the fixed-gain analysis always) by the barrier method
  /// (lmi_barrier.h), with L a free symmetric matrix; false = the BRL by Ipopt on the
  /// slack-factor NLP with L = C Cᵀ.
  bool convex_by_barrier = true;
  /// Theorem 1: rounds of the alternating convex method (K fixed, then P and Z fixed; each a
  /// barrier solve) run from each start; 0 = solve the slack-factor NLP with Ipopt instead.
  int alternating_rounds = 30;
  /// Max-margin mode: stop alternating when a round improves the margin t by less than this,
  /// relative to |t| (plus 10⁻³ of |t| after the first round: t may pass through 0). Relative to
  /// t itself because near the edge of feasibility t is orders of magnitude below its size
  /// elsewhere and still improves by a large fraction each round. > 0.
  double alternating_tolerance = 1e-2;
  /// Min-γ mode: the same test on γ. > 0.
  double alternating_gamma_tolerance = 1e-3;
  /// Barrier gap tolerance of each alternating step (the larger of this and
  /// barrier.gap_tolerance): coarser steps are cheaper and the next step starts from them. > 0.
  double alternating_gap_tolerance = 1e-5;
  /// Warm steps of the alternation start at the previous margin less this fraction of
  /// (1 + |margin|), the barrier weight fitted to that point (LmiBarrierOptions). > 0.
  double alternating_backoff = 1e-4;
  /// Number of seeded random starts tried after the others (perturbed BRL gain, random P).
  int random_starts = 2;
  /// Seed of the random starts.
  std::uint64_t random_seed = 1;
  /// Stop at the first start that gives a certificate (else try all and keep the best).
  bool stop_at_first_certified = true;

  bool IsValid(std::string* why) const;
};

/// Feasibility margin t of the NLP at the returned point (balanced, block-scaled coordinates).
struct Margin {
  double raw = std::numeric_limits<double>::quiet_NaN();       ///< t
  double relative = std::numeric_limits<double>::quiet_NaN();  ///< t / max |entry of any LMI block|
};

/// What one entry point did.
struct DesignSummary {
  NlpTermination termination = NlpTermination::kNotRun;  ///< of the returned solve
  std::string message;
  int ipopt_iterations = 0;        ///< of the returned solve
  int total_ipopt_iterations = 0;  ///< over all solves (starts, BRL seed, phases)
  int solves = 0;                  ///< number of Ipopt / barrier runs
  int barrier_newton_steps = 0;    ///< Newton steps of the barrier method, over all solves
  double wall_time_s = 0.0;        ///< the whole call
  std::string ipopt_status;        ///< Ipopt's SolverReturn name of the returned solve
  IpoptDetails details;            ///< of the returned solve
  std::string start;               ///< which start gave the result: "warm", "seed 0", "brl", "random 1", …
  /// Min-γ calls: the smallest γ the min-γ solve reached (its point has a positive NLP margin
  /// but may be too close to the boundary for the certificate, which is then sought at a
  /// slightly larger γ: result.gamma). NaN otherwise.
  double solver_min_gamma = std::numeric_limits<double>::quiet_NaN();

  /// Ipopt converged (or acceptable) on the returned solve.
  bool IsUsable() const;
  std::string BriefReport() const;
};

/// A design or an analysis. All matrices in the original coordinates.
struct DesignResult {
  DesignSummary summary;
  bool certified = false;  ///< the independent check passed (certificate.h)
  Method method = Method::kTheorem1;
  double gamma = std::numeric_limits<double>::quiet_NaN();      ///< the γ certified (or tried)
  double tau_bar_s = std::numeric_limits<double>::quiet_NaN();  ///< s; 0 for the BRL
  Eigen::MatrixXd K;  ///< m×n gain, u = K x
  Margin margin;
  /// Theorem 1 / fixed gain: P, X, Y, Z, Q and L, R, W, M, N, V. BRL: L, V (and P = L⁻¹).
  MatrixMap certificate;
  std::vector<CertificateCheck> checks;
  double gain_consistency = std::numeric_limits<double>::quiet_NaN();  ///< ‖K − V L⁻¹‖/max(1,‖K‖)
  std::string certificate_message;  ///< why not certified (empty when certified)
};

/// Designs K by Theorem 1 (method = kTheorem1, tau_bar_s > 0) or the BRL (kBrl, tau_bar_s
/// ignored) at the given γ > 0, maximising the margin. warm_start (may be null) is a previous
/// result (of any method) whose K and matrices start the first solve: pass the last result of a
/// τ̄ or γ continuation. Throws std::invalid_argument for an invalid plant, options, γ, τ̄ or
/// method = kFixedGain.
DesignResult Design(const Plant& plant, Method method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start = nullptr);

/// Minimal γ by Theorem 1 (tau_bar_s > 0) or the BRL: minimise γ² with margin ≥ min_gamma_margin.
/// result.gamma is the γ found (certified or not: see result.certified).
DesignResult DesignMinGamma(const Plant& plant, Method method, double tau_bar_s,
                            const DesignOptions& options, const DesignResult* warm_start = nullptr);

/// Which (τ̄, γ) does Theorem 1 certify for the given gain K (m×n)? Eqs. (27), (19) with K fixed.
/// Max margin at the given γ (ignored for a pure-stability plant).
DesignResult AnalyzeFixedGain(const Plant& plant, const Eigen::MatrixXd& K, double gamma,
                              double tau_bar_s, const DesignOptions& options,
                              const DesignResult* warm_start = nullptr);

/// Minimal γ certified by Theorem 1 for the fixed gain K at tau_bar_s.
DesignResult AnalyzeFixedGainMinGamma(const Plant& plant, const Eigen::MatrixXd& K,
                                      double tau_bar_s, const DesignOptions& options,
                                      const DesignResult* warm_start = nullptr);

/// The continuous Lyapunov equation Aᵀ P + P A + Q = 0 (dense Kronecker solve; n ≤ ~30).
/// Used for starting points. Returns an empty matrix if the equation is singular.
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace tausynth::synth
