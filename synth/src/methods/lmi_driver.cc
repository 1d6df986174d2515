// The multi-start driver of the LMI methods (lmi_driver.h).

#include "methods/lmi_driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "backends/memory_estimate.h"
#include "tausynth/synth/certificate.h"
#include "tausynth/sim/spectra.h"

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

double Since(DesignClock::time_point t0) { return std::chrono::duration<double>(DesignClock::now() - t0).count(); }

}  // namespace

BackendSettings SettingsOf(const DesignOptions& o) {
  BackendSettings s;
  s.backend = o.backend;
  s.barrier = o.barrier;
  s.alternation = o.alternation;
  s.ipopt = o.ipopt;
  s.sdp = o.sdp;
  return s;
}

StopToken CallStop(const DesignOptions& o) { return o.stop.WithTimeLimit(o.time_limit_s); }

SolveTermination StoppedTermination(const StopToken& stop) {
  return stop.reason() == StopReason::kCancelled ? SolveTermination::kUserStop : SolveTermination::kTimeLimit;
}

void MarkStopped(const StopToken& stop, DesignSummary* s) {
  if (!stop.StopRequested()) return;
  const SolveTermination t = StoppedTermination(stop);
  if (s->termination == t) return;
  s->termination = t;
  const std::string what = t == SolveTermination::kUserStop ? "stopped on request" : "time limit reached";
  if (s->message.rfind(what, 0) != 0) s->message = what + " (the best point so far); " + s->message;
}

double JacobiWorst(const LmiProblem& lmi, const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>* w) {
  double worst = -kInf;
  w->clear();
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    const MatrixXd G = lmi.InequalityValue(k, x);
    Eigen::VectorXd d = G.diagonal().cwiseAbs();
    d = d.cwiseMax(1e-300 + 1e-12 * d.maxCoeff());
    const Eigen::VectorXd is = d.cwiseSqrt().cwiseInverse();
    worst = std::max(worst, sim::SymmetricEigenvalues(is.asDiagonal() * G * is.asDiagonal()).maxCoeff());
    w->push_back(d);
  }
  return worst;
}

BackendSummary RunSolve(const LmiProblem& lmi, const Eigen::VectorXd& x0, const DesignOptions& o,
                        const StopToken& stop, Eigen::VectorXd* x, const SolveTweaks& t) {
  const std::unique_ptr<LmiBackend> backend = MakeBackend(lmi, SettingsOf(o));
  // Before the solve: a problem that would not fit the memory limit is refused with its figure.
  const SolveMemory need = EstimateSolveMemory(lmi, o.backend);
  if (need.bytes > o.memory_limit_bytes) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "the %s solve needs about %.3g GB (%ld scalars, largest block %ld x %ld), more than the %.3g GB "
                  "memory limit; raise it (tausynth: --memory-limit GB), or make the problem smaller (a lower "
                  "Bessel-Legendre order, fewer states)",
                  ToString(o.backend).c_str(), need.bytes / 1e9, need.variables, need.largest_block, need.largest_block,
                  o.memory_limit_bytes / 1e9);
    throw MemoryLimitError(need.bytes, o.memory_limit_bytes, b);
  }
  const BackendCapabilities caps = backend->capabilities();
  SolveRequest req;
  req.stop = stop;
  req.warm = t.warm;
  req.progress = o.progress;
  if (caps.accept) {
    req.accept = t.accept;
    req.stop_when_infeasible = t.stop_when_infeasible;
  }
  BackendSummary bs = backend->Solve(lmi, x0, x, req);
  if (caps.margin_weights && !caps.polynomial && lmi.maximizes_margin() && bs.IsUsable() &&
      lmi.Margin(*x) > t.reweight_above) {
    std::vector<Eigen::VectorXd> w;
    double worst = JacobiWorst(lmi, *x, &w);
    const double enough = t.enough > 0.0 ? t.enough : 1e3 * o.certificate.eps_scaled;
    for (int round = 0; round < 4 && worst > -enough && !stop.StopRequested(); ++round) {
      Eigen::VectorXd x2;
      SolveRequest rw;
      rw.margin_weights = &w;
      rw.stop = stop;
      const BackendSummary b2 = backend->Solve(lmi, *x, &x2, rw);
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
  }
  if (o.progress) {
    ProgressEvent ev;
    ev.kind = "solve";
    ev.detail = t.label.empty() ? bs.solver : t.label + " (" + bs.solver + ")";
    ev.done = 1;
    ev.elapsed_s = bs.wall_time_s;
    o.progress(ev);
  }
  return bs;
}

