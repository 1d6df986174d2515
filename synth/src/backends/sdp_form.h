#pragma once
// The convex case of an LmiProblem as a block SDP, for the SDP-library backends
// (sdp_backends.h). The problem is the barrier backend's (barrier_backend.h), with the same
// semantics:
//
//   max margin:  max t      s.t. −G_k(x) − t W_k ⪰ 0,      lower ≤ g(x) ≤ upper, simple bounds,
//   min mode:    min f(x)   s.t. −G_k(x) − t_min I ⪰ 0,    …  (f affine, e.g. γ²),
//
// with W_k = I, or diag(w_k) in max-margin mode with SolveRequest::margin_weights; variables
// flagged in SolveRequest::fixed held at their x0 values (the blocks need only be affine in
// the others); the bounds of t itself not imposed in max-margin mode (the barrier's
// semantics: t is bounded by the blocks and the scalar constraints, e.g. a trace
// normalisation). In the variables y (the free modelling variables that appear, and t in
// max-margin mode) that is the standard dual form
//
//   min cᵀy  s.t.  F_b(y) = F_b0 + Σ_i y_i F_bi ⪰ 0   (one matrix block per inequality),
//                  l_r(y) = l_r0 + Σ_i y_i l_ri ≥ 0    (LP rows: scalar constraints, bounds),
//
// which CSDP (Σ y_i A_i − C ⪰ 0 with A_i = F_i, C = −F_0), DSDP (C − Σ y_i A_i ⪰ 0 with
// A_i = −F_i, C = F_0, max −cᵀy) and SDPA (Σ F_i x_i − F_0 ⪰ 0 with F_0 = −F_0) take directly.
// The barrier's ball ‖y − y₀‖ < R (there so that the barrier is bounded below) is only
// binding when the problem is unbounded: the SDP backends solve without it and, when the
// library reports the problem unbounded (or a variable appears in no block), solve again
// inside the box |y_i − y₀_i| ≤ R/√N that the ball contains (AddBox).
//
// An SDP solver ends on the boundary of the feasible set (to its tolerance), unlike the
// barrier's interior points: the returned point's margin entry is therefore the margin its
// blocks actually have (SdpPoint), never the solver's t.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "backends/lmi_backend.h"

namespace tausynth::synth {

// One entry of a symmetric matrix by its lower triangle (row ≥ col, 0-based).
struct SdpEntry {
  int row = 0, col = 0;
  double value = 0.0;
};

struct SdpMatrixBlock {
  int m = 0;
  std::vector<SdpEntry> constant;                // F_0
  std::vector<std::vector<SdpEntry>> coef;       // F_i for each y index i (empty when absent)
};

struct SdpLpRow {
  double constant = 0.0;                         // l_0
  std::vector<std::pair<int, double>> coef;      // (y index, l_i)
};

struct SdpForm {
  std::vector<SdpMatrixBlock> blocks;            // the inequalities, in the problem's order
  std::vector<SdpLpRow> lp;
  Eigen::VectorXd c;                             // objective over y
  std::vector<int> globals;                      // y_i is x[globals[i]]
  int ty = -1;                                   // max-margin mode: the index of t in y
  Eigen::VectorXd y0;                            // the start (t as the barrier's start)
  bool boxed = false;                            // AddBox was applied
  int num_vars() const { return static_cast<int>(globals.size()); }
  // Whether every y index appears in some block or LP row (else the library cannot solve it
  // without the box).
  bool EveryVariableConstrained() const;
};

// Checks the call as every backend does (throws std::invalid_argument, prefixed by `who`):
// a finalized problem, sizes, a non-fixed margin, margin weights in max-margin mode only, no
// accept/stop_when_infeasible (the SDP backends lack that capability).
void CheckSdpCall(const LmiProblem& lmi, const Eigen::VectorXd& x0, const Eigen::VectorXd* x, const SolveRequest& r,
                  const std::string& who);

// The SDP of the problem at x0 (fixed variables at their x0 values). Throws
// std::invalid_argument when a block, constraint or the objective is not affine in the free
// variables.
SdpForm BuildSdpForm(const LmiProblem& lmi, const Eigen::VectorXd& x0, const SolveRequest& r, const std::string& who);

// Adds the LP rows |y_i − y0_i| ≤ R/√N, R = ball_radius_factor · (1 + ‖y0‖) (the barrier's
// ball, BarrierOptions::ball_radius_factor).
void AddBox(SdpForm* form, double ball_radius_factor);

// The point of y: x0 with the free variables from y and its margin entry set to the margin the
// blocks have at it (max-margin mode: min_k λ_min(W_k^{-½}(−G_k)W_k^{-½}), times min w when
// positive, as the barrier reports a weighted margin; min mode: min_k λ_min(−G_k)). Sets
// sum->margin and sum->objective.
void SdpPoint(const LmiProblem& lmi, const SdpForm& form, const Eigen::VectorXd& y, const SolveRequest& r,
              const Eigen::VectorXd& x0, Eigen::VectorXd* x, BackendSummary* sum);

// kTimeLimit or kUserStop for a stopped request.
SolveTermination StopTermination(const StopToken& stop);

// How a library's solve ended, in its own words mapped to these.
enum class SdpOutcome {
  kOptimal,         // solved to the tolerances
  kNearOptimal,     // a solution short of full accuracy (CSDP 3, SDPA pdFEAS/NOINFO near the end)
  kUnbounded,       // the problem (min cᵀy) is unbounded below: the library's other side infeasible
  kInfeasible,      // the LMIs cannot hold: the library's certificate of infeasibility
  kIterationLimit,  // the options' max_iterations
  kStopped,         // the stop token, inside the solve
  kFailed,          // numerical trouble of the library
};
struct SdpRun {
  SdpOutcome outcome = SdpOutcome::kFailed;
  std::string message;  // the library's status, for the summary
  int iterations = 0;
  Eigen::VectorXd y;    // the library's final y (empty if it has none)
};
using SdpLibrary = std::function<SdpRun(const SdpForm&, const SdpOptions&, const SolveRequest&)>;

// One solve of an SDP backend: checks the call, builds the form, checks the stop token before
// and after, runs the library (again inside the box if it reports the problem unbounded), maps
// its outcome to a SolveTermination and returns the point (SdpPoint; x0's for an infeasible
// problem or a library that returned no finite y).
BackendSummary SolveWithSdpLibrary(const LmiProblem& lmi, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                                   const SolveRequest& r, Backend kind, const SdpOptions& options,
                                   const SdpLibrary& library);

}  // namespace tausynth::synth
