#pragma once
// The multi-start driver behind every entry point of design.h: balance the plant, model the
// condition (condition.h), generate starts (starts.h), solve each with the selected backend,
// certify in the original coordinates, keep the best. And the min-γ procedure on top of it.

#include <chrono>
#include <vector>

#include "condition.h"
#include "tausynth/synth/barrier_backend.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/plant_scaling.h"

namespace tausynth::synth {

using DesignClock = std::chrono::steady_clock;

// Solves spec (original coordinates in spec.K_fixed) from the starts of its method. Counts are
// added to *total; the result's summary holds the totals of the call (and wall time from t0).
DesignResult SolveCondition(const Plant& plant, ConditionSpec spec, const DesignOptions& o,
                            const DesignResult* warm, DesignClock::time_point t0, DesignSummary* total);

// Min γ: a max-margin phase at a γ with a positive margin, then minimise γ² from there, then
// re-centre by max-margin solves at slightly larger γ (min_gamma.cc).
// A convex condition whose certified point has an ill-conditioned Lyapunov matrix is then
// minimised again in that matrix's coordinates (lyapunov_pass; min_gamma.cc).
DesignResult MinGamma(const Plant& plant, ConditionSpec spec, const DesignOptions& o, const DesignResult* warm,
                      bool lyapunov_pass = true);

// The BRL gains designed just above the delay-free optimum γ₀, at γ₀ (1 + u), u = 1e-3 … 1
// (theorem1_min_gamma.cc): the certified ones, their solves added to *spent.
struct BrlRung {
  double gamma;
  Eigen::MatrixXd K;
};
std::vector<BrlRung> BrlGainLadder(const Plant& plant, const DesignOptions& o, DesignSummary* spent);

// Theorem 1 min γ at τ̄ by fixed-gain min-γ solves of those gains (theorem1_min_gamma.cc): the
// best certified one, re-checked as a Theorem 1 certificate, or an uncertified result. Rungs at
// or above gamma_above are skipped; the solves are added to *spent.
DesignResult Theorem1MinGammaFromBrlGains(const Plant& plant, double tau_bar_s, const DesignOptions& o,
                                          const std::vector<BrlRung>& rungs, double gamma_above,
                                          DesignSummary* spent);

// The matrices of a result (P, X, Y, Z, Q; L, V) mapped into the coordinates of sc (to_scaled)
// or back into the original ones; the derived L-form is left out (Certify adds it).
MatrixMap MapCertificate(const MatrixMap& c, const PlantScaling& sc, bool to_scaled);
// Certifies r (K, γ and the matrices of its certificate, original coordinates) for spec's
// condition: adds P = L⁻¹ (BRL) or the L-form (Theorem 1, fixed gain), and sets checks,
// gain_consistency, certified and certificate_message.
void Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o, DesignResult* r);

// The Lyapunov coordinates (PlantScaling::LyapunovCoordinates, inputs scaled by `inputs`) of the
// L of r's certificate, when that L is finite and ill-conditioned enough for them to pay
// (λ_min < 1e-6 λ_max). False otherwise.
bool IllConditionedLyapunovCoordinates(const DesignResult& r, const Eigen::VectorXd& inputs, PlantScaling* lc);

// Seconds left of the call's time limit (+∞ without one).
double RemainingTime(const DesignOptions& o, DesignClock::time_point t0);

// The DesignSummary of one backend solve (solves = 1; its iterations counted as Newton steps
// or Ipopt iterations by backend), labelled with its start.
DesignSummary SummaryOfSolve(const BackendSummary& bs, const std::string& start);
// A convex LmiProblem by the barrier backend. The certificate tests the Jacobi-scaled
// eigenvalues λ_max(D G D): when the blocks differ in size by orders of magnitude a positive
// margin t can still be below that test's resolution, so a max-margin point is re-solved for
// the margin weighted by |diag G_k| at that point, a few times (the weights move with the
// point), kept while it helps.
// barrier_options (may be null: o.barrier) replace the barrier's options; the re-weighting
// stops once the Jacobi-scaled λ_max is below −enough (0: 1e3 · eps_scaled), and runs only for
// a margin above reweight_above.
BackendSummary SolveConvexProblem(const LmiProblem& lmi, const Eigen::VectorXd& x0, const DesignOptions& o,
                                  Eigen::VectorXd* x, const BarrierOptions* barrier_options = nullptr,
                                  double enough = 0.0, double reweight_above = 0.0);
// λ_max of the Jacobi-scaled blocks D G_k D (D = diag|G_ii|^{−1/2}), the quantity the
// certificate tests, and the weights |diag G_k| for a re-weighted solve.
double JacobiWorst(const LmiProblem& lmi, const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>* w);

// spec fields that follow from the options (parameterisation, δ, t_min).
void ApplyOptions(const DesignOptions& o, ConditionSpec* spec);

}  // namespace tausynth::synth
