// The searches with the Bessel–Legendre hierarchy (search.h, method kBesselLegendre).
//
// Max τ̄ for a fixed gain: the greedy cover. Piece 0 is the longest [0, b_1] that certifies
// (a bracket search on b_1), piece 1 the longest [b_1, b_2], and so on. A sub-interval of a
// certified piece is certified (the condition at its two ends is a convex combination of the
// piece's), so for any cover [0, c_1], [c_1, c_2], … by the same number of pieces c_k ≤ b_k by
// induction: the greedy cover reaches furthest. Automatic pieces stop when a new piece adds less
// than 0.1 % of τ̄ (they shrink toward the limit of the order), or at max_pieces.
//
// Max τ̄ with K free: J*(τ̄) = min over K of the true worst-case norm on [0, τ̄] grows with τ̄;
// the largest τ̄ with J*(τ̄) ≤ γ is bracketed (from the largest true limit at γ among the
// starts; the log-margin extrapolated) and closed by regula falsi on log(J*/γ) to tau_tolerance,
// each probe's gain search warm-started from the last gain that met γ. The gain is designed for
// γ (1 − gamma_tolerance), so that the certificate has room at every delay. The gain at the good end is then certified by the greedy cover,
// the order raised until the certified τ̄ is within tau_tolerance of that gain's true limit.

#include "bessel_legendre_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "bessel_legendre_solve.h"
#include "tausynth/synth/bessel_legendre.h"
#include "tausynth/synth/true_norm_design.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double Steering(const BesselLegendrePiece& p) {
  return std::isfinite(p.margin.relative) ? p.margin.relative : -1.0;
}

// The greedy cover of [0, …] for one gain at γ (see the file comment).
struct Cover {
  std::vector<BesselLegendrePiece> pieces;
  bool has_bound = false;
  double bound = 0.0;  // the first right end not certified in the last piece's bracket
  BracketTermination termination = BracketTermination::kNotRun;
  std::string message;
  std::vector<SearchProbe> probes;
  int solves = 0;
  long newton_steps = 0;
  double reach() const { return pieces.empty() ? 0.0 : pieces.back().hi; }
};

