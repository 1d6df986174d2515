// Min γ on top of the max-margin solves: a max-margin phase at a γ with a positive margin, then
// minimise γ² from there (twice, the disturbance row rescaled by the γ found), then re-centre
// the point on the margin floor by max-margin solves at slightly larger γ.

#include <cmath>
#include <limits>
#include <stdexcept>

#include "methods/lmi_driver.h"

namespace tausynth::synth {

namespace {

// The min-γ point of a convex condition in the coordinates of its Lyapunov matrix
// (PlantScaling::LyapunovCoordinates), when that matrix is ill-conditioned (λ_min < 1e-6 λ_max):
// there the min-γ solve itself stalls above the optimum (its margin is capped by λ_min(L)), and
// the probes that bisect towards it are thin. A second MinGamma on the transformed plant, from
// the point mapped there, is mapped back and re-certified in the original coordinates. Returns
// false when there is nothing to do.
bool MinGammaInLyapunovCoordinates(const LmiFormulation& f, const Plant& plant, const ConditionSpec& spec,
                                   const DesignOptions& o, const StopToken& stop, const DesignResult& r,
                                   DesignResult* out) {
  if (!r.certificate.count("L") || r.certificate.at("L").rows() != plant.n()) return false;
  PlantScaling lc;
  if (!IllConditionedLyapunovCoordinates(r, Eigen::VectorXd::Ones(plant.m()), &lc)) return false;
  const Plant pz = lc.ToScaled(plant);
  ConditionSpec sz = spec;
  if (spec.K_fixed.size()) sz.K_fixed = lc.GainToScaled(spec.K_fixed);
  DesignResult wz = r;
  wz.K = lc.GainToScaled(r.K);
  wz.certificate = MapCertificate(r.certificate, lc, true);
  DesignResult z = MinGammaLmi(f, pz, sz, o, &wz, stop, false);
  if (!std::isfinite(z.gamma) || z.K.size() == 0 || !z.K.allFinite()) return false;
  DesignResult back = std::move(z);
  back.K = lc.GainToOriginal(back.K);
  back.certificate = MapCertificate(back.certificate, lc, false);
  f.Certify(plant, spec, o.certificate, &back);
  *out = std::move(back);
  return true;
}

}  // namespace

DesignResult MinGammaLmi(const LmiFormulation& f, const Plant& plant, ConditionSpec spec, const DesignOptions& o,
                         const DesignResult* warm, const StopToken& stop, bool lyapunov_pass) {
  const auto t0 = DesignClock::now();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  DesignSummary total;
  if (plant.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  double gamma = o.min_gamma_start > 0.0 ? o.min_gamma_start
                 : (warm && std::isfinite(warm->gamma) && warm->gamma > 0.0) ? warm->gamma * 1.05
                                                                             : 10.0;
  // The call's stop ends every phase; the best point so far is returned as kTimeLimit.
  bool timed_out = false;
  auto out_of_time = [&] { return timed_out = timed_out || stop.StopRequested(); };
  // Phase 1: a max-margin solve at a γ where the margin is positive (×10 until it is).
  DesignResult phase1;
  for (int k = 0; k < 5 && !out_of_time(); ++k) {
    ConditionSpec s1 = spec;
    s1.min_gamma = false;
    s1.gamma = gamma;
    s1.gamma_ref = gamma;
    DesignSummary t1;
    phase1 = SolveLmi(f, plant, s1, o, k == 0 ? warm : nullptr, stop, t0, &t1);
    total.Accumulate(t1);
    if (std::isfinite(phase1.margin.raw) && phase1.margin.raw > 0.0) break;
    gamma *= 10.0;
  }
  // No positive margin up to γ₀ 10⁴: the condition is infeasible at every γ (its margin grows
  // with γ to a limit, which is then ≤ 0), and phases 2 and 3 would probe up to 10³ γ from a
  // point that is not strictly feasible. The first phase's point is the (uncertified) answer.
  if (!(std::isfinite(phase1.margin.raw) && phase1.margin.raw > 0.0) && !timed_out) {
    phase1.summary.SetCounts(total);
    phase1.summary.wall_time_s = std::chrono::duration<double>(DesignClock::now() - t0).count();
    return phase1;
  }
  spec.min_gamma = true;
  spec.gamma = kNaN;
  DesignOptions o2 = o;
  o2.brl_seed = false;
  o2.random_starts = 0;
  o2.seed_gains.clear();
  // The margin floor must leave the first phase's point strictly feasible, and it must be small
  // against the margins the problem can reach at all: some plants (large γ, small L) have
  // margins ~1e-5 even well above the optimal γ. The point on the floor is re-centred below.
  if (std::isfinite(phase1.margin.raw) && phase1.margin.raw > 0.0)
    o2.min_gamma_margin = std::min(o.min_gamma_margin, 1e-3 * phase1.margin.raw);
  // Phase 2: minimise γ², then again with the disturbance row rescaled by the γ found
  // (γ_ref = γ), so that the margin floor t_min is relative to the final γ² and not to the
  // first phase's.
  DesignResult r = phase1;
  DesignResult last = phase1;
  double ref = gamma;
  for (int pass = 0; pass < 3 && !out_of_time(); ++pass) {
    spec.gamma_ref = ref;
    DesignSummary t2;
    DesignResult cand = SolveLmi(f, plant, spec, o2, &last, stop, t0, &t2);
    total.Accumulate(t2);
    if (cand.certified && (!r.certified || cand.gamma <= r.gamma)) r = cand;
    if (!std::isfinite(cand.gamma) || !(cand.gamma > 0.0)) break;
    const bool settled = std::abs(cand.gamma - ref) < 1e-3 * ref;
    last = cand;
    ref = cand.gamma;
    if (settled && cand.certified) break;
  }
  // Phase 3: the min-γ point sits on the margin floor, where the certificate (the (7), (8) form
  // in particular, and its 1e-7 resolution on badly balanced blocks) can fail; the certified
  // γ is then sought by max-margin solves between the reached γ and a certified one: first
  // upward in growing steps until one certifies, then bisection to min_gamma_tolerance. So the
  // answer is the smallest certified γ to that tolerance, never a fallback of the first phase.
  auto probe = [&](double g) {
    ConditionSpec s3 = spec;
    s3.min_gamma = false;
    s3.gamma = g;
    s3.gamma_ref = g;
    DesignSummary t3;
    DesignResult c3 = SolveLmi(f, plant, s3, o2, r.certified ? &r : &last, stop, t0, &t3);
    total.Accumulate(t3);
    return c3;
  };
  const double tol = o.min_gamma_tolerance;
  if (std::isfinite(last.gamma) && last.gamma > 0.0 && !(r.certified && r.gamma <= last.gamma * (1.0 + tol))) {
    double lo = last.gamma;  // not certified (or the reached γ)
    double hi = r.certified ? r.gamma : std::numeric_limits<double>::infinity();  // certified
    auto step = [&](double g) {
      DesignResult c = probe(g);
      if (c.certified) {
        hi = g;
        r = std::move(c);
      } else {
        lo = g;
      }
    };
    // Upward: γ (1 + u) with u = 1e-3, 4e-3, 1.6e-2, … until one certifies; then bisection.
    for (double u = 1e-3; !std::isfinite(hi) && u < 1e3 && !out_of_time(); u *= 4.0) step(last.gamma * (1.0 + u));
    for (int k = 0; k < 40 && std::isfinite(hi) && hi - lo > tol * hi && !out_of_time(); ++k) step(0.5 * (lo + hi));
  }
  if (!r.certified && phase1.certified) r = phase1;
  const bool convex = f.convex() && IsGlobalConvexBackend(o.backend);
  if (lyapunov_pass && convex && !out_of_time()) {
    const DesignResult& from = r.certified ? r : last;
    DesignResult z;
    if (MinGammaInLyapunovCoordinates(f, plant, spec, o, stop, from, &z)) {
      total.Accumulate(z.summary);
      if (z.certified && (!r.certified || z.gamma < r.gamma)) r = std::move(z);
    }
  }
  double reached = kNaN;  // the smallest γ of a min-γ pass whose point kept a positive margin
  for (const DesignResult* c : {&last, &r})
    if (std::isfinite(c->gamma) && c->gamma > 0.0 && std::isfinite(c->margin.raw) && c->margin.raw > 0.0 &&
        !(c->gamma >= reached))
      reached = c->gamma;
  r.summary.solver_min_gamma = reached;
  r.summary.SetCounts(total);
  r.summary.wall_time_s = std::chrono::duration<double>(DesignClock::now() - t0).count();
  if (out_of_time()) MarkStopped(stop, &r.summary);
  return r;
}

}  // namespace tausynth::synth
