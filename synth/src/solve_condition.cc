#include "solve_condition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "starts.h"
#include "tausynth/synth/alternation_backend.h"
#include "tausynth/synth/barrier_backend.h"
#include "tausynth/synth/ipopt_backend.h"
#include "tausynth/synth/plant_scaling.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

struct Attempt {
  DesignResult result;
  Eigen::VectorXd x;
  bool valid = false;
};

}  // namespace

double JacobiWorst(const LmiProblem& lmi, const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>* w) {
  double worst = -kInf;
  w->clear();
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    const MatrixXd G = lmi.InequalityValue(k, x);
    Eigen::VectorXd d = G.diagonal().cwiseAbs();
    d = d.cwiseMax(1e-300 + 1e-12 * d.maxCoeff());
    const Eigen::VectorXd is = d.cwiseSqrt().cwiseInverse();
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(is.asDiagonal() * G * is.asDiagonal(), Eigen::EigenvaluesOnly);
    worst = std::max(worst, es.eigenvalues().maxCoeff());
    w->push_back(d);
  }
  return worst;
}

BackendSummary SolveConvexProblem(const LmiProblem& lmi, const Eigen::VectorXd& x0, const DesignOptions& o,
                                  Eigen::VectorXd* x, const BarrierOptions* barrier_options, double enough,
                                  double reweight_above) {
  const BarrierBackend barrier(barrier_options ? *barrier_options : o.barrier);
  BackendSummary bs = barrier.Solve(lmi, x0, x);
  if (!lmi.maximizes_margin() || !bs.IsUsable() || !(lmi.Margin(*x) > reweight_above)) return bs;
  std::vector<Eigen::VectorXd> w;
  double worst = JacobiWorst(lmi, *x, &w);
  if (!(enough > 0.0)) enough = 1e3 * o.certificate.eps_scaled;
  for (int round = 0; round < 4 && worst > -enough; ++round) {
    Eigen::VectorXd x2;
    const BackendSummary b2 = barrier.SolveWith(lmi, *x, &x2, &w, nullptr);
    bs.iterations += b2.iterations;
    bs.convex_solves += 1;
    if (!(b2.IsUsable() && x2.allFinite() && lmi.Margin(x2) > 0.0)) break;
    std::vector<Eigen::VectorXd> w2;
    const double worst2 = JacobiWorst(lmi, x2, &w2);
    if (!(worst2 < worst)) break;
    *x = x2;
    w = std::move(w2);
    worst = worst2;
    bs.margin = b2.margin;
    if (round == 0) bs.message += "; Jacobi-weighted margin";
  }
  return bs;
}

