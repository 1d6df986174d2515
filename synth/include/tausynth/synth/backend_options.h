#pragma once
/// \file backend_options.h
/// The settings of the LMI backends, as plain structs (no solver headers): what DesignOptions
/// carries for each backend. The backends themselves are private to the library; a factory builds
/// the solver of each problem from the user's choice (solver_types.h, Backend) and what the
/// problem needs (a convex LMI, or a bilinear one). Time limits and cancellation are not here:
/// they are one stop token for a whole call (stop_token.h), checked in every backend's iterations.

#include <limits>
#include <string>

namespace tausynth::synth {

/// How the barrier method forms the Hessian of a block's −log det F(y) (both are exact; they
/// differ in cost).
enum class BarrierHessian {
  kAutomatic,  ///< per block, the cheaper of the two by a count of multiply-adds
  kDense,      ///< ⟨Â_i, Â_j⟩ with Â_i = L⁻¹ F_i L⁻ᵀ dense: nv² m²/4
  kSparse,     ///< ⟨F_i, W F_j W⟩ with F_i by its nonzero entries: nnz · nv + m² · rank
};

/// Options of the barrier backend: a dense primal log-barrier (path-following Newton) method for
/// convex LMIs, to their global optimum.
struct BarrierOptions {
  /// Cap on Newton steps over all centring phases. ≥ 1.
  int max_newton_steps = 300;
  /// Stop when the barrier's duality-gap bound (Σ m_k)/s is below this, relative to
  /// 1 + |objective| (the margin t, or γ² in min mode). > 0.
  double gap_tolerance = 1e-8;
  /// Factor by which the barrier weight s grows after each centring. > 1.
  double weight_growth = 20.0;
  /// Ball radius R = ball_radius_factor · (1 + ‖y₀‖). > 1.
  double ball_radius_factor = 1e4;
  /// A centring ends when the Newton decrement λ²/2 is below this. > 0.
  double centring_tolerance = 1e-6;
  /// Max-margin mode: the margin starts at t₀ = −w − start_backoff·(1 + |w|), w the largest
  /// λ_max(G_k) at x0. A small value keeps a warm start near its margin. > 0.
  double start_backoff = 0.1;
  /// Start the barrier weight where x0 is closest to the central path (instead of the weight
  /// that balances objective and barrier): for warm starts near a previous optimum, which then
  /// skip the centrings from the analytic centre.
  bool fit_initial_weight = false;
  /// The Hessian's formation; kAutomatic except to compare the two.
  BarrierHessian hessian = BarrierHessian::kAutomatic;

  bool IsValid(std::string* why) const;
};

/// Options of the alternation of a bilinear problem's two convex halves (Theorem 1 with K free,
/// in the variables of (27), (19): {K} and {P, Z}), each half solved by the chosen convex backend.
struct AlternationOptions {
  /// The barrier method of each half-step. Its gap_tolerance is the floor of every step's.
  BarrierOptions barrier;
  /// Rounds (each two half-steps). ≥ 1.
  int max_rounds = 30;
  /// Max-margin mode: stop when a round improves the margin t by less than this, relative to
  /// |t| (plus 10⁻³ of |t| after the first round: t may pass through 0). Relative to t itself
  /// because near the edge of feasibility t is orders of magnitude below its size elsewhere and
  /// still improves by a large fraction each round. > 0.
  double margin_tolerance = 1e-2;
  /// Min mode: the same test on the objective f (γ² for min γ: 2·10⁻³ on γ² is 10⁻³ on γ). > 0.
  double objective_tolerance = 2e-3;
  /// Barrier gap tolerance of each half-step (the larger of this and barrier.gap_tolerance):
  /// coarser steps are cheaper and the next step starts from them. > 0.
  double step_gap_tolerance = 1e-5;
  /// Warm half-steps start at the previous margin less this fraction of (1 + |margin|), with the
  /// barrier weight fitted to that point (BarrierOptions::fit_initial_weight). > 0.
  double warm_backoff = 1e-4;

