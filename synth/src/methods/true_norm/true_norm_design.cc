// The bessel_legendre design with K free (true_norm_design.h): the gain on the true
// delayed-loop norm, then its Bessel–Legendre certificate.

#include "methods/true_norm/true_norm_design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>

#include "methods/bessel_legendre/bessel_legendre_analysis.h"
#include "methods/bessel_legendre/bessel_legendre_cover.h"
#include "methods/lmi_driver.h"
#include "methods/method.h"
#include "search/search_engine.h"
#include "tausynth/synth/true_norm.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// J*(τ̄) probes of the designed max-τ̄ search.
struct GainProbe {
  double tau = 0.0;
  TrueNormGain gain;
};

}  // namespace

std::vector<TrueNormStart> TrueNormStarts(const Plant& plant, double gamma, double tau_bar, const DesignOptions& o,
                                          const StopToken& stop, DesignSummary* spent) {
  return StateFeedbackStarts(plant, gamma, tau_bar, o, stop, spent);
}

std::vector<TrueNormStart> StateFeedbackStarts(const Plant& plant, double gamma, double tau_bar,
                                               const DesignOptions& o, const StopToken& stop, DesignSummary* spent) {
  std::vector<TrueNormStart> starts;
  DesignOptions ob = o;
  ob.random_starts = 0;
  ob.seed_gains.clear();
  const Method& brl = FindMethod("brl");
  MethodCall c;
  c.plant = &plant;
  c.options = &ob;
  c.stop = stop;
  double g = gamma;
  if (!(g > 0.0)) {
    const DesignResult brl_min = brl.MinGamma(c);
    spent->Accumulate(brl_min.summary);
    g = std::isfinite(brl_min.gamma) ? 1.5 * brl_min.gamma : 10.0;
  }
  c.gamma = g;
  c.tau_bar_s = 0.0;
  const DesignResult b = brl.MaxMargin(c);
  spent->Accumulate(b.summary);
  if (b.K.size() && b.K.allFinite()) starts.push_back({"brl", b.K, std::nullopt});
  for (size_t k = 0; k < o.seed_gains.size(); ++k) starts.push_back({"seed " + std::to_string(k), o.seed_gains[k], std::nullopt});
  if (o.true_norm.theorem1_start && !stop.StopRequested()) {
    const Method& t1 = FindMethod("theorem1");
    DesignResult best;
    if (gamma > 0.0) {
      SearchOptions so;
      so.design = o;
      so.design.time_limit_s = 0.0;
      so.design.stop = stop;
      // This search's probes find a start, they are not the caller's probes: its progress says
      // what runs ("gain_search"), without a best value (a Theorem 1 tau_bar of a state-feedback
      // gain is no certificate of the controller sought), so that a caller's probe count and
      // best certified value are its own summary's.
      if (o.progress)
        so.design.progress = [inner = o.progress](const ProgressEvent& e) {
          if (e.kind != "probe") return inner(e);
          ProgressEvent g = e;
          g.kind = "gain_search";
          g.detail = "theorem1 start: " + e.detail;
          g.best = std::numeric_limits<double>::quiet_NaN();
          g.best_name.clear();
          inner(g);
        };
      const SearchSummary s = t1.MaxTauBar(Problem::Of(plant), gamma, so, stop);
      spent->solves += s.solves;
      spent->newton_steps += static_cast<int>(s.newton_steps);
      if (s.design) best = *s.design;
    } else {
      MethodCall ct = c;
      ct.options = &o;
      ct.tau_bar_s = tau_bar;
      best = t1.MinGamma(ct);
      spent->Accumulate(best.summary);
    }
    if (best.K.size() && best.K.allFinite()) starts.push_back({"theorem1", best.K, std::nullopt});
  }
  return starts;
}

