#pragma once
// The multi-start driver of every LMI method (lmi_condition.h): balance the plant, model the
// condition, generate the formulation's starts, solve each with the backend the factory picks,
// certify in the original coordinates, keep the best. And the min-γ procedure on top of it
// (lmi_min_gamma.cc). Every backend solve goes through RunSolve, which counts it: one "solve"
// progress event per solve, as many as the summaries' `solves`.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "backends/lmi_backend.h"
#include "methods/lmi_condition.h"
#include "modelling/plant_scaling.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {

using DesignClock = std::chrono::steady_clock;

// Solves spec (a given gain in spec.K_fixed, original coordinates) from the formulation's starts.
// Counts are added to *total; the result's summary holds the totals of the call (wall time
// from t0). The stop token ends the call (termination kTimeLimit or kUserStop).
DesignResult SolveLmi(const LmiFormulation& f, const Plant& plant, ConditionSpec spec, const DesignOptions& o,
                      const DesignResult* warm, const StopToken& stop, DesignClock::time_point t0,
                      DesignSummary* total);

// Min γ: a max-margin phase at a γ with a positive margin, then minimise γ² from there, then
// re-centre by max-margin solves at slightly larger γ (lmi_min_gamma.cc). A convex condition
// whose certified point has an ill-conditioned Lyapunov matrix is then minimised again in that
// matrix's coordinates (lyapunov_pass).
DesignResult MinGammaLmi(const LmiFormulation& f, const Plant& plant, ConditionSpec spec, const DesignOptions& o,
                         const DesignResult* warm, const StopToken& stop, bool lyapunov_pass = true);

// Per-solve extensions of RunSolve.
struct SolveTweaks {
  // Max-margin: end the solve once accept(x) (backends with the capability; lmi_backend.h).
  std::function<bool(const Eigen::VectorXd&)> accept;
  bool stop_when_infeasible = false;
  // x0 is a previous optimum (a continuation).
  bool warm = false;
  // The Jacobi re-weighting of a convex max-margin solve (backends with margin weights): it
  // stops once the Jacobi-scaled λ_max is below −enough (0: 1e3 · eps_scaled), and runs only for
  // a margin above reweight_above.
  double enough = 0.0;
  double reweight_above = 0.0;
  // A label for the "solve" progress event (the start, the piece).
  std::string label;
};

// One counted backend solve of `lmi` from x0 by the factory's backend for it. The certificate
// tests the Jacobi-scaled eigenvalues λ_max(D G D): when the blocks differ in size by orders of
// magnitude a positive margin t can still be below that test's resolution, so a convex
// max-margin point is re-solved for the margin weighted by |diag G_k| at that point, a few
// times (the weights move with the point), kept while it helps (backends with margin weights).
BackendSummary RunSolve(const LmiProblem& lmi, const Eigen::VectorXd& x0, const DesignOptions& o,
                        const StopToken& stop, Eigen::VectorXd* x, const SolveTweaks& tweaks = {});

// λ_max of the Jacobi-scaled blocks D G_k D (D = diag|G_ii|^{−1/2}), the quantity the
// certificate tests, and the weights |diag G_k| for a re-weighted solve.
double JacobiWorst(const LmiProblem& lmi, const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>* w);

// The backend settings of the options.
BackendSettings SettingsOf(const DesignOptions& o);

// The matrices of a result (P, X, Y, Z, Q; L, V) mapped into the coordinates of sc (to_scaled)
// or back into the original ones; the derived L-form is left out (Certify adds it).
MatrixMap MapCertificate(const MatrixMap& c, const PlantScaling& sc, bool to_scaled);

// The Lyapunov coordinates (PlantScaling::LyapunovCoordinates, inputs scaled by `inputs`) of the
// L of r's certificate, when that L is finite and ill-conditioned enough for them to pay
// (λ_min < 1e-6 λ_max). False otherwise.
bool IllConditionedLyapunovCoordinates(const DesignResult& r, const Eigen::VectorXd& inputs, PlantScaling* lc);

// The DesignSummary of one backend solve (solves = 1; its iterations counted as Newton steps
// or Ipopt iterations by backend), labelled with its start.
DesignSummary SummaryOfSolve(const BackendSummary& bs, const std::string& start);

// The stop token of an entry point's call: the options' own, narrowed by their time limit.
// Inside a call, the token is passed down (and narrowed with WithTimeLimit where a stage gets a
// share of the time); options.time_limit_s is read only here.
StopToken CallStop(const DesignOptions& o);

// The termination of a call the token stopped: kUserStop for a cancellation, else kTimeLimit.
SolveTermination StoppedTermination(const StopToken& stop);

// Sets r's termination to the token's stop (and says so in the message) if the token stopped.
void MarkStopped(const StopToken& stop, DesignSummary* s);

}  // namespace tausynth::synth