  bool IsValid(std::string* why) const;
};

/// Ipopt's own settings.
struct IpoptOptions {
  /// Ipopt's max_iter. ≥ 0 (0 evaluates the start and stops).
  int max_iterations = 300;
  /// Ipopt's tol (relative KKT tolerance of the scaled problem). > 0.
  double tolerance = 1e-8;
  /// Ipopt's acceptable_tol: a point this good, held for acceptable_iterations, is accepted. > 0.
  double acceptable_tolerance = 1e-6;
  /// Ipopt's acceptable_iter. ≥ 0.
  int acceptable_iterations = 10;
  /// Ipopt's constr_viol_tol (absolute, unscaled). > 0.
  double constraint_violation_tolerance = 1e-9;
  /// Ipopt's own max_cpu_time in s; 0 = none (the default). Time limits of tausynth's calls are
  /// wall-clock and reach Ipopt through its intermediate callback, not through this. ≥ 0.
  double max_cpu_time_s = 0.0;
  /// Ipopt's print_level, 0 (silent) to 12.
  int print_level = 0;
  /// Ipopt's mu_strategy: "monotone" or "adaptive".
  std::string mu_strategy = "adaptive";
  /// Ipopt's linear_solver ("mumps" is what the Debian build has).
  std::string linear_solver = "mumps";
  /// A warm start: the start is trusted (small bound_push/bound_frac and mu_init), so Ipopt
  /// does not move a good previous solution far from where it was. The backend also sets it for
  /// a solve its caller marks warm.
  bool warm_start = false;

  bool IsValid(std::string* why) const;
};

/// Options of the Ipopt backend: the slack-factor NLP over Cholesky factors of DESIGN.md.
struct IpoptBackendOptions {
  /// Ipopt's own settings.
  IpoptOptions ipopt;
  /// Lower bound on diag(S_k) of every slack factor. 0 (default) removes the sign symmetry of
  /// the columns of S_k (S and S·diag(±1) give the same S Sᵀ), whose branch points S_ii = 0 are
  /// where an active inequality ends up; −∞ leaves the diagonal free. Measured: the BRL converges
  /// in ~30 iterations with free diagonals and ~10× more with diag(S) ≥ 0; Theorem 1 is the
  /// other way round (free diagonals stall at t = 0). A problem that declares itself a
  /// synthesis LMI in (L, V) (LmiProblem::SetFreeSlackDiagonals, the BRL) gets free diagonals.
  double slack_diagonal_lower = 0.0;
  /// Parameterise every variable the problem declares positive definite (LmiProblem::
  /// DeclarePositiveDefinite) as C Cᵀ, C lower-triangular with diag(C) ≥ cholesky_delta (an
  /// Ipopt bound), as DESIGN.md's formulation; false: solve the problem's own variables.
  bool cholesky_factors = true;
  /// Lower bound on diag of every Cholesky factor. > 0.
  double cholesky_delta = 1e-7;

  bool IsValid(std::string* why) const;
};

/// Options of the SDP-solver backends (CSDP, DSDP, SDPA: solver_types.h, Backend): the convex
/// LMIs as a block SDP in the form min cᵀy s.t. F₀ + Σ y_i F_i ⪰ 0, solved by a primal–dual
/// interior-point method of the library to its global optimum.
struct SdpOptions {
  /// Cap on the solver's interior-point iterations. ≥ 1.
  int max_iterations = 100;
  /// Relative duality gap at which the solver stops (CSDP objtol, DSDP gap tolerance, SDPA
  /// epsilonStar). > 0.
  double gap_tolerance = 1e-8;
  /// Relative primal and dual infeasibility accepted at the end (CSDP axtol and atytol, DSDP
  /// r tolerance, SDPA epsilonDash). > 0.
  double feasibility_tolerance = 1e-8;

  bool IsValid(std::string* why) const;
};

}  // namespace tausynth::synth