namespace {

// Solves one start with the selected backend and certifies the result in the original
// coordinates.
Attempt SolveStart(const Condition& cond, const Start& start, const Plant& plant, const PlantScaling& sc,
                   const DesignOptions& options, double remaining_s) {
  Attempt a;
  const ConditionSpec& spec = cond.spec();
  const Eigen::VectorXd x0 = cond.StartVector(start);
  // Each backend gets the time that is left of the call.
  DesignOptions o = options;
  if (std::isfinite(remaining_s)) {
    o.barrier.time_limit_s = o.alternation.time_limit_s = remaining_s;
    o.ipopt.ipopt.max_cpu_time_s = remaining_s;
  }
  BackendSummary bs;
  if (o.backend == Backend::kIpopt) {
    IpoptBackendOptions io = o.ipopt;
    io.ipopt.warm_start = io.ipopt.warm_start || start.label == "warm";
    if (spec.method == Method::kBrl) io.slack_diagonal_lower = -kInf;
    bs = IpoptBackend(io).Solve(cond.lmi(), x0, &a.x);
  } else if (spec.method == Method::kTheorem1) {
    bs = AlternationBackend(o.alternation).Solve(cond.lmi(), x0, &a.x);
  } else {
    bs = SolveConvexProblem(cond.lmi(), x0, o, &a.x);
  }
  DesignResult& r = a.result;
  r.summary = SummaryOfSolve(bs, start.label);
  r.summary.wall_time_s = bs.wall_time_s;
  r.method = spec.method;
  r.tau_bar_s = spec.method == Method::kBrl ? 0.0 : spec.tau;
  if (!a.x.allFinite()) return a;
  a.valid = true;
  const Start p = cond.AsStart(a.x);
  r.gamma = cond.Gamma(a.x);
  r.K = sc.GainToOriginal(cond.Gain(a.x));
  r.margin.raw = cond.lmi().Margin(a.x);
  const double scale = cond.lmi().BlockScale(a.x);
  r.margin.relative = scale > 0.0 ? r.margin.raw / scale : r.margin.raw;
  if (spec.method == Method::kBrl) {
    r.certificate["L"] = p.L;
    r.certificate["V"] = p.V;
  } else {
    r.certificate["P"] = p.P;
    r.certificate["X"] = p.X;
    r.certificate["Y"] = p.Y;
    r.certificate["Z"] = p.Z;
    r.certificate["Q"] = p.Q;
  }
  r.certificate = MapCertificate(r.certificate, sc, false);
  Certify(plant, spec, o.certificate, &r);
  return a;
}

// Better: certified beats not; then smaller γ (min-γ mode) or larger relative margin.
bool Better(const Attempt& a, const Attempt& b, bool min_gamma) {
  if (!b.valid) return a.valid;
  if (!a.valid) return false;
  if (a.result.certified != b.result.certified) return a.result.certified;
  if (min_gamma && a.result.certified) return a.result.gamma < b.result.gamma;
  const double ma = std::isfinite(a.result.margin.relative) ? a.result.margin.relative : -kInf;
  const double mb = std::isfinite(b.result.margin.relative) ? b.result.margin.relative : -kInf;
  return ma > mb;
}

// A certified point at which the solver's own margin t is not positive: it sits on the boundary
// of the solver's feasible set, typically with L nearly singular and K = V L⁻¹ enormous (10¹⁴
// on the quarter car at γ = 11 from one Ipopt start, where another start reaches the margin
// 0.004 with K ~ 10⁴). It can be certified (−L ≺ 0 is proven in its own Lyapunov coordinates),
// but a max-margin solve should not stop there while other starts remain.
bool OnTheSolversBoundary(const DesignResult& r) { return r.certified && !(r.margin.raw > 0.0); }

// The loop over starts: the best attempt; counts added to *total. Starts are skipped once the
// call's time is up (total->termination is then kTimeLimit).
Attempt RunStarts(const Condition& cond, const std::vector<Start>& starts, const Plant& plant,
                  const PlantScaling& sc, const DesignOptions& o, DesignClock::time_point t0, DesignSummary* total) {
  Attempt best;
  for (const auto& s : starts) {
    // Out of time: no further start once there is a point (the first one always runs, if only
    // for its starting point, so that the call returns a point and its verdict).
    const double remaining = RemainingTime(o, t0);
    if (remaining <= 0.0) {
      total->termination = NlpTermination::kTimeLimit;
      if (best.valid) break;
    }
    Attempt a = SolveStart(cond, s, plant, sc, o, std::max(remaining, 1e-6));
    if (a.result.summary.termination == NlpTermination::kTimeLimit) total->termination = NlpTermination::kTimeLimit;
    total->Accumulate(a.result.summary);
    if (o.on_start) o.on_start(s.label, a.result);
    // An invalid attempt is kept only while nothing better exists, for its message.
    if (Better(a, best, cond.spec().min_gamma) || (!best.valid && !a.valid)) best = std::move(a);
    if (best.valid && best.result.certified && o.stop_at_first_certified &&
        (cond.spec().min_gamma || !OnTheSolversBoundary(best.result)))
      break;
  }
  return best;
}

DesignResult Finalize(Attempt best, const DesignSummary& total, DesignClock::time_point t0, const ConditionSpec& spec) {
  DesignResult r = std::move(best.result);
  if (!best.valid) {
    r.method = spec.method;
    r.tau_bar_s = spec.method == Method::kBrl ? 0.0 : spec.tau;
    r.gamma = spec.gamma;
    r.certified = false;
    if (r.summary.message.empty()) r.summary.message = "no start produced a point";
  }
  r.summary.solves = total.solves;
  r.summary.newton_steps = total.newton_steps;
  r.summary.ipopt_iterations = total.ipopt_iterations;
  r.summary.wall_time_s = std::chrono::duration<double>(DesignClock::now() - t0).count();
  if (total.termination == NlpTermination::kTimeLimit) {
    r.summary.termination = NlpTermination::kTimeLimit;
    r.summary.message = "time limit reached (the best point so far); " + r.summary.message;
  }
  if (!r.certified && !r.certificate_message.empty()) r.summary.message += "; not certified: " + r.certificate_message;
  return r;
}

// A convex condition (the BRL, a fixed gain) whose best point does not certify and whose
// Lyapunov matrix is ill-conditioned (λ_min < 1e-6 λ_max) is solved again in that matrix's own
// coordinates (PlantScaling::LyapunovCoordinates), from that point, up to twice while it gets
// better. A mode that B2 barely reaches makes L span 10¹⁰ along a direction no diagonal
// balancing aligns: there the solver's margin (shared by −L ≺ 0) is capped by λ_min(L) and the
// point is thin in every diagonal scaling, while in the Lyapunov coordinates the same γ has a
// margin of 10⁻⁴ (certificate.h, "Lyapunov coordinates"). original_K_fixed: the fixed gain in
// the original coordinates.
Attempt LyapunovRetry(const Plant& plant, const ConditionSpec& spec, const MatrixXd& original_K_fixed,
                      const PlantScaling& sc, const DesignOptions& o, DesignClock::time_point t0,
                      DesignSummary* total, Attempt best) {
  for (int round = 0; round < 2 && best.valid && !best.result.certified && RemainingTime(o, t0) > 0.0; ++round) {
    PlantScaling lc;
    if (!IllConditionedLyapunovCoordinates(best.result, sc.input, &lc)) break;
    ConditionSpec s2 = spec;
    if (original_K_fixed.size()) s2.K_fixed = lc.GainToScaled(original_K_fixed);
    const Condition cond(lc.ToScaled(plant), s2);
    Start w;
    if (!StartFromResult(best.result, lc, cond, &w)) break;
    w.label = "lyapunov coordinates";
    Attempt a = RunStarts(cond, {w}, plant, lc, o, t0, total);
    if (!Better(a, best, spec.min_gamma)) break;
    best = std::move(a);
  }
  return best;
}

}  // namespace