Cover GreedyCover(const BesselLegendreSolver& solver, double gamma, const SearchOptions& o) {
  Cover c;
  const DesignOptions& d = solver.options();
  const int max_pieces = d.pieces > 0 ? d.pieces : d.max_pieces;
  double a = 0.0, prev_len = 0.0;
  while (static_cast<int>(c.pieces.size()) < max_pieces) {
    std::shared_ptr<BesselLegendrePiece> best;  // the certified piece [a, b] with the largest b
    const BesselLegendrePiece* warm = c.pieces.empty() ? nullptr : &c.pieces.back();
    const BracketOracle oracle = [&](double b) {
      const auto t0 = Clock::now();
      auto p = std::make_shared<BesselLegendrePiece>(solver.MaxMargin(a, b, gamma, best ? best.get() : warm));
      SearchProbe sp;
      sp.value = b;
      sp.certified = p->certified;
      sp.margin = Steering(*p);
      sp.solves = p->summary.solves;
      sp.newton_steps = p->summary.newton_steps;
      sp.wall_s = Since(t0);
      sp.kind = "piece " + std::to_string(c.pieces.size());
      c.probes.push_back(sp);
      c.solves += sp.solves;
      c.newton_steps += sp.newton_steps;
      if (o.on_probe) o.on_probe(sp);
      if (p->certified && (!best || b > best->hi)) best = p;
      return BracketProbe{sp.certified, sp.margin};
    };
    BracketSearchOptions bo;
    bo.algorithm = o.algorithm;
    bo.limit = o.tau_bar_limit_s;
    bo.abs_tol = o.tau_tolerance_s;
    if (c.pieces.empty()) {
      // A piece [0, b] with b far below the loop's time scale 1/ρ is thin: R grows like 1/b and
      // the certificate's scaled margins fall like (b ρ)², below its tolerance when b ρ ≲ 1e-2.
      // The first probe is therefore at least 0.05/ρ, ρ the largest mode magnitude of A + B2K.
      const Plant& pl = solver.plant();
      const double rho = (pl.A + pl.B2 * solver.gain()).eigenvalues().cwiseAbs().maxCoeff();
      bo.good = o.tau_bar_good_s;
      if (rho > 0.0 && std::isfinite(rho)) bo.good = std::max(bo.good, 0.05 / rho);
      bo.bad = o.tau_bar_bad_s;
      if (!(bo.bad > bo.good)) bo.bad = std::min(o.tau_bar_limit_s, 4.0 * bo.good);
      if (!(bo.bad > bo.good)) break;
    } else {
      // [a, a + ε] certifies whenever the last piece did at a (strictly, so by continuity), for
      // ε small enough: half the tolerance (a tenth of that if it does not, below).
      bo.good = a + 0.5 * o.tau_tolerance_s;
      bo.bad = std::min(o.tau_bar_limit_s, a + std::max(prev_len, 4.0 * o.tau_tolerance_s));
      if (!(bo.bad > bo.good) || bo.good >= o.tau_bar_limit_s) break;
    }
    const double first_good = bo.good;
    BracketSearchSummary s = BracketSearch(oracle, BracketGoal::kLargest, bo);
    // If the first probe did not certify, try ten times shorter (twice for the first piece, once
    // for the others).
    for (int k = 0; !best && s.termination == BracketTermination::kNoCertifiedPoint && k < (c.pieces.empty() ? 2 : 1);
         ++k) {
      bo.bad = bo.good;
      bo.good = a + 0.1 * (bo.good - a);
      s = BracketSearch(oracle, BracketGoal::kLargest, bo);
    }
    // The first piece [0, b] may also fail because b is too short (thin, above), not too long:
    // an unstable random plant failed at 17.6, 1.76 and 0.176 ms and certified at 50 ms. Its
    // matrices certify every [0, b'] with b' < b as well (Φ is convex in τ: affine plus τ² FᵀRF
    // with R ≻ 0, so Φ(b') ≺ 0 between Φ(0) and Φ(b)), so a longer piece that certifies is the
    // answer for the shorter ones too. Probe 3, 9 and 27 times the first value.
    for (double f : {3.0, 9.0, 27.0}) {
      if (best || !c.pieces.empty() || s.termination != BracketTermination::kNoCertifiedPoint) break;
      if (!(f * first_good < o.tau_bar_limit_s)) break;
      bo.good = f * first_good;
      bo.bad = std::min(o.tau_bar_limit_s, 4.0 * bo.good);
      if (!(bo.bad > bo.good)) break;
      s = BracketSearch(oracle, BracketGoal::kLargest, bo);
    }
    c.termination = s.termination;
    c.message = s.message;
    if (s.has_bound) {
      c.has_bound = true;
      c.bound = s.not_found_beyond;
    }
    if (!best) {
      // Not even the first probe of this piece certified: the cover cannot be extended (its
      // end is within the bracket tolerance of where the order's pointwise condition fails).
      if (!c.pieces.empty()) {
        c.termination = BracketTermination::kConverged;
        c.message = "no further piece extends the cover";
        if (!(c.has_bound && c.bound > c.reach())) {
          c.has_bound = true;
          c.bound = bo.good;
        }
      }
      break;
    }
    prev_len = best->hi - a;
    a = best->hi;
    c.pieces.push_back(*best);
    if (s.termination == BracketTermination::kAllCertified) break;
    if (d.pieces == 0 && prev_len < 1e-3 * a) break;
  }
  if (!c.pieces.empty() && !(c.has_bound && c.bound > c.reach())) c.has_bound = false;
  if (c.pieces.empty()) c.termination = BracketTermination::kNoCertifiedPoint;
  return c;
}

SearchSummary FromCover(const Cover& c, const BesselLegendreSolver& solver, double gamma, const SearchOptions& o) {
  SearchSummary out;
  out.quantity = SearchQuantity::kTauBar;
  out.condition = Method::kBesselLegendre;
  out.algorithm = o.algorithm;
  out.termination = c.termination;
  out.message = c.message + " (" + std::to_string(c.pieces.size()) + " pieces)";
  out.fixed_value = gamma;
  out.probes = c.probes;
  out.solves = c.solves;
  out.newton_steps = c.newton_steps;
  if (!c.pieces.empty()) {
    DesignResult r = solver.Assemble(c.pieces, gamma);
    out.has_certified = r.certified;
    out.best_certified = r.certified ? c.reach() : 0.0;
    if (!r.certified) out.message += "; the assembled cover did not certify: " + r.certificate_message;
    out.design = r;
  }
  out.has_bound = c.has_bound;
  out.not_found_beyond = c.bound;
  return out;
}

