#pragma once
/// \file design.h
/// The public design API of synth: delay-dependent H∞ state feedback by Theorem 1 of the paper
/// (Eqs. 7, 8 ⇔ 27, 19), the delay-free bounded real lemma (the paper's Controller II), and the
/// analysis of a fixed gain by Theorem 1 (Eqs. 27, 19 with K fixed, an LMI).
///
/// Each call models its condition as an LmiProblem in balanced coordinates (plant_scaling.h),
/// solves it from several starts with the backend that DesignOptions::backend selects
/// (lmi_backend.h), maps the result back to the original coordinates and certifies it
/// independently (certificate.h). `certified` is the certificate's verdict, never a solver's.
///
///  - Backend::kBarrier (default): the convex conditions (fixed gain, BRL) by the log-barrier
///    Newton method, to their global optimum; Theorem 1 with K free, bilinear in ({K}, {P, Z}),
///    by the alternation of its two convex halves (alternation_backend.h).
///  - Backend::kIpopt: every condition as the slack-factor NLP over Cholesky factors.
///
/// Two modes for each condition:
///  - max margin at fixed γ (Design, AnalyzeFixedGain): maximise the margin t;
///  - min γ at fixed τ̄ (DesignMinGamma, AnalyzeFixedGainMinGamma): minimise γ² with t ≥ t_min,
///    then find the smallest certified γ above the one reached, to min_gamma_tolerance, by
///    max-margin solves (upward steps, then bisection), each certified independently.
///
/// Scaling. The problems are solved in balanced coordinates; the block row of the disturbance
/// is congruence-scaled by 1/γ_ref and the ẋ block of (27) by 1/√τ̄, so that its diagonal blocks
/// read −I, −Z. Every returned matrix is in the original coordinates.
///
/// Pure stability (B1 = 0 and C1 = D12 = 0, e.g. ẋ = A x + A_d x(t − h) as B2 = I, K = A_d): the
/// disturbance and output blocks are dropped and the inequalities are homogeneous, so the
/// Lyapunov variables are normalised (trace P + trace Z + trace Q ≤ 3n, trace L ≤ n for the
/// BRL). γ is then ignored.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/alternation_backend.h"
#include "tausynth/synth/barrier_backend.h"
#include "tausynth/synth/certificate.h"
#include "tausynth/synth/ipopt_backend.h"
#include "tausynth/synth/lyapunov.h"
#include "tausynth/synth/plant.h"
#include "tausynth/synth/solver_types.h"

namespace tausynth::synth {

/// Which condition.
enum class Method {
  kTheorem1,   ///< "theorem1": Eqs. (7), (8) ⇔ (27), (19), K free
  kBrl,        ///< "brl": state-feedback bounded real lemma, delay ignored
  kFixedGain,  ///< "fixed_gain": (27), (19) with K given (an LMI)
  /// "bessel_legendre": the Bessel–Legendre hierarchy of order N for a fixed gain, piecewise over
  /// [0, τ̄] (bessel_legendre_certificate.h); with K free, K is first found on the true
  /// delayed-loop norm (true_norm_design.h) and then certified by the hierarchy.
  kBesselLegendre,
};
std::string ToString(Method m);
/// Throws std::invalid_argument for an unknown name.
Method MethodFromString(const std::string& s);

struct DesignResult;
/// Options of the bessel_legendre design's gain search on the true delayed-loop norm
/// (true_norm_design.h).
struct TrueNormOptions {
  /// Delays of the norm constraints: this many equally spaced points on [0, τ̄] (≥ 2), plus the
  /// worst delays found by refinement.
  int tau_points = 5;
  /// After each local solve the worst delays are sought on a grid 8 times finer, refined by golden
  /// section around its largest local maxima; those whose norm exceeds the constraint grid's by
  /// more than refine_tolerance (relative) join it and the solve is repeated, up to
  /// max_refinements times.
  int max_refinements = 6;
  double refine_tolerance = 1e-3;
  /// NLopt evaluations per local solve (≥ 10), and its relative tolerance on the gain and the norm.
  int max_evaluations = 200;
  double relative_tolerance = 1e-5;
  /// ω grid of sim's norm during the search (HinfNormOptions::grid_points, ≥ 50); the reported
  /// figures use sim's default grid.
  int omega_grid_points = 400;
  /// Certification: the order is raised from DesignOptions::order up to max_order until the
  /// certified value is within the tolerance of the gain's true value (γ / true norm − 1 ≤
  /// gamma_tolerance; 1 − τ̄ / true limit ≤ tau_tolerance); a min-γ design that still does not
  /// certify at J (1 + gamma_tolerance) tries J (1 + 2 gamma_tolerance), J (1 + 4 …), ….
  double gamma_tolerance = 0.01;
  double tau_tolerance = 0.005;
  int max_order = 4;
  /// Also start from the best Theorem 1 design at the same (γ, τ̄) (one Theorem 1 design).
  bool theorem1_start = true;