namespace {

// A state-feedback gain K as a controller of the spec's kind: the structure's zeros set; for
// output feedback the least-squares F with F C2 ≈ K (K C2ᵀ (C2 C2ᵀ)⁻¹, C2 of full row rank, else
// its pseudo-inverse); for dynamic output feedback D_c = that F, A_c = −a I with a twice the
// fastest mode of A + B2 K (a fast, decoupled controller state), and small seeded B_c, C_c
// (with both zero the controller state is invisible and its gradients vanish).
Controller Project(const Plant& plant, const ControllerSpec& spec, const MatrixXd& K, std::mt19937_64* rng) {
  auto masked = [](MatrixXd M, const MatrixXd& mask) {
    if (mask.size()) M = M.cwiseProduct(mask);
    return M;
  };
  if (spec.type == ControllerType::kState) return Controller::State(masked(K, spec.mask));
  const MatrixXd C2 = plant.MeasuredOutput();
  const MatrixXd F = masked(K * C2.completeOrthogonalDecomposition().pseudoInverse(), spec.mask);
  if (spec.type == ControllerType::kStaticOutput) return Controller::StaticOutput(F);
  const int k = spec.order, m = plant.m(), p = plant.py();
  double rho = sim::SpectralRadius(plant.A + plant.B2 * K);
  if (!(rho > 0.0) || !std::isfinite(rho)) rho = 1.0;
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd Ac = -2.0 * rho * MatrixXd::Identity(k, k), Bc(k, p), Cc(m, k);
  const double by = 1e-3 * rho / std::max(1e-300, C2.norm()), cu = 1e-3 * std::max(1e-300, K.norm());
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < p; ++j) Bc(i, j) = by * N(*rng);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < k; ++j) Cc(i, j) = cu * N(*rng);
  return Controller::DynamicOutput(masked(Ac, spec.mask_Ac), masked(Bc, spec.mask_Bc), masked(Cc, spec.mask_Cc), F);
}

// The starts for a problem: the state-feedback starts of the nominal plant, as controllers of
// the problem's spec.
std::vector<TrueNormStart> ProblemStarts(const Problem& problem, double gamma, double tau_bar, const DesignOptions& o,
                                         const StopToken& stop, DesignSummary* spent) {
  const std::vector<TrueNormStart> sf = StateFeedbackStarts(problem.nominal(), gamma, tau_bar, o, stop, spent);
  if (problem.IsPlainStateFeedback() || problem.controller.type == ControllerType::kState) {
    if (problem.controller.mask.size() == 0) return sf;
  }
  std::mt19937_64 rng(o.random_seed);
  std::vector<TrueNormStart> out;
  for (const TrueNormStart& s : sf) {
    TrueNormStart t;
    t.label = "projected " + s.label;
    t.controller = Project(problem.nominal(), problem.controller, s.K, &rng);
    out.push_back(t);
  }
  return out;
}

// The closed loops of a controller at the set's vertices (the certificate's loops).
std::vector<ClosedLoop> VertexLoops(const Problem& problem, const Controller& c) {
  return CloseLoops(problem.set.vertices, c);
}

// The controller's true worst norm on [0, τ̄] over the set's plants.
double WorstNorm(const Problem& problem, const Controller& c, double tau_bar) {
  if (problem.set.vertices.size() == 1 && problem.set.interior.empty())
    return EvaluateTrueNorm(problem.nominal(), c, kNaN, tau_bar).max_norm;
  return EvaluateWorstCase(problem.set, c, tau_bar).norm;
}

// The result's controller, state gain, true figures (at the nominal plant; over a set the worst
// plant's), the worst case and what the certificate claims over the set.
void Decorate(const Problem& problem, const TrueNormGain& gain, double gamma, double tau_bar, DesignResult* r) {
  r->controller = gain.controller;
  r->K = gain.K;
  const bool set = problem.set.vertices.size() > 1 || !problem.set.interior.empty();
  if (!set) {
    r->true_norm = EvaluateTrueNorm(problem.nominal(), gain.controller, gamma, tau_bar);
    return;
  }
  const WorstCase w = EvaluateWorstCase(problem.set, gain.controller, tau_bar);
  r->worst_case = w;
  r->true_norm = EvaluateTrueNorm(problem.set.AllPlants()[w.plant], gain.controller, gamma, tau_bar);
  r->set_claim = r->certified ? ToString(problem.set.claim) : "";
}

