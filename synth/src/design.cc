// The public design API (design.h): argument checks, then the multi-start driver of
// solve_condition.cc or the min-γ procedure of min_gamma.cc.

#include "tausynth/synth/design.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"
#include "solve_condition.h"
#include "tausynth/synth/true_norm_design.h"

namespace tausynth::synth {
namespace {

void CheckCommon(const Plant& plant, const DesignOptions& o) {
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
}
void CheckGamma(double gamma) {
  if (!(gamma > 0.0) || !std::isfinite(gamma)) throw std::invalid_argument("gamma must be > 0 and finite");
}
void CheckTau(double tau) {
  if (!(tau > 0.0) || !std::isfinite(tau)) throw std::invalid_argument("tau_bar_s must be > 0 and finite");
}
void CheckGain(const Plant& plant, const Eigen::MatrixXd& K) {
  if (K.rows() != plant.m() || K.cols() != plant.n() || !K.allFinite())
    throw std::invalid_argument("K must be m x n and finite");
}

}  // namespace

std::string ToString(Method m) {
  switch (m) {
    case Method::kTheorem1: return "theorem1";
    case Method::kBrl: return "brl";
    case Method::kFixedGain: return "fixed_gain";
    case Method::kBesselLegendre: return "bessel_legendre";
  }
  return "theorem1";
}

Method MethodFromString(const std::string& s) {
  return roads::EnumFromString(s, {Method::kTheorem1, Method::kBrl, Method::kFixedGain, Method::kBesselLegendre},
                               ToString, "method");
}

bool DesignOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  std::string sub;
  if (backend != Backend::kBarrier && backend != Backend::kIpopt)
    return fail("options.backend must be barrier or ipopt (the alternation is how barrier solves Theorem 1)");
  if (!barrier.IsValid(&sub)) return fail("options.barrier." + sub);
  if (!alternation.IsValid(&sub)) return fail("options.alternation." + sub);
  if (!ipopt.IsValid(&sub)) return fail("options.ipopt." + sub);
  if (!certificate.IsValid(&sub)) return fail("options." + sub);
  if (!(cholesky_delta > 0.0) || !std::isfinite(cholesky_delta)) return fail("options.cholesky_delta must be > 0");
  if (!(min_gamma_margin > 0.0) || !std::isfinite(min_gamma_margin)) return fail("options.min_gamma_margin must be > 0");
  if (!(min_gamma_tolerance > 0.0) || !(min_gamma_tolerance < 1.0)) return fail("options.min_gamma_tolerance must be in (0, 1)");
  if (!(min_gamma_start >= 0.0) || !std::isfinite(min_gamma_start)) return fail("options.min_gamma_start must be >= 0");
  if (random_starts < 0) return fail("options.random_starts must be >= 0");
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) return fail("options.time_limit_s must be >= 0");
  if (order < 0 || order > 12) return fail("options.order must be in [0, 12]");
  if (pieces < 0) return fail("options.pieces must be >= 0");
  if (max_pieces < 1) return fail("options.max_pieces must be >= 1");
  if (!true_norm.IsValid(&sub)) return fail("options.true_norm." + sub);
  for (const auto& K : seed_gains)
    if (!K.allFinite()) return fail("options.seed_gains has a non-finite entry");
  return true;
}

bool TrueNormOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (tau_points < 2) return fail("tau_points must be >= 2");
  if (max_refinements < 0) return fail("max_refinements must be >= 0");
  if (!(refine_tolerance > 0.0) || !std::isfinite(refine_tolerance)) return fail("refine_tolerance must be > 0");
  if (max_evaluations < 10) return fail("max_evaluations must be >= 10");
  if (!(relative_tolerance > 0.0) || !std::isfinite(relative_tolerance)) return fail("relative_tolerance must be > 0");
  if (omega_grid_points < 50) return fail("omega_grid_points must be >= 50");
  if (!(gamma_tolerance > 0.0) || !std::isfinite(gamma_tolerance)) return fail("gamma_tolerance must be > 0");
  if (!(tau_tolerance > 0.0) || !std::isfinite(tau_tolerance)) return fail("tau_tolerance must be > 0");
  if (max_order < 0 || max_order > 12) return fail("max_order must be in [0, 12]");
  return true;
}

bool DesignSummary::IsUsable() const {
  return termination == NlpTermination::kConverged || termination == NlpTermination::kAcceptable;
}

void DesignSummary::Accumulate(const DesignSummary& other) {
  solves += other.solves;
  newton_steps += other.newton_steps;
  ipopt_iterations += other.ipopt_iterations;
}

void DesignSummary::SetCounts(const DesignSummary& other) {
  solves = other.solves;
  newton_steps = other.newton_steps;
  ipopt_iterations = other.ipopt_iterations;
}

std::string DesignSummary::BriefReport() const {
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s (%s%s%s), start %s, %d iterations; %d solves, %d Newton steps, %d Ipopt iterations, %.1f ms",
                ToString(termination).c_str(), ToString(backend).c_str(), ipopt ? " " : "",
                ipopt ? ToString(ipopt->solver_return).c_str() : "", start.c_str(), iterations, solves,
                newton_steps, ipopt_iterations, 1e3 * wall_time_s);
  return buf;
}