  bool IsValid(std::string* why) const;
};

/// Options of every entry point.
struct DesignOptions {
  /// Which backend solves the conditions: kBarrier (convex conditions by the barrier method,
  /// Theorem 1 with K free by its alternation) or kIpopt (the slack-factor NLP). kAlternation is
  /// not a choice: it is how kBarrier solves the bilinear Theorem 1.
  Backend backend = Backend::kBarrier;
  /// The barrier method of the convex conditions (fixed gain, BRL).
  BarrierOptions barrier;
  /// The alternation of Theorem 1 with K free (its own barrier options for each half-step).
  AlternationOptions alternation;
  /// The Ipopt backend (backend = kIpopt). Its slack_diagonal_lower applies to Theorem 1 and the
  /// fixed gain; the BRL always leaves the slack diagonals free (measured: ~10× fewer
  /// iterations, ipopt_backend.h).
  IpoptBackendOptions ipopt;
  /// The independent check.
  CertificateOptions certificate;
  /// Lower bound on diag of every Cholesky factor (kIpopt), in balanced coordinates. > 0.
  double cholesky_delta = 1e-7;
  /// Balance states and inputs before solving (strongly recommended; false for tests).
  bool balance = true;
  /// Min-γ mode: the margin floor t ≥ t_min (the block-scaled LMI, where the output block is −I).
  /// Larger values leave more room for the certificate, at a slightly larger γ. > 0.
  double min_gamma_margin = 1e-5;
  /// Min-γ mode: the certified γ is found to this relative accuracy above the smallest γ the
  /// min-γ solve reached (bisection on certified max-margin solves). > 0.
  double min_gamma_tolerance = 1e-3;
  /// Min-γ mode: γ of the first (max-margin) phase that provides the start; if its margin is not
  /// positive, γ is multiplied by 10 (up to 4 times). 0 = the warm start's γ, else 10.
  double min_gamma_start = 0.0;
  /// Theorem 1 starts: gains (m×n, original coordinates) tried after the warm start, e.g. the
  /// paper's Controller I.
  std::vector<Eigen::MatrixXd> seed_gains;
  /// Theorem 1: also start from the BRL design at the same γ (solved only when the warm start
  /// and the seed gains give no certificate).
  bool brl_seed = true;
  /// Number of seeded random starts tried after the others (perturbed BRL gain, random P).
  int random_starts = 2;
  /// Seed of the random starts.
  std::uint64_t random_seed = 1;
  /// Stop at the first start that gives a certificate (else try all and keep the best).
  bool stop_at_first_certified = true;
  /// Wall-clock limit of one call in s (every start, phase and backend solve gets what is left;
  /// the call then ends with termination kTimeLimit and the best point so far, certified or not);
  /// 0 = none. ≥ 0.
  double time_limit_s = 0.0;
  /// Called after every start's solve with its label and result (progress of long designs). May
  /// be empty.
  std::function<void(const std::string& start, const DesignResult& result)> on_start;
  /// Bessel–Legendre: the order N ≥ 0 of the hierarchy (0 = Jensen, 1 = Wirtinger-based). Each
  /// order adds n rows and (N+1)n(n+1)/2-ish variables; N = 3 certifies within 0.5 % of the true
  /// limit on the quarter car at ~10 ms a piece.
  int order = 3;
  /// Bessel–Legendre: the number of pieces of [0, τ̄], each with its own functional. 0 =
  /// automatic: as few as certify (max-margin), the greedy longest pieces (max τ̄), or the worst
  /// piece split until γ stops improving (min γ), up to max_pieces. ≥ 0.
  int pieces = 0;
  /// Bessel–Legendre, pieces = 0: at most this many pieces. ≥ 1.
  int max_pieces = 8;
  /// The bessel_legendre design (K free): the gain search on the true norm.
  TrueNormOptions true_norm;