// The order raised from options.order up to max_order until `good` says the result is close
// enough; keeps the best certified result (by `better`).
DesignResult RaiseOrder(const DesignOptions& o, const StopToken& stop,
                        const std::function<DesignResult(const DesignOptions&)>& certify,
                        const std::function<bool(const DesignResult&)>& good,
                        const std::function<bool(const DesignResult&, const DesignResult&)>& better) {
  DesignResult best;
  bool have = false;
  DesignSummary total;
  for (int N = o.order; N <= std::max(o.order, o.true_norm.max_order); ++N) {
    if (have && stop.StopRequested()) break;
    DesignOptions on = o;
    on.order = N;
    DesignResult r = certify(on);
    total.Accumulate(r.summary);
    if (!have || better(r, best)) {
      best = r;
      have = true;
    }
    if (r.certified && good(r)) break;
  }
  best.summary.SetCounts(total);
  return best;
}

void CheckDesignArgs(const Plant& plant) {
  if (!HasDisturbanceBlock(plant) || !HasOutputBlock(plant))
    throw std::invalid_argument("the bessel_legendre design needs an H-infinity channel (B1 and C1 or D12 nonzero)");
}

}  // namespace

DesignResult DesignTrueNorm(const Plant& plant, double gamma, double tau_bar, const DesignOptions& o,
                            const StopToken& stop) {
  return DesignTrueNorm(Problem::Of(plant), gamma, tau_bar, o, stop);
}