std::string DesignSummary::FullReport() const {
  std::ostringstream s;
  s << "Design summary\n"
    << "  termination          " << ToString(termination) << "\n"
    << "  message              " << message << "\n"
    << "  backend              " << ToString(backend) << " (of the returned solve)\n"
    << "  start                " << start << "\n"
    << "  iterations           " << iterations << " (returned solve)\n"
    << "  solves               " << solves << "\n"
    << "  Newton steps         " << newton_steps << " (all solves)\n"
    << "  Ipopt iterations     " << ipopt_iterations << " (all solves)\n";
  if (std::isfinite(solver_min_gamma)) s << "  min gamma reached    " << solver_min_gamma << "\n";
  if (ipopt) {
    s << "  Ipopt return         " << ToString(ipopt->solver_return) << " (application status "
      << ipopt->application_status << ")\n";
    if (!ipopt->callback_error.empty()) s << "  Ipopt callback error " << ipopt->callback_error << "\n";
  }
  s << "  wall time            " << wall_time_s << " s\n";
  return s.str();
}

DesignResult Design(const Plant& plant, Method method, double gamma, double tau_bar_s, const DesignOptions& options,
                    const DesignResult* warm_start) {
  const auto t0 = DesignClock::now();
  CheckCommon(plant, options);
  if (method == Method::kFixedGain) throw std::invalid_argument("Design: method fixed_gain needs AnalyzeFixedGain");
  if (method == Method::kBesselLegendre) return DesignTrueNorm(plant, gamma, tau_bar_s, options);
  if (!plant.IsPureStability()) CheckGamma(gamma);
  if (method == Method::kTheorem1) CheckTau(tau_bar_s);
  ConditionSpec spec;
  spec.method = method;
  spec.gamma = plant.IsPureStability() ? 1.0 : gamma;
  spec.gamma_ref = spec.gamma;
  spec.tau = method == Method::kTheorem1 ? tau_bar_s : 0.0;
  DesignSummary total;
  return SolveCondition(plant, spec, options, warm_start, t0, &total);
}

namespace {

// Theorem 1 min γ at τ̄ by the bilinear search (min_gamma.cc) from warm (may be null), then from
// the delay-free optimum's gains (theorem1_min_gamma.cc), with which the answer tends to the
// BRL optimum as τ̄ → 0; the best rung warm-starts the bilinear search once more.
DesignResult Theorem1MinGammaAt(const Plant& plant, const ConditionSpec& spec, double tau_bar_s,
                                const DesignOptions& options, const std::vector<BrlRung>& rungs,
                                const DesignResult* warm) {
  const auto t0 = DesignClock::now();
  DesignResult r = MinGamma(plant, spec, options, warm);
  DesignSummary spent;
  DesignOptions left = options;
  if (options.time_limit_s > 0.0) left.time_limit_s = std::max(RemainingTime(options, t0), 1e-3);
  if (!(options.time_limit_s > 0.0) || RemainingTime(options, t0) > 0.0) {
    DesignResult ladder =
        Theorem1MinGammaFromBrlGains(plant, tau_bar_s, left, rungs, r.certified ? r.gamma : INFINITY, &spent);
    if (ladder.certified && (!r.certified || ladder.gamma < r.gamma)) {
      if (options.time_limit_s > 0.0) left.time_limit_s = std::max(RemainingTime(options, t0), 1e-3);
      DesignResult w = MinGamma(plant, spec, left, &ladder);
      spent.Accumulate(w.summary);
      const DesignSummary kept = r.summary;
      r = w.certified && w.gamma <= ladder.gamma ? std::move(w) : std::move(ladder);
      r.summary.SetCounts(kept);
    }
  }
  r.summary.Accumulate(spent);
  r.summary.wall_time_s = std::chrono::duration<double>(DesignClock::now() - t0).count();
  return r;
}

// Theorem1MinGammaAt, continued from 10 τ̄ at small τ̄.
DesignResult Theorem1MinGammaByContinuation(const Plant& plant, const ConditionSpec& spec, double tau_bar_s,
                                            const DesignOptions& options, const std::vector<BrlRung>& rungs) {
  // Small τ̄ (against the plant's fastest time scale 1/ρ(A)): the Lyapunov–Krasovskii matrices
  // X, Z grow like 1/τ̄ and the min-γ NLP started cold stalls (the quarter car at τ̄ = 10 µs stayed
  // at the first phase's γ = 10). But a Theorem 1 point at τ̄₁ > τ̄ is strictly feasible at τ̄ with
  // the same matrices: (27) is (1,1)-terms + τ̄ (X + Fᵀ Z F) by a Schur complement, with X ⪰ 0 by
  // (19) and Z ≻ 0, so it only improves as τ̄ decreases. Hence a continuation: the min-γ design at
  // 10 τ̄ (recursively, up to τ̄ ρ(A) ≥ 0.01) is the warm start, and the answer at τ̄ is never
  // worse than at 10 τ̄.
  double omega = plant.A.eigenvalues().cwiseAbs().maxCoeff();
  if (!(omega > 0.0)) omega = plant.A.norm();
  if (!(omega > 0.0 && tau_bar_s * omega < 0.01)) return Theorem1MinGammaAt(plant, spec, tau_bar_s, options, rungs, nullptr);
  ConditionSpec coarse_spec = spec;
  coarse_spec.tau = 10.0 * tau_bar_s;
  const DesignResult coarse = Theorem1MinGammaByContinuation(plant, coarse_spec, 10.0 * tau_bar_s, options, rungs);
  DesignResult r = Theorem1MinGammaAt(plant, spec, tau_bar_s, options, rungs, coarse.certified ? &coarse : nullptr);
  if (coarse.certified) {
    // The coarse design's matrices, re-certified at τ̄ (they are feasible there, see above).
    const CertificateReport rep =
        CheckTheorem1(plant, coarse.K, coarse.gamma, tau_bar_s, coarse.certificate, options.certificate);
    if (rep.certified && (!r.certified || coarse.gamma < r.gamma)) {
      DesignResult c = coarse;
      c.tau_bar_s = tau_bar_s;
      c.checks = rep.checks;
      c.gain_consistency = rep.gain_consistency;
      c.certificate_message = rep.message;
      c.summary.start = "continuation from tau_bar = " + std::to_string(10.0 * tau_bar_s) + " s";
      c.summary.solves = r.summary.solves;
      c.summary.newton_steps = r.summary.newton_steps;
      c.summary.ipopt_iterations = r.summary.ipopt_iterations;
      c.summary.wall_time_s = r.summary.wall_time_s;
      r = std::move(c);
    }
  }
  r.summary.solves += coarse.summary.solves;
  r.summary.newton_steps += coarse.summary.newton_steps;
  r.summary.ipopt_iterations += coarse.summary.ipopt_iterations;
  r.summary.wall_time_s += coarse.summary.wall_time_s;
  return r;
}

}  // namespace

