// Theorem 1's min γ (theorem1_min_gamma.h).
//
// From the delay-free optimum's gains. At τ̄ → 0 the Theorem 1 conditions with K fixed, (27)
// and (19), tend to the bounded-real lemma of that K: (27) is its (1,1) part plus τ̄ (X + Fᵀ Z F)
// by a Schur complement. So a gain K_b that the BRL certifies at γ_b has, at small τ̄, a
// fixed-gain min γ close to γ_b. The ladder γ_b = γ₀ (1 + u) above the BRL optimum γ₀ gives one
// convex fixed-gain min-γ solve per rung; the best certified rung is a Theorem 1 certificate
// (the same inequalities, K fixed), and it warm-starts the bilinear min-γ, which may still move
// K. This is what makes the Theorem 1 answer tend to γ₀ as τ̄ → 0 instead of stalling where the
// bilinear search from its own starts stops.

#include "methods/theorem1/theorem1_min_gamma.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "methods/brl/brl_formulation.h"
#include "methods/theorem1/theorem1_formulation.h"
#include "tausynth/sim/spectra.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(DesignClock::time_point t0) { return std::chrono::duration<double>(DesignClock::now() - t0).count(); }

// A BRL gain certified at γ.
struct BrlRung {
  double gamma;
  Eigen::MatrixXd K;
};

// The BRL gains designed just above the delay-free optimum γ₀, at γ₀ (1 + u), u = 1e-3 … 1: the
// certified ones, their solves added to *spent.
std::vector<BrlRung> BrlGainLadder(const Plant& plant, const DesignOptions& o, const StopToken& stop,
                                   DesignSummary* spent) {
  std::vector<BrlRung> rungs;
  const BrlFormulation brl;
  ConditionSpec opt_spec;
  const DesignResult opt = MinGammaLmi(brl, plant, opt_spec, o, nullptr, stop);
  spent->Accumulate(opt.summary);
  if (!opt.certified || !(opt.gamma > 0.0)) return rungs;
  for (double u : {1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0}) {
    if (stop.StopRequested()) break;
    ConditionSpec s;
    s.gamma = opt.gamma * (1.0 + u);
    s.gamma_ref = s.gamma;
    DesignSummary t;
    const DesignResult k = SolveLmi(brl, plant, s, o, nullptr, stop, DesignClock::now(), &t);
    spent->Accumulate(t);
    if (k.certified) rungs.push_back({s.gamma, k.K});
  }
  return rungs;
}

// Theorem 1 min γ at τ̄ by fixed-gain min-γ solves of those gains: the best certified one,
// re-checked as a Theorem 1 certificate, or an uncertified result. Rungs at or above gamma_above
// are skipped; the solves are added to *spent.
DesignResult MinGammaFromBrlGains(const Plant& plant, double tau_bar_s, const DesignOptions& o,
                                  const std::vector<BrlRung>& rungs, double gamma_above, const StopToken& stop,
                                  DesignSummary* spent) {
  DesignResult best;
  const FixedGainFormulation fixed;
  for (const BrlRung& rung : rungs) {
    if (std::isfinite(gamma_above) && rung.gamma >= gamma_above) break;
    if (best.certified && rung.gamma >= best.gamma) break;  // a rung cannot certify below its own γ_b
    if (stop.StopRequested()) break;
    // The true norm of the rung's loop on [0, τ̄] (sim, at the grid's delays) is a lower bound
    // of any γ that Theorem 1 with K fixed certifies (the certificate is sound): a rung whose loop
    // is unstable there, or whose norm is already at the best γ, is skipped without a solve.
    // (A fixed-gain min γ of an infeasible rung escalates γ to 10⁵ and probes above it: 10 s at
    // 8 states.)
    const TrueNormFigures truth = EvaluateTrueNorm(plant, rung.K, kNaN, tau_bar_s);
    const double bound = best.certified ? std::min(best.gamma, gamma_above) : gamma_above;
    if (!(truth.max_norm < bound)) continue;
    ConditionSpec s;
    s.tau = tau_bar_s;
    s.K_fixed = rung.K;
    DesignResult c = MinGammaLmi(fixed, plant, s, o, nullptr, stop);
    spent->Accumulate(c.summary);
    if (!c.certified) continue;
    // The same inequalities with K fixed: re-checked as Theorem 1 from the matrices.
    const CertificateReport rep = CheckTheorem1(plant, c.K, c.gamma, tau_bar_s, c.certificate, o.certificate);
    if (!rep.certified) continue;
    c.method = "theorem1";
    c.checks = rep.checks;
    c.gain_consistency = rep.gain_consistency;
    c.certificate_message = rep.message;
    c.summary.start = "brl gain at gamma " + std::to_string(rung.gamma);
    if (!best.certified || c.gamma < best.gamma) best = std::move(c);
  }
  return best;
}