namespace {

// Solves one start with the factory's backend and certifies the result in the original
// coordinates.
Attempt SolveStart(const LmiFormulation& f, const LmiCondition& cond, const Start& start, const Plant& plant,
                   const PlantScaling& sc, const DesignOptions& o, const StopToken& stop) {
  Attempt a;
  const ConditionSpec& spec = cond.spec();
  const Eigen::VectorXd x0 = cond.StartVector(start);
  SolveTweaks tw;
  tw.warm = start.warm;
  tw.label = "start " + start.label;
  const BackendSummary bs = RunSolve(cond.lmi(), x0, o, stop, &a.x, tw);
  DesignResult& r = a.result;
  r.summary = SummaryOfSolve(bs, start.label);
  r.summary.wall_time_s = bs.wall_time_s;
  r.method = f.name();
  r.tau_bar_s = f.ClaimedTauBar(spec);
  if (!a.x.allFinite()) return a;
  a.valid = true;
  const Start p = cond.AsStart(a.x);
  r.gamma = cond.Gamma(a.x);
  r.K = sc.GainToOriginal(cond.Gain(a.x));
  r.margin.raw = cond.lmi().Margin(a.x);
  const double scale = cond.lmi().BlockScale(a.x);
  r.margin.relative = scale > 0.0 ? r.margin.raw / scale : r.margin.raw;
  MatrixMap m = p.m;
  m.erase("K");
  r.certificate = MapCertificate(m, sc, false);
  f.Certify(plant, spec, o.certificate, &r);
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
// call is stopped (total->termination is then the stop's).
Attempt RunStarts(const LmiFormulation& f, const LmiCondition& cond, const std::vector<Start>& starts,
                  const Plant& plant, const PlantScaling& sc, const DesignOptions& o, const StopToken& stop,
                  DesignSummary* total) {
  Attempt best;
  for (const auto& s : starts) {
    // Stopped: no further start once there is a point (the first one always runs, if only for
    // its starting point, so that the call returns a point and its verdict).
    if (stop.StopRequested()) {
      total->termination = StoppedTermination(stop);
      if (best.valid) break;
    }
    Attempt a = SolveStart(f, cond, s, plant, sc, o, stop);
    if (a.result.summary.termination == SolveTermination::kTimeLimit ||
        a.result.summary.termination == SolveTermination::kUserStop)
      total->termination = a.result.summary.termination;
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

DesignResult Finalize(const LmiFormulation& f, Attempt best, const DesignSummary& total, DesignClock::time_point t0,
                      const ConditionSpec& spec) {
  DesignResult r = std::move(best.result);
  if (!best.valid) {
    r.method = f.name();
    r.tau_bar_s = f.ClaimedTauBar(spec);
    r.gamma = spec.gamma;
    r.certified = false;
    if (r.summary.message.empty()) r.summary.message = "no start produced a point";
  }
  r.summary.SetCounts(total);
  r.summary.wall_time_s = Since(t0);
  if (total.termination == SolveTermination::kTimeLimit || total.termination == SolveTermination::kUserStop) {
    const std::string what = total.termination == SolveTermination::kUserStop ? "stopped on request" : "time limit reached";
    r.summary.termination = total.termination;
    r.summary.message = what + " (the best point so far); " + r.summary.message;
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
Attempt LyapunovRetry(const LmiFormulation& f, const Plant& plant, const ConditionSpec& spec,
                      const MatrixXd& original_K_fixed, const PlantScaling& sc, const DesignOptions& o,
                      const StopToken& stop, DesignSummary* total, Attempt best) {
  for (int round = 0; round < 2 && best.valid && !best.result.certified && !stop.StopRequested(); ++round) {
    PlantScaling lc;
    if (!IllConditionedLyapunovCoordinates(best.result, sc.input, &lc)) break;
    ConditionSpec s2 = spec;
    if (original_K_fixed.size()) s2.K_fixed = lc.GainToScaled(original_K_fixed);
    const std::unique_ptr<LmiCondition> cond = f.Build(lc.ToScaled(plant), s2);
    Start w;
    if (!f.StartFromResult(best.result, lc, *cond, &w)) break;
    w.label = "lyapunov coordinates";
    Attempt a = RunStarts(f, *cond, {w}, plant, lc, o, stop, total);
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

bool IllConditionedLyapunovCoordinates(const DesignResult& r, const Eigen::VectorXd& inputs, PlantScaling* lc) {
  const auto it = r.certificate.find("L");
  if (it == r.certificate.end() || it->second.size() == 0 || !it->second.allFinite()) return false;
  const Eigen::VectorXd ev = sim::SymmetricEigenvalues(Sym(it->second));
  const double top = ev.cwiseAbs().maxCoeff();
  if (!(top > 0.0) || ev.minCoeff() > 1e-6 * top) return false;  // well-conditioned
  return PlantScaling::LyapunovCoordinates(it->second, inputs, lc);
}

DesignSummary SummaryOfSolve(const BackendSummary& bs, const std::string& start) {
  DesignSummary s;
  s.termination = bs.termination;
  s.message = bs.solver + ": " + bs.message;
  s.backend = bs.backend;
  s.solver = bs.solver;
  s.iterations = bs.iterations;
  s.solves = 1;
  if (bs.backend == Backend::kIpopt) {
    s.ipopt_iterations = bs.iterations;
  } else {
    s.newton_steps = bs.iterations;  // barrier Newton steps or an SDP library's iterations
  }
  s.ipopt = bs.ipopt;
  s.start = start;
  return s;
}

DesignResult SolveLmi(const LmiFormulation& f, const Plant& plant, ConditionSpec spec, const DesignOptions& o,
                      const DesignResult* warm, const StopToken& stop, DesignClock::time_point t0,
                      DesignSummary* total) {
  spec.min_gamma_margin = o.min_gamma_margin;
  const PlantScaling sc = o.balance ? PlantScaling::Balance(plant) : PlantScaling::Identity(plant.n(), plant.m());
  const Plant sp = sc.ToScaled(plant);
  const MatrixXd original_K_fixed = spec.K_fixed;
  if (spec.K_fixed.size()) spec.K_fixed = sc.GainToScaled(spec.K_fixed);
  const std::unique_ptr<LmiCondition> cond = f.Build(sp, spec);
  std::vector<Start> starts = f.EarlyStarts(*cond, sc, o, warm);
  // A convex problem has one optimal value: the first start is enough when its point certifies
  // (every start is feasible in max-margin mode, and in min mode the first one is the feasible
  // warm start). But the optimal point need not be unique, and the certificate is of the point:
  // with cheap control (D12 = 0) the margin saturates while the gain grows, and a warm start
  // from a larger γ ended at points whose Jacobi-scaled BRL block failed where the cold start
  // certified (a campaign plant's min γ stayed at the first phase's 10 instead of 4.6). So in
  // max-margin mode the other starts run when the first does not certify (a min-mode point is
  // on the margin floor, certified later, and the other starts are not feasible there). With
  // Ipopt (a local NLP solver) every start runs as for a non-convex condition.
  const bool convex = f.convex() && IsGlobalConvexBackend(o.backend);
  std::vector<Start> rest;
  if (convex && starts.size() > 1) {
    if (!spec.min_gamma) rest.assign(starts.begin() + 1, starts.end());
    starts.resize(1);
  }
  Attempt best = RunStarts(f, *cond, starts, plant, sc, o, stop, total);
  if (!rest.empty() && !(best.valid && best.result.certified && !OnTheSolversBoundary(best.result)) &&
      !stop.StopRequested()) {
    Attempt other = RunStarts(f, *cond, rest, plant, sc, o, stop, total);
    if (Better(other, best, spec.min_gamma)) best = std::move(other);
  }
  if (convex && !spec.min_gamma && !(best.valid && best.result.certified) && !stop.StopRequested())
    best = LyapunovRetry(f, plant, spec, original_K_fixed, sc, o, stop, total, std::move(best));
  // Stopped before any start ran (the cheap starts may be none): the late starts still run their
  // first one, so that a stopped call returns a point and its verdict.
  if (!(best.valid && best.result.certified && o.stop_at_first_certified) && (!stop.StopRequested() || !best.valid)) {
    const std::vector<Start> late = f.LateStarts(*cond, sc, plant, o, stop, total);
    if (!late.empty()) {
      Attempt a = RunStarts(f, *cond, late, plant, sc, o, stop, total);
      if (Better(a, best, spec.min_gamma)) best = std::move(a);
    }
  }
  return Finalize(f, std::move(best), *total, t0, spec);
}

}  // namespace tausynth::synth
