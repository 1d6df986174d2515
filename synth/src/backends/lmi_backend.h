#pragma once
// One interface for every way of solving an LmiProblem (modelling/lmi_problem.h), and the
// factory that picks one:
//
//  - BarrierBackend (barrier_backend.h): dense log-barrier Newton method; convex problems only
//    (every block affine), to their global optimum;
//  - IpoptBackend (ipopt_backend.h): the slack-factor NLP G_k + t I + S_k S_kᵀ = 0 over Cholesky
//    factors, solved by Ipopt with exact derivatives; any polynomial problem, locally;
//  - CsdpBackend, DsdpBackend, SdpaBackend (sdp_backends.h): the convex problem as a block SDP
//    (sdp_form.h) solved by a Debian SDP library, each an optional dependency;
//  - BilinearAlternation (bilinear_alternation.h): a bilinear problem (its alternation groups)
//    by alternating its two convex halves, each solved by a convex backend.
//
// A point x of the problem holds its modelling variables and the margin t; a backend returns
// the point it ended at (x0 when it could not move) and a BackendSummary. A solve that ends
// badly is a status in the summary; an invalid call (sizes, options, a problem the backend
// cannot take, a request for a capability it lacks) throws std::invalid_argument. No backend
// certifies anything: the certificate checks do. Every backend checks the request's stop token
// in each iteration (before and after the solve for one that is not interruptible,
// BackendCapabilities) and ends with kTimeLimit (deadline) or kUserStop (cancellation).

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "modelling/lmi_problem.h"
#include "tausynth/synth/backend_options.h"
#include "tausynth/synth/solver_types.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// What a backend can do beyond a plain solve.
struct BackendCapabilities {
  bool polynomial = false;       // takes blocks of any degree (else affine only)
  bool margin_weights = false;   // SolveRequest::margin_weights
  bool fixed_variables = false;  // SolveRequest::fixed
  bool accept = false;           // SolveRequest::accept and stop_when_infeasible
  // The stop token is checked in every iteration; false: only before and after the solve (a
  // library without a per-iteration hook, e.g. SDPA: sdp_backends.h).
  bool interruptible = true;
};

// Per-solve extensions of a request (each needs its capability).
struct SolveRequest {
  // Max-margin mode: one positive vector per inequality, of its size; the margin is measured as
  // G_k ≺ −t diag(w_k) instead of −t I. With w_k = |diag G_k| of a previous point this
  // maximises the Jacobi-scaled margin that the certificate tests. The returned margin is
  // t · min_k min(w_k).
  const std::vector<Eigen::VectorXd>* margin_weights = nullptr;
  // One flag per variable: flagged variables stay at their x0 values and the blocks need only
  // be affine in the others (one half-step of the alternation).
  const std::vector<bool>* fixed = nullptr;
  // Max-margin mode: called with the current point (its margin entry set) after each centring;
  // true ends the solve as converged (the point is good enough for the caller).
  std::function<bool(const Eigen::VectorXd&)> accept;
  // Max-margin mode: end (kLocallyInfeasible) as soon as the largest margin is proven negative.
  bool stop_when_infeasible = false;
  // x0 is the optimum of a nearby problem (a continuation): backends that can, trust it.
  bool warm = false;
  // Deadline and cancellation, checked every iteration.
  StopToken stop;
  // Events of kind "iteration" during long solves (throttled by the caller's sink).
  ProgressSink progress;
};

class LmiBackend {
 public:
  virtual ~LmiBackend() = default;
  // The backend the user chose that does the work.
  virtual Backend kind() const = 0;
  virtual BackendCapabilities capabilities() const = 0;
  // Solves `problem` (finalized) from x0 (size problem.variables().size()). *x receives the
  // final point, with its margin entry set to the margin the backend can vouch for.
  virtual BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                               const SolveRequest& request = {}) const = 0;
};

// The settings of every backend, as DesignOptions holds them.
struct BackendSettings {
  Backend backend = Backend::kBarrier;
  BarrierOptions barrier;
  AlternationOptions alternation;
  IpoptBackendOptions ipopt;
  SdpOptions sdp;
};

// The solver for `problem`: a convex problem (every block affine) goes to the chosen backend; a
// bilinear one (alternation groups, blocks of degree 2) to Ipopt's NLP when Ipopt is chosen,
// else to the alternation of its convex halves by the chosen backend. Throws
// std::invalid_argument for a problem no backend of the choice takes (a polynomial problem
// without alternation groups and a convex-only choice).
std::unique_ptr<LmiBackend> MakeBackend(const LmiProblem& problem, const BackendSettings& settings);

// The convex backend of a choice, for problems the caller knows to be convex.
std::unique_ptr<LmiBackend> MakeConvexBackend(const BackendSettings& settings);

}  // namespace tausynth::synth
