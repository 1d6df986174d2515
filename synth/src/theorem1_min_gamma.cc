// Theorem 1 min γ from the delay-free optimum's gains (solve_condition.h).
//
// At τ̄ → 0 the Theorem 1 conditions with K fixed, (27) and (19), tend to the bounded-real
// lemma of that K: (27) is its (1,1) part plus τ̄ (X + Fᵀ Z F) by a Schur complement. So a gain
// K_b that the BRL certifies at γ_b has, at small τ̄, a fixed-gain min γ close to γ_b. The
// ladder γ_b = γ₀ (1 + u) above the BRL optimum γ₀ gives one convex fixed-gain min-γ solve
// per rung; the best certified rung is a Theorem 1 certificate (the same inequalities, K
// fixed), and it warm-starts the bilinear min-γ, which may still move K. This is what makes the
// Theorem 1 answer tend to γ₀ as τ̄ → 0 instead of stalling where the bilinear search from its
// own starts stops.

#include <cmath>
#include <vector>

#include "solve_condition.h"

namespace tausynth::synth {

std::vector<BrlRung> BrlGainLadder(const Plant& plant, const DesignOptions& o, DesignSummary* spent) {
  const auto t0 = DesignClock::now();
  std::vector<BrlRung> rungs;
  DesignOptions ob = o;
  const DesignResult opt = DesignMinGamma(plant, Method::kBrl, 0.0, ob);
  spent->Accumulate(opt.summary);
  if (!opt.certified || !(opt.gamma > 0.0)) return rungs;
  for (double u : {1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0}) {
    // Within the caller's time limit (o.time_limit_s, the whole ladder; 0 = none).
    if (o.time_limit_s > 0.0) {
      ob.time_limit_s = RemainingTime(o, t0);
      if (ob.time_limit_s <= 0.0) break;
    }
    const double gb = opt.gamma * (1.0 + u);
    const DesignResult k = Design(plant, Method::kBrl, gb, 0.0, ob);
    spent->Accumulate(k.summary);
    if (k.certified) rungs.push_back({gb, k.K});
  }
  return rungs;
}

DesignResult Theorem1MinGammaFromBrlGains(const Plant& plant, double tau_bar_s, const DesignOptions& o,
                                          const std::vector<BrlRung>& rungs, double gamma_above,
                                          DesignSummary* spent) {
  const auto t0 = DesignClock::now();
  DesignResult best;
  for (const BrlRung& rung : rungs) {
    if (std::isfinite(gamma_above) && rung.gamma >= gamma_above) break;
    if (best.certified && rung.gamma >= best.gamma) break;  // a rung cannot certify below its own γ_b
    const double remaining = RemainingTime(o, t0);
    if (remaining <= 0.0) break;
    DesignOptions of = o;
    if (std::isfinite(remaining)) of.time_limit_s = remaining;
    DesignResult c = AnalyzeFixedGainMinGamma(plant, rung.K, tau_bar_s, of);
    spent->Accumulate(c.summary);
    if (!c.certified) continue;
    // The same inequalities with K fixed: re-checked as Theorem 1 from the matrices.
    const CertificateReport rep = CheckTheorem1(plant, c.K, c.gamma, tau_bar_s, c.certificate, o.certificate);
    if (!rep.certified) continue;
    c.method = Method::kTheorem1;
    c.checks = rep.checks;
    c.gain_consistency = rep.gain_consistency;
    c.certificate_message = rep.message;
    c.summary.start = "brl gain at gamma " + std::to_string(rung.gamma);
    if (!best.certified || c.gamma < best.gamma) best = std::move(c);
  }
  return best;
}

}  // namespace tausynth::synth