MatrixMap MapCertificate(const MatrixMap& c, const PlantScaling& sc, bool to_scaled) {
  MatrixMap out;
  auto form = [&](const char* k, bool sym) {
    if (!c.count(k)) return;
    const MatrixXd M = to_scaled ? sc.FormToScaled(c.at(k)) : sc.FormToOriginal(c.at(k));
    out[k] = sym ? Sym(M) : M;
  };
  for (const char* k : {"P", "X", "Z", "Q"}) form(k, true);
  form("Y", false);
  if (c.count("L")) {
    out["L"] = Sym(to_scaled ? sc.InverseFormToScaled(c.at("L")) : sc.InverseFormToOriginal(c.at("L")));
    if (c.count("V")) out["V"] = to_scaled ? sc.VToScaled(c.at("V")) : sc.VToOriginal(c.at("V"));
  }
  return out;
}

void Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o, DesignResult* r) {
  CertificateReport rep;
  if (spec.method == Method::kBrl) {
    r->certificate["P"] = Sym(r->certificate.at("L").inverse());
    rep = CheckBrl(plant, r->K, r->gamma, r->certificate, o);
  } else {
    AddTheorem1LForm(r->K, &r->certificate);
    rep = CheckTheorem1(plant, r->K, r->gamma, spec.tau, r->certificate, o);
  }
  r->checks = rep.checks;
  r->gain_consistency = rep.gain_consistency;
  r->certified = rep.certified;
  r->certificate_message = rep.message;
  if (!r->certified && std::isfinite(r->margin.raw) && r->margin.raw <= 0.0)
    r->certificate_message = "margin " + std::to_string(r->margin.raw) + " <= 0 (infeasible at this point); " + rep.message;
}