  /// Names the first invalid field ("options.barrier.gap_tolerance must be > 0").
  bool IsValid(std::string* why) const;
};

/// Feasibility margin t of the problem at the returned point (balanced, block-scaled coordinates).
struct Margin {
  double raw = std::numeric_limits<double>::quiet_NaN();       ///< t
  double relative = std::numeric_limits<double>::quiet_NaN();  ///< t / max |entry of any LMI block|
};

/// What one entry point did, whichever backend ran.
struct DesignSummary {
  NlpTermination termination = NlpTermination::kNotRun;  ///< of the returned solve
  std::string message;
  Backend backend = Backend::kBarrier;  ///< that ran the returned solve
  /// Iterations of the returned solve, of its backend's kind (Newton steps or Ipopt iterations).
  int iterations = 0;
  int solves = 0;            ///< backend solves over the call (starts, BRL seed, phases)
  int newton_steps = 0;      ///< barrier Newton steps over every solve (alternation, BRL seed, re-weighting)
  int ipopt_iterations = 0;  ///< Ipopt iterations over every solve
  double wall_time_s = 0.0;  ///< the whole call
  std::string start;         ///< which start gave the result: "warm", "seed 0", "brl", "random 1", …
  /// Min-γ calls: the smallest γ the min-γ solve reached (its point has a positive margin but
  /// may be too close to the boundary for the certificate, which is then sought at a slightly
  /// larger γ: result.gamma). NaN otherwise.
  double solver_min_gamma = std::numeric_limits<double>::quiet_NaN();
  /// Ipopt's details of the returned solve, when Ipopt ran it.
  std::optional<IpoptDetails> ipopt;

  /// The returned solve converged (or was acceptable).
  bool IsUsable() const;
  /// Adds the counts of another call (solves, Newton steps, Ipopt iterations).
  void Accumulate(const DesignSummary& other);
  /// Replaces the counts by another call's (solves, Newton steps, Ipopt iterations).
  void SetCounts(const DesignSummary& other);
  /// One line: termination, backend, start, iterations, solves, time.
  std::string BriefReport() const;
  /// Several lines: every field.
  std::string FullReport() const;
};

/// What a gain truly achieves on the delayed loop, from sim's exact delay margin and H∞ norm
/// (true_norm_design.h). The design search of the bessel_legendre method steers by it; the
/// certificate never uses it. The ratios are the conservatism of the certificate.
struct TrueNormFigures {
  double gamma = std::numeric_limits<double>::quiet_NaN();      ///< γ of the result
  double tau_bar_s = std::numeric_limits<double>::quiet_NaN();  ///< τ̄ of the result, s
  /// max over τ ∈ [0, τ̄] of ‖T_τ‖∞ (+∞ if the loop is unstable somewhere on [0, τ̄]).
  double max_norm = std::numeric_limits<double>::quiet_NaN();
  double tau_at_max_s = std::numeric_limits<double>::quiet_NaN();
  double delay_margin_s = std::numeric_limits<double>::quiet_NaN();  ///< exact; +∞: every delay
  /// The gain's true limit at γ: the largest τ' with max over [0, τ'] of ‖T_τ‖∞ ≤ γ, s (NaN if
  /// not computed; +∞ if the norm stays below γ for every delay examined).
  double tau_limit_s = std::numeric_limits<double>::quiet_NaN();
  /// τ̄ / tau_limit_s (≤ 1 for a sound certificate) and γ / max_norm (≥ 1).
  double tau_ratio = std::numeric_limits<double>::quiet_NaN();
  double gamma_ratio = std::numeric_limits<double>::quiet_NaN();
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
  /// Bessel–Legendre: the order N (−1 for the other methods) and the breakpoints
  /// 0 = τ_0 < τ_1 < … < τ_P = τ̄ of the pieces, s (certificate matrices "piece<i>.P/S/R").
  int order = -1;
  std::vector<double> breakpoints_s;
  int pieces() const { return breakpoints_s.empty() ? 0 : static_cast<int>(breakpoints_s.size()) - 1; }
  /// What the gain truly does (sim's exact norm), when the method computed it (the
  /// bessel_legendre design); never part of the certificate.
  std::optional<TrueNormFigures> true_norm;
};

/// Designs K by Theorem 1 (method = kTheorem1, tau_bar_s > 0) or the BRL (kBrl, tau_bar_s
/// ignored) at the given γ > 0, maximising the margin; kBesselLegendre is DesignTrueNorm
/// (true_norm_design.h: K on the true norm, certified by the hierarchy). warm_start (may be null) is a previous
/// result (of any method) whose K and matrices start the first solve: pass the last result of a
/// τ̄ or γ continuation. Throws std::invalid_argument for an invalid plant, options, γ, τ̄ or
/// method = kFixedGain.
DesignResult Design(const Plant& plant, Method method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start = nullptr);

/// Minimal γ by Theorem 1 (tau_bar_s > 0) or the BRL: minimise γ² with margin ≥ min_gamma_margin.
/// kBesselLegendre is DesignTrueNormMinGamma (true_norm_design.h).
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

}  // namespace tausynth::synth