DesignResult DesignTrueNorm(const Problem& problem, double gamma, double tau_bar, const DesignOptions& o,
                            const StopToken& stop) {
  const auto t0 = Clock::now();
  for (const Plant& p : problem.set.AllPlants()) CheckDesignArgs(p);
  DesignSummary spent;
  const std::vector<TrueNormStart> starts = ProblemStarts(problem, gamma, tau_bar, o, stop, &spent);
  const TrueNormGain gain = MinimizeTrueNorm(problem, tau_bar, starts, o.true_norm, stop, o.progress);
  if (!gain.found) {
    DesignResult r;
    r.method = "bessel_legendre";
    r.gamma = gamma;
    r.tau_bar_s = tau_bar;
    r.order = o.order;
    r.certificate_message = gain.message;
    r.summary.message = "true-norm search: " + gain.message;
    r.summary.SetCounts(spent);
    r.summary.wall_time_s = Since(t0);
    MarkStopped(stop, &r.summary);
    return r;
  }
  auto certify = [&](const Controller& c) {
    const std::vector<ClosedLoop> loops = VertexLoops(problem, c);
    return RaiseOrder(
        o, stop, [&](const DesignOptions& on) { return AnalyzeBesselLegendre(loops, gamma, tau_bar, on, stop); },
        [](const DesignResult&) { return true; },
        [](const DesignResult& a, const DesignResult& b) {
          return a.certified != b.certified ? a.certified : a.margin.relative > b.margin.relative;
        });
  };
  DesignResult r = certify(gain.controller);
  TrueNormGain kept = gain;
  std::string retreat;
  if (!r.certified && !stop.StopRequested()) {
    // The optimum of the true norm can sit at the edge of the stable set: a closed-loop pole
    // tending to 0 (on the half car a deflection feedback that cancels the suspension spring) keeps
    // the norm finite while every Lyapunov certificate degenerates (its P and S become singular).
    // Then the points theta* + s (theta_0 - theta*) towards the start theta_0 the search came from,
    // s = 1/8, 1/4, 1/2, whose true norm on [0, tau_bar] stays below gamma (1 - gamma_tolerance),
    // are certified in turn; the first certified is kept and the result says so. Only a design
    // whose certificate failed pays for this.
    const ControllerParameters params(problem.nominal(), problem.controller);
    const auto from = std::find_if(starts.begin(), starts.end(), [&](const TrueNormStart& t) { return t.label == gain.start; });
    if (from != starts.end() && params.size() > 0) {
      const Eigen::VectorXd t_opt = params.Theta(gain.controller), t_0 = params.Theta(from->Of());
      for (double step : {0.125, 0.25, 0.5}) {
        if (stop.StopRequested()) break;
        const Controller c = params.FromTheta(t_opt + step * (t_0 - t_opt));
        if (!c.IsValid(problem.nominal(), nullptr, &problem.controller)) continue;
        const double j = WorstNorm(problem, c, tau_bar);
        if (!(j <= gamma * (1.0 - o.true_norm.gamma_tolerance))) continue;
        DesignResult rc = certify(c);
        r.summary.Accumulate(rc.summary);
        if (!rc.certified) continue;
        rc.summary.SetCounts(r.summary);
        r = std::move(rc);
        kept.controller = c;
        kept.max_norm = j;
        kept.K = c.type == ControllerType::kDynamicOutput ? Eigen::MatrixXd() : c.StateGain(problem.nominal());
        char b[200];
        std::snprintf(b, sizeof b, "; the true-norm optimum (norm %.6g) did not certify: kept the point %.3g of the way "
                      "to its start (norm %.6g)", gain.max_norm, step, j);
        retreat = b;
        break;
      }
    }
  }
  Decorate(problem, kept, gamma, tau_bar, &r);
  r.summary.start = "true norm (" + gain.start + ")";
  r.summary.message += "; true-norm search: " + std::to_string(gain.evaluations) + " evaluations, " +
                       std::to_string(gain.local_solves) + " local solves" + retreat;
  r.summary.Accumulate(spent);
  r.summary.wall_time_s = Since(t0);
  MarkStopped(stop, &r.summary);
  return r;
}

DesignResult DesignTrueNormMinGamma(const Plant& plant, double tau_bar, const DesignOptions& o, const StopToken& stop,
                                    const std::vector<TrueNormStart>* starts) {
  return DesignTrueNormMinGamma(Problem::Of(plant), tau_bar, o, stop, starts);
}