// The greedy cover of K, the order raised (up to max_order) until the certified τ̄ is within
// tau_tolerance of `target` (the gain's true limit; NaN: no raising).
SearchSummary CertifyGainMaxTau(const Plant& plant, const MatrixXd& K, double gamma, const SearchOptions& o,
                                double target) {
  SearchSummary best;
  bool have = false;
  int solves = 0;
  long newton = 0;
  std::vector<SearchProbe> probes;
  const DesignOptions& d = o.design;
  const int top = std::isfinite(target) ? std::max(d.order, d.true_norm.max_order) : d.order;
  for (int N = d.order; N <= top; ++N) {
    SearchOptions on = o;
    on.design.order = N;
    const BesselLegendreSolver solver(plant, K, on.design);
    SearchSummary s = FromCover(GreedyCover(solver, gamma, on), solver, gamma, on);
    solves += s.solves;
    newton += s.newton_steps;
    probes.insert(probes.end(), s.probes.begin(), s.probes.end());
    if (!have || (s.has_certified && (!best.has_certified || s.best_certified > best.best_certified))) {
      best = s;
      have = true;
    }
    if (!std::isfinite(target) || (s.has_certified && s.best_certified >= (1.0 - d.true_norm.tau_tolerance) * target))
      break;
  }
  best.solves = solves;
  best.newton_steps = newton;
  best.probes = probes;
  return best;
}

// J*(τ̄) probes of the designed max-τ̄ search.
struct GainProbe {
  double tau = 0.0;
  TrueNormGain gain;
};

}  // namespace