bool IllConditionedLyapunovCoordinates(const DesignResult& r, const Eigen::VectorXd& inputs, PlantScaling* lc) {
  const auto it = r.certificate.find("L");
  if (it == r.certificate.end() || it->second.size() == 0 || !it->second.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(Sym(it->second), Eigen::EigenvaluesOnly);
  const double top = es.eigenvalues().cwiseAbs().maxCoeff();
  if (!(top > 0.0) || es.eigenvalues().minCoeff() > 1e-6 * top) return false;  // well-conditioned
  return PlantScaling::LyapunovCoordinates(it->second, inputs, lc);
}

double RemainingTime(const DesignOptions& o, DesignClock::time_point t0) {
  if (!(o.time_limit_s > 0.0)) return std::numeric_limits<double>::infinity();
  return o.time_limit_s - std::chrono::duration<double>(DesignClock::now() - t0).count();
}

DesignSummary SummaryOfSolve(const BackendSummary& bs, const std::string& start) {
  DesignSummary s;
  s.termination = bs.termination;
  s.message = ToString(bs.backend) + ": " + bs.message;
  s.backend = bs.backend;
  s.iterations = bs.iterations;
  s.solves = 1;
  if (bs.backend == Backend::kIpopt) {
    s.ipopt_iterations = bs.iterations;
  } else {
    s.newton_steps = bs.iterations;
  }
  s.ipopt = bs.ipopt;
  s.start = start;
  return s;
}

void ApplyOptions(const DesignOptions& o, ConditionSpec* spec) {
  spec->cholesky = o.backend == Backend::kIpopt;
  spec->cholesky_delta = o.cholesky_delta;
  spec->min_gamma_margin = o.min_gamma_margin;
}

DesignResult SolveCondition(const Plant& plant, ConditionSpec spec, const DesignOptions& o, const DesignResult* warm,
                            DesignClock::time_point t0, DesignSummary* total) {
  ApplyOptions(o, &spec);
  const PlantScaling sc = o.balance ? PlantScaling::Balance(plant) : PlantScaling::Identity(plant.n(), plant.m());
  const Plant sp = sc.ToScaled(plant);
  const MatrixXd original_K_fixed = spec.K_fixed;
  if (spec.K_fixed.size()) spec.K_fixed = sc.GainToScaled(spec.K_fixed);
  const Condition cond(sp, spec);
  std::vector<Start> starts = spec.method == Method::kBrl ? BrlStarts(cond, sc, o, warm)
                                                           : EarlyTheorem1Starts(cond, sc, o, warm);
  // A convex problem has one optimal value: the first start is enough when its point certifies
  // (every start is feasible in max-margin mode, and in min mode the first one is the feasible
  // warm start). But the optimal point need not be unique, and the certificate is of the point:
  // with cheap control (D12 = 0) the margin saturates while the gain grows, and a warm start
  // from a larger γ ended at points whose Jacobi-scaled BRL block failed where the cold start
  // certified (a campaign plant's min γ stayed at the first phase's 10 instead of 4.6). So in
  // max-margin mode the other starts run when the first does not certify (a min-mode point is
  // on the margin floor, certified later, and the other starts are not feasible there).
  const bool convex = spec.method != Method::kTheorem1 && o.backend == Backend::kBarrier;
  std::vector<Start> rest;
  if (convex && starts.size() > 1) {
    if (!spec.min_gamma) rest.assign(starts.begin() + 1, starts.end());
    starts.resize(1);
  }
  Attempt best = RunStarts(cond, starts, plant, sc, o, t0, total);
  if (!rest.empty() && !(best.valid && best.result.certified && !OnTheSolversBoundary(best.result)) &&
      RemainingTime(o, t0) > 0.0) {
    Attempt other = RunStarts(cond, rest, plant, sc, o, t0, total);
    if (Better(other, best, spec.min_gamma)) best = std::move(other);
  }
  if (convex && !spec.min_gamma && !(best.valid && best.result.certified) && RemainingTime(o, t0) > 0.0)
    best = LyapunovRetry(plant, spec, original_K_fixed, sc, o, t0, total, std::move(best));
  if (spec.method == Method::kTheorem1 && !(best.valid && best.result.certified && o.stop_at_first_certified) &&
      RemainingTime(o, t0) > 0.0) {
    // The BRL gain at the same γ seeds the late starts: solved here, only when the cheap starts
    // failed, and handed to the start generator.
    MatrixXd brl_gain;
    if (o.brl_seed) {
      DesignOptions ob = o;
      ob.brl_seed = false;
      ob.random_starts = 0;
      ob.seed_gains.clear();
      ob.on_start = nullptr;  // its starts are the seed's, not this design's
      ConditionSpec bs;
      bs.method = Method::kBrl;
      bs.gamma = std::isfinite(spec.gamma) ? spec.gamma : spec.gamma_ref;
      bs.gamma_ref = bs.gamma;
      DesignSummary brl_total;
      const DesignResult brl = SolveCondition(plant, bs, ob, nullptr, t0, &brl_total);
      total->Accumulate(brl_total);
      if (brl_total.termination == NlpTermination::kTimeLimit) total->termination = NlpTermination::kTimeLimit;
      if (brl.K.size() && brl.K.allFinite() && brl.certificate.count("L")) brl_gain = sc.GainToScaled(brl.K);
    }
    Attempt late = RunStarts(cond, LateTheorem1Starts(cond, o, brl_gain), plant, sc, o, t0, total);
    if (Better(late, best, spec.min_gamma)) best = std::move(late);
  }
  return Finalize(std::move(best), *total, t0, spec);
}

}  // namespace tausynth::synth