DesignResult DesignTrueNormMinGamma(const Problem& problem, double tau_bar, const DesignOptions& o,
                                    const StopToken& stop, const std::vector<TrueNormStart>* starts) {
  const auto t0 = Clock::now();
  for (const Plant& p : problem.set.AllPlants()) CheckDesignArgs(p);
  DesignSummary spent;
  const std::vector<TrueNormStart> own =
      starts ? std::vector<TrueNormStart>() : ProblemStarts(problem, 0.0, tau_bar, o, stop, &spent);
  const TrueNormGain gain = MinimizeTrueNorm(problem, tau_bar, starts ? *starts : own, o.true_norm, stop, o.progress);
  if (!gain.found) {
    DesignResult r;
    r.method = "bessel_legendre";
    r.tau_bar_s = tau_bar;
    r.order = o.order;
    r.certificate_message = gain.message;
    r.summary.message = "true-norm search: " + gain.message;
    r.summary.SetCounts(spent);
    r.summary.wall_time_s = Since(t0);
    MarkStopped(stop, &r.summary);
    return r;
  }
  // Not evaluated when the call was stopped in the gain search (no certificate is tried then).
  const bool certify = o.true_norm.certify && !stop.StopRequested();
  const double true_norm = certify ? WorstNorm(problem, gain.controller, tau_bar) : kNaN;
  const std::vector<ClosedLoop> loops = VertexLoops(problem, gain.controller);
  // The gain's true norm J is known and no certificate can go below it: certify at
  // J (1 + tol) (automatic pieces), the order raised there up to max_order if it does not
  // certify, then J (1 + 2 tol), J (1 + 4 tol), … at the options' order. A certificate closer
  // than tol is not sought: it needs ever shorter pieces where the norm peaks (often τ = 0,
  // where short pieces are thin and slow).
  const double tol = o.true_norm.gamma_tolerance;
  DesignResult r;
  DesignSummary total = spent;
  bool done = false;
  double failed_f = 0.0;  // the largest factor tried that did not certify
  for (double f : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    if (!certify || stop.StopRequested()) break;
    const double g = true_norm * (1.0 + f * tol);
    const int top = f == 1.0 ? std::max(o.order, o.true_norm.max_order) : o.order;
    for (int N = o.order; N <= top && !done; ++N) {
      DesignOptions on = o;
      on.order = N;
      DesignResult c = AnalyzeBesselLegendre(loops, g, tau_bar, on, stop);
      total.Accumulate(c.summary);
      if (c.certified || r.K.size() == 0) r = std::move(c);
      done = r.certified;
    }
    if (done) {
      // Certified at J (1 + f tol) after J (1 + f tol / 2) failed: two bisection steps between
      // them (at the base order), so the answer is within a quarter of that step of the boundary.
      double lo = failed_f, hi = f;
      for (int k = 0; k < 2 && lo > 0.0 && !stop.StopRequested(); ++k) {
        const double mid = 0.5 * (lo + hi);
        DesignResult c = AnalyzeBesselLegendre(loops, true_norm * (1.0 + mid * tol), tau_bar, o, stop);
        total.Accumulate(c.summary);
        if (c.certified) {
          r = std::move(c);
          hi = mid;
        } else {
          lo = mid;
        }
      }
      break;
    }
    failed_f = f;
  }
  r.summary.SetCounts(total);
  if (r.breakpoints_s.empty()) {
    // Stopped before any certificate was tried.
    r.method = "bessel_legendre";
    r.tau_bar_s = tau_bar;
    r.order = o.order;
  }
  Decorate(problem, gain, r.gamma, tau_bar, &r);
  r.summary.start = "true norm (" + gain.start + ")";
  r.summary.message += "; true-norm search: " + std::to_string(gain.evaluations) + " evaluations, " +
                       std::to_string(gain.local_solves) + " local solves";
  r.summary.wall_time_s = Since(t0);
  MarkStopped(stop, &r.summary);
  return r;
}

SearchSummary TrueNormMaxTauBar(const Plant& plant, double gamma, const SearchOptions& o, const StopToken& stop) {
  return TrueNormMaxTauBar(Problem::Of(plant), gamma, o, stop);
}

namespace {

// The delay at which the controller's true norm first reaches γ, at the worst plant of the set.
TrueNormFigures TrueLimit(const Problem& problem, const Controller& c, double gamma, double tau_bar) {
  TrueNormFigures worst;
  bool have = false;
  for (const Plant& p : problem.set.AllPlants()) {
    const TrueNormFigures f = EvaluateTrueNorm(p, c, gamma, tau_bar, tau_bar > 0.0 ? 21 : 2);
    if (!have || !(f.tau_limit_s >= worst.tau_limit_s)) worst = f;
    have = true;
  }
  return worst;
}

}  // namespace