SearchSummary BesselLegendreMaxTauBar(const Plant& plant, double gamma, const SearchOptions& o) {
  const auto t0 = Clock::now();
  if (plant.IsPureStability()) gamma = 1.0;
  if (o.fixed_gain) {
    SearchSummary s = CertifyGainMaxTau(plant, *o.fixed_gain, gamma, o, kNaN);
    s.wall_s = Since(t0);
    return s;
  }
  const DesignOptions& d = o.design;
  const TrueNormOptions& tn = d.true_norm;
  // Starts, and the first τ̄: the largest true limit at γ among them.
  std::vector<TrueNormStart> starts = TrueNormStarts(plant, gamma, 0.0, d);
  double tau0 = 0.0;
  for (const auto& s : starts) {
    const TrueNormFigures f = EvaluateTrueNorm(plant, s.K, gamma, 0.0, 2);
    if (std::isfinite(f.tau_limit_s) && f.tau_limit_s > tau0) tau0 = f.tau_limit_s;
  }
  if (!(tau0 > 0.0)) tau0 = o.tau_bar_good_s;
  tau0 = std::min(tau0, o.tau_bar_limit_s);
  std::vector<SearchProbe> probes;
  std::vector<GainProbe> done;
  int evaluations = 0;
  auto probe = [&](double tau, const std::vector<TrueNormStart>& from) {
    const auto tp = Clock::now();
    GainProbe g{tau, MinimizeTrueNorm(plant, tau, from, tn)};
    evaluations += g.gain.evaluations;
    SearchProbe sp;
    sp.value = tau;
    const double target = gamma * (1.0 - tn.gamma_tolerance);
    sp.certified = g.gain.found && g.gain.max_norm <= target;  // meets γ_d on the true norm (not a certificate)
    sp.margin = g.gain.found ? std::log(target / g.gain.max_norm) : -1.0;
    sp.solves = g.gain.local_solves;
    sp.wall_s = Since(tp);
    sp.kind = "true norm";
    probes.push_back(sp);
    if (o.on_probe) o.on_probe(sp);
    done.push_back(g);
    return done.back();
  };
  auto warm = [&](const GainProbe& g, const char* label) {
    return std::vector<TrueNormStart>{{label, g.gain.K}};
  };
  // The gain is designed for γ_d = γ (1 − gamma_tolerance): a certificate needs slack at every
  // delay, and at J*(τ̄) = γ exactly there is none (the worst delay is often τ = 0, where the
  // designed loop sits on γ). The certified τ̄ then comes close to the gain's true limit at γ,
  // which lies beyond the τ̄ it was designed at.
  const double gamma_d = gamma * (1.0 - tn.gamma_tolerance);
  // The good end (J* ≤ γ_d) and a bad end (J* > γ_d), growing by 1.25.
  GainProbe good = probe(tau0, starts);
  SearchSummary out;
  out.quantity = SearchQuantity::kTauBar;
  out.condition = Method::kBesselLegendre;
  out.algorithm = o.algorithm;
  out.fixed_value = gamma;
  if (!good.gain.found || !(good.gain.max_norm <= gamma_d)) {
    // Not even the first τ̄: step down.
    double tau = tau0;
    bool ok = false;
    for (int k = 0; k < 12 && !ok; ++k) {
      tau *= 0.5;
      good = probe(tau, good.gain.found ? warm(good, "warm") : starts);
      ok = good.gain.found && good.gain.max_norm <= gamma_d;
    }
    if (!ok) {
      out.termination = BracketTermination::kNoCertifiedPoint;
      out.message = "no gain meets gamma on the true norm";
      out.probes = probes;
      out.wall_s = Since(t0);
      return out;
    }
  }
  GainProbe bad;
  bool have_bad = false;
  GainProbe prev = good;
  bool have_prev = false;
  for (int k = 0; k < 20 && !have_bad; ++k) {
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
  while (have_bad && bad.tau - good.tau > tn.tau_tolerance * good.tau) {
    double tau = good.tau - fg * (bad.tau - good.tau) / (fb - fg);
    const double lo = good.tau + 0.05 * (bad.tau - good.tau), hi = bad.tau - 0.05 * (bad.tau - good.tau);
    if (!std::isfinite(tau) || tau < lo || tau > hi) tau = 0.5 * (good.tau + bad.tau);
    GainProbe g = probe(tau, {{"warm", good.gain.K}, {"warm high", bad.gain.found ? bad.gain.K : good.gain.K}});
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
  const TrueNormFigures limit = EvaluateTrueNorm(plant, good.gain.K, gamma, good.tau);
  SearchOptions oc = o;
  if (std::isfinite(limit.tau_limit_s) && limit.tau_limit_s > 0.0) {
    oc.tau_bar_good_s = std::max(o.tau_bar_good_s, 0.1 * limit.tau_limit_s);
    oc.tau_bar_bad_s = std::max(2.0 * oc.tau_bar_good_s, std::min(o.tau_bar_limit_s, 0.5 * limit.tau_limit_s));
    // Each piece's end to a quarter of the tolerance on the whole.
    oc.tau_tolerance_s = std::max(o.tau_tolerance_s, 0.25 * tn.tau_tolerance * limit.tau_limit_s);
  }
  out = CertifyGainMaxTau(plant, good.gain.K, gamma, oc, limit.tau_limit_s);
  out.probes.insert(out.probes.begin(), probes.begin(), probes.end());
  if (out.design) {
    out.design->true_norm = EvaluateTrueNorm(plant, good.gain.K, gamma, out.design->tau_bar_s);
    out.design->true_norm->tau_limit_s = limit.tau_limit_s;
    if (std::isfinite(limit.tau_limit_s) && limit.tau_limit_s > 0)
      out.design->true_norm->tau_ratio = out.design->tau_bar_s / limit.tau_limit_s;
    out.design->summary.start = "true norm (" + good.gain.start + ")";
    out.design->summary.message += "; true-norm search: " + std::to_string(evaluations) + " evaluations, designed at " +
                                   std::to_string(1e3 * good.tau) + " ms";
  }
  out.message += "; gain designed on the true norm at tau_bar " + std::to_string(good.tau) + " s";
  out.wall_s = Since(t0);
  return out;
}

SearchSummary BesselLegendreMinGamma(const Plant& plant, double tau_bar_s, const SearchOptions& o) {
  const auto t0 = Clock::now();
  SearchSummary out;
  out.quantity = SearchQuantity::kGamma;
  out.condition = Method::kBesselLegendre;
  out.algorithm = o.algorithm;
  out.fixed_value = tau_bar_s;
  DesignResult r;
  if (o.fixed_gain) {
    const TrueNormFigures f = EvaluateTrueNorm(plant, *o.fixed_gain, kNaN, tau_bar_s, 5);
    r = AnalyzeBesselLegendreMinGamma(plant, *o.fixed_gain, tau_bar_s, o.design,
                                      std::isfinite(f.max_norm) ? f.max_norm : 0.0);
  } else {
    r = DesignTrueNormMinGamma(plant, tau_bar_s, o.design);
  }
  out.solves = r.summary.solves;
  out.newton_steps = r.summary.newton_steps;
  SearchProbe p;
  p.value = r.gamma;
  p.certified = r.certified;
  p.margin = std::isfinite(r.margin.relative) ? r.margin.relative : -1.0;
  p.solves = r.summary.solves;
  p.newton_steps = r.summary.newton_steps;
  p.wall_s = r.summary.wall_time_s;
  p.kind = "min gamma";
  out.probes.push_back(p);
  if (o.on_probe) o.on_probe(p);
  out.has_certified = r.certified;
  out.best_certified = r.certified ? r.gamma : 0.0;
  // Below the pieces' own minimum the hierarchy (this order, these pieces) certifies nothing.
  out.has_bound = std::isfinite(r.summary.solver_min_gamma);
  out.not_found_beyond = out.has_bound ? r.summary.solver_min_gamma : 0.0;
  out.termination = r.certified ? BracketTermination::kConverged : BracketTermination::kNoCertifiedPoint;
  out.message = r.certified ? "min gamma of the hierarchy (" + std::to_string(r.pieces()) + " pieces, order " +
                                  std::to_string(r.order) + ")"
                            : "not certified: " + r.certificate_message;
  out.design = r;
  out.wall_s = Since(t0);
  return out;
}

}  // namespace tausynth::synth