DesignResult DesignMinGamma(const Plant& plant, Method method, double tau_bar_s, const DesignOptions& options,
                            const DesignResult* warm_start) {
  CheckCommon(plant, options);
  if (method == Method::kFixedGain) throw std::invalid_argument("DesignMinGamma: use AnalyzeFixedGainMinGamma");
  if (method == Method::kBesselLegendre) return DesignTrueNormMinGamma(plant, tau_bar_s, options);
  if (method == Method::kTheorem1) CheckTau(tau_bar_s);
  ConditionSpec spec;
  spec.method = method;
  spec.tau = method == Method::kTheorem1 ? tau_bar_s : 0.0;
  if (method != Method::kTheorem1 || warm_start) return MinGamma(plant, spec, options, warm_start);
  // The BRL gains are the same at every level of the continuation: designed once, in at most
  // half of the call's time limit; the continuation gets what is left.
  const auto t0 = DesignClock::now();
  DesignSummary brl;
  DesignOptions ladder = options, rest = options;
  if (options.time_limit_s > 0.0) ladder.time_limit_s = 0.5 * options.time_limit_s;
  const std::vector<BrlRung> rungs = BrlGainLadder(plant, ladder, &brl);
  if (options.time_limit_s > 0.0) rest.time_limit_s = std::max(RemainingTime(options, t0), 1e-3);
  DesignResult r = Theorem1MinGammaByContinuation(plant, spec, tau_bar_s, rest, rungs);
  r.summary.Accumulate(brl);
  r.summary.wall_time_s = std::chrono::duration<double>(DesignClock::now() - t0).count();
  if (options.time_limit_s > 0.0 && RemainingTime(options, t0) <= 0.0 &&
      r.summary.termination != NlpTermination::kTimeLimit) {
    r.summary.termination = NlpTermination::kTimeLimit;
    r.summary.message = "time limit reached (the best point so far); " + r.summary.message;
  }
  return r;
}

DesignResult AnalyzeFixedGain(const Plant& plant, const Eigen::MatrixXd& K, double gamma, double tau_bar_s,
                              const DesignOptions& options, const DesignResult* warm_start) {
  const auto t0 = DesignClock::now();
  CheckCommon(plant, options);
  CheckGain(plant, K);
  if (!plant.IsPureStability()) CheckGamma(gamma);
  CheckTau(tau_bar_s);
  ConditionSpec spec;
  spec.method = Method::kFixedGain;
  spec.gamma = plant.IsPureStability() ? 1.0 : gamma;
  spec.gamma_ref = spec.gamma;
  spec.tau = tau_bar_s;
  spec.K_fixed = K;
  DesignSummary total;
  return SolveCondition(plant, spec, options, warm_start, t0, &total);
}

DesignResult AnalyzeFixedGainMinGamma(const Plant& plant, const Eigen::MatrixXd& K, double tau_bar_s,
                                      const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(plant, options);
  CheckGain(plant, K);
  CheckTau(tau_bar_s);
  ConditionSpec spec;
  spec.method = Method::kFixedGain;
  spec.tau = tau_bar_s;
  spec.K_fixed = K;
  return MinGamma(plant, spec, options, warm_start);
}

}  // namespace tausynth::synth