// Theorem 1 min γ at τ̄ by the bilinear search from warm (may be null), then from the delay-free
// optimum's gains, with which the answer tends to the BRL optimum as τ̄ → 0; the best rung
// warm-starts the bilinear search once more.
DesignResult MinGammaAt(const Plant& plant, double tau_bar_s, const DesignOptions& o, const std::vector<BrlRung>& rungs,
                        const DesignResult* warm, const StopToken& stop) {
  const auto t0 = DesignClock::now();
  const Theorem1Formulation t1;
  ConditionSpec spec;
  spec.tau = tau_bar_s;
  DesignResult r = MinGammaLmi(t1, plant, spec, o, warm, stop);
  DesignSummary spent;
  if (!stop.StopRequested()) {
    DesignResult ladder = MinGammaFromBrlGains(plant, tau_bar_s, o, rungs, r.certified ? r.gamma : INFINITY, stop, &spent);
    if (ladder.certified && (!r.certified || ladder.gamma < r.gamma)) {
      DesignResult w = MinGammaLmi(t1, plant, spec, o, &ladder, stop);
      spent.Accumulate(w.summary);
      const DesignSummary kept = r.summary;
      r = w.certified && w.gamma <= ladder.gamma ? std::move(w) : std::move(ladder);
      r.summary.SetCounts(kept);
    }
  }
  r.summary.Accumulate(spent);
  r.summary.wall_time_s = Since(t0);
  return r;
}

// MinGammaAt, continued from 10 τ̄ at small τ̄.
DesignResult MinGammaByContinuation(const Plant& plant, double tau_bar_s, const DesignOptions& o,
                                    const std::vector<BrlRung>& rungs, const DesignResult* warm, const StopToken& stop) {
  // Small τ̄ (against the plant's fastest time scale 1/ρ(A)): the Lyapunov–Krasovskii matrices
  // X, Z grow like 1/τ̄ and the min-γ NLP started cold stalls (the quarter car at τ̄ = 10 µs stayed
  // at the first phase's γ = 10). But a Theorem 1 point at τ̄₁ > τ̄ is strictly feasible at τ̄ with
  // the same matrices: (27) is (1,1)-terms + τ̄ (X + Fᵀ Z F) by a Schur complement, with X ⪰ 0 by
  // (19) and Z ≻ 0, so it only improves as τ̄ decreases. Hence a continuation: the min-γ design at
  // 10 τ̄ (recursively, up to τ̄ ρ(A) ≥ 0.01) is the warm start, and the answer at τ̄ is never
  // worse than at 10 τ̄.
  double omega = sim::SpectralRadius(plant.A);
  if (!(omega > 0.0)) omega = plant.A.norm();
  if (warm || !(omega > 0.0 && tau_bar_s * omega < 0.01)) return MinGammaAt(plant, tau_bar_s, o, rungs, warm, stop);
  const DesignResult coarse = MinGammaByContinuation(plant, 10.0 * tau_bar_s, o, rungs, nullptr, stop);
  DesignResult r = MinGammaAt(plant, tau_bar_s, o, rungs, coarse.certified ? &coarse : nullptr, stop);
  if (coarse.certified) {
    // The coarse design's matrices, re-certified at τ̄ (they are feasible there, see above).
    const CertificateReport rep = CheckTheorem1(plant, coarse.K, coarse.gamma, tau_bar_s, coarse.certificate, o.certificate);
    if (rep.certified && (!r.certified || coarse.gamma < r.gamma)) {
      DesignResult c = coarse;
      c.tau_bar_s = tau_bar_s;
      c.checks = rep.checks;
      c.gain_consistency = rep.gain_consistency;
      c.certificate_message = rep.message;
      c.summary.start = "continuation from tau_bar = " + std::to_string(10.0 * tau_bar_s) + " s";
      c.summary.SetCounts(r.summary);
      c.summary.wall_time_s = r.summary.wall_time_s;
      r = std::move(c);
    }
  }
  r.summary.Accumulate(coarse.summary);
  r.summary.wall_time_s += coarse.summary.wall_time_s;
  return r;
}

}  // namespace

DesignResult Theorem1MinGamma(const Plant& plant, double tau_bar_s, const DesignOptions& o, const DesignResult* warm,
                              const StopToken& stop) {
  const auto t0 = DesignClock::now();
  // The BRL gains are the same at every level of the continuation: designed once, in at most
  // half of the call's time; the continuation gets what is left. A warm start (a continuation
  // of the caller's: a search or the frontier) replaces the ladder.
  DesignSummary brl;
  std::vector<BrlRung> rungs;
  if (!warm) rungs = BrlGainLadder(plant, o, stop.WithTimeLimit(0.5 * stop.RemainingSeconds()), &brl);
  DesignResult r = MinGammaByContinuation(plant, tau_bar_s, o, rungs, warm, stop);
  r.summary.Accumulate(brl);
  r.summary.wall_time_s = Since(t0);
  MarkStopped(stop, &r.summary);
  return r;
}

}  // namespace tausynth::synth