SearchSummary TrueNormMaxTauBar(const Problem& problem, double gamma, const SearchOptions& o, const StopToken& stop) {
  SearchRun run(o, SearchQuantity::kTauBar, gamma, stop);
  const DesignOptions d = run.ProbeOptions(o.design);
  const TrueNormOptions& tn = d.true_norm;
  // Starts, and the first τ̄: the largest true limit at γ among them.
  DesignSummary spent;
  std::vector<TrueNormStart> starts = ProblemStarts(problem, gamma, 0.0, d, stop, &spent);
  run.Count(spent.solves, spent.newton_steps);
  double tau0 = 0.0;
  for (const auto& s : starts) {
    const TrueNormFigures f = TrueLimit(problem, s.Of(), gamma, 0.0);
    if (std::isfinite(f.tau_limit_s) && f.tau_limit_s > tau0) tau0 = f.tau_limit_s;
  }
  if (!(tau0 > 0.0)) tau0 = o.tau_bar_good_s;
  tau0 = std::min(tau0, o.tau_bar_limit_s);
  std::vector<GainProbe> done;
  int evaluations = 0;
  // A probe: the gain search at τ̄ meets γ_d on the true norm (not a certificate: the kind says
  // so); it runs no backend solve.
  auto probe = [&](double tau, const std::vector<TrueNormStart>& from) {
    const auto tp = Clock::now();
    GainProbe g{tau, MinimizeTrueNorm(problem, tau, from, tn, stop, d.progress)};
    evaluations += g.gain.evaluations;
    const double target = gamma * (1.0 - tn.gamma_tolerance);
    ProbeOutcome out;
    out.certified = g.gain.found && g.gain.max_norm <= target;
    out.margin = g.gain.found ? std::log(target / g.gain.max_norm) : -1.0;
    run.Record(tau, "true norm (" + std::to_string(g.gain.local_solves) + " local solves)", out, Since(tp));
    done.push_back(g);
    return done.back();
  };
  auto warm = [&](const GainProbe& g, const char* label) {
    return std::vector<TrueNormStart>{{label, g.gain.K, g.gain.controller}};
  };
  // The gain is designed for γ_d = γ (1 − gamma_tolerance): a certificate needs slack at every
  // delay, and at J*(τ̄) = γ exactly there is none (the worst delay is often τ = 0, where the
  // designed loop sits on γ). The certified τ̄ then comes close to the gain's true limit at γ,
  // which lies beyond the τ̄ it was designed at.
  const double gamma_d = gamma * (1.0 - tn.gamma_tolerance);
  // The good end (J* ≤ γ_d) and a bad end (J* > γ_d), growing by 1.25.
  GainProbe good = probe(tau0, starts);
  if (!good.gain.found || !(good.gain.max_norm <= gamma_d)) {
    // Not even the first τ̄: step down.
    double tau = tau0;
    bool ok = false;
    for (int k = 0; k < 12 && !ok && !stop.StopRequested(); ++k) {
      tau *= 0.5;
      good = probe(tau, good.gain.found ? warm(good, "warm") : starts);
      ok = good.gain.found && good.gain.max_norm <= gamma_d;
    }
    if (!ok) {
      BracketSearchSummary b;
      b.termination = BracketTermination::kNoCertifiedPoint;
      b.message = "no gain meets gamma on the true norm";
      return run.Finish(b, "bessel_legendre");
    }
  }
  GainProbe bad;
  bool have_bad = false;
  GainProbe prev = good;
  bool have_prev = false;
  for (int k = 0; k < 20 && !have_bad && !stop.StopRequested(); ++k) {
    // The log-margin log(γ_d / J*) falls about linearly in τ̄: extrapolate its zero from the
    // last two good points (a little beyond, to get a bad end), else grow by 1.25.
    double tau = good.tau * 1.25;
    const double mg = std::log(gamma_d / good.gain.max_norm), mp = have_prev ? std::log(gamma_d / prev.gain.max_norm) : 0.0;
    if (have_prev && mp > mg && good.tau > prev.tau)
      tau = std::clamp(good.tau + 1.02 * mg * (good.tau - prev.tau) / (mp - mg), 1.05 * good.tau, 2.0 * good.tau);
    tau = std::min(o.tau_bar_limit_s, tau);
    if (tau <= good.tau) break;
    GainProbe g = probe(tau, warm(good, "warm"));
    if (g.gain.found && g.gain.max_norm <= gamma_d) {
      prev = good;
      have_prev = true;
      good = g;
    } else {
      bad = g;
      have_bad = true;
    }
  }
  // Regula falsi (Illinois) on F(τ̄) = log(J*(τ̄)/γ), safeguarded by bisection.
  auto F = [&](const GainProbe& g) { return g.gain.found ? std::log(g.gain.max_norm / gamma_d) : 1.0; };
  double fg = F(good), fb = have_bad ? F(bad) : 0.0;
  int side = 0;
  while (have_bad && bad.tau - good.tau > tn.tau_tolerance * good.tau && !stop.StopRequested()) {
    double tau = good.tau - fg * (bad.tau - good.tau) / (fb - fg);
    const double lo = good.tau + 0.05 * (bad.tau - good.tau), hi = bad.tau - 0.05 * (bad.tau - good.tau);
    if (!std::isfinite(tau) || tau < lo || tau > hi) tau = 0.5 * (good.tau + bad.tau);
    GainProbe g = probe(tau, {{"warm", good.gain.K, good.gain.controller},
                              {"warm high", bad.gain.found ? bad.gain.K : good.gain.K,
                               bad.gain.found ? bad.gain.controller : good.gain.controller}});
    if (g.gain.found && g.gain.max_norm <= gamma_d) {
      good = g;
      fg = F(g);
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      bad = g;
      fb = F(g);
      if (side == 1) fg *= 0.5;
      side = 1;
    }
  }
  // The certificate of the good end's gain, within tau_tolerance of its true limit. The cover
  // starts at a tenth of that limit: pieces at very small delays are thin (R grows like 1/τ)
  // and slow to solve, and a sub-interval of a certified piece needs no probe.
  const TrueNormFigures limit = TrueLimit(problem, good.gain.controller, gamma, good.tau);
  SearchOptions oc = o;
  if (std::isfinite(limit.tau_limit_s) && limit.tau_limit_s > 0.0) {
    oc.tau_bar_good_s = std::max(o.tau_bar_good_s, 0.1 * limit.tau_limit_s);
    oc.tau_bar_bad_s = std::max(2.0 * oc.tau_bar_good_s, std::min(o.tau_bar_limit_s, 0.5 * limit.tau_limit_s));
    // Each piece's end to a quarter of the tolerance on the whole.
    oc.tau_tolerance_s = std::max(o.tau_tolerance_s, 0.25 * tn.tau_tolerance * limit.tau_limit_s);
  }
  const CoverResult cover =
      CoverMaxTauBar(VertexLoops(problem, good.gain.controller), gamma, oc, limit.tau_limit_s, &run);
  SearchSummary out = CoverSummary(cover, run);
  if (out.design) {
    Decorate(problem, good.gain, gamma, out.design->tau_bar_s, &*out.design);
    out.design->true_norm->tau_limit_s = limit.tau_limit_s;
    if (std::isfinite(limit.tau_limit_s) && limit.tau_limit_s > 0)
      out.design->true_norm->tau_ratio = out.design->tau_bar_s / limit.tau_limit_s;
    out.design->summary.start = "true norm (" + good.gain.start + ")";
    out.design->summary.message += "; true-norm search: " + std::to_string(evaluations) + " evaluations, designed at " +
                                   std::to_string(1e3 * good.tau) + " ms";
  }
  out.message += "; gain designed on the true norm at tau_bar " + std::to_string(good.tau) + " s";
  if (stop.StopRequested() && out.termination == BracketTermination::kConverged) {
    // The gain search was cut short: its τ̄ is not the largest, whatever the cover of its gain says.
    out.termination = stop.reason() == StopReason::kCancelled ? BracketTermination::kCancelled
                                                                : BracketTermination::kTimeLimit;
    out.message = "stopped before the gain search closed its bracket; " + out.message;
  }
  return out;
}

}  // namespace tausynth::synth
