// The searches with the Bessel–Legendre hierarchy (search.h, method kBesselLegendre).
//
// The largest τ̄ the hierarchy certifies for a given gain: the greedy cover. Piece 0 is the longest [0, b_1] that certifies
// (a bracket search on b_1), piece 1 the longest [b_1, b_2], and so on. A sub-interval of a
// certified piece is certified (the condition at its two ends is a convex combination of the
// piece's), so for any cover [0, c_1], [c_1, c_2], … by the same number of pieces c_k ≤ b_k by
// induction: the greedy cover reaches furthest. Automatic pieces stop when a new piece adds less
// than 0.1 % of τ̄ (they shrink toward the limit of the order), or at max_pieces.

#include "methods/bessel_legendre/bessel_legendre_cover.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "methods/bessel_legendre/bessel_legendre_solver.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double Steering(const BesselLegendrePiece& p) {
  return std::isfinite(p.margin.relative) ? p.margin.relative : -1.0;
}

// The greedy cover of [0, …] for one gain at γ (see the file comment); its probes recorded in
// the search's run.
struct Cover {
  std::vector<BesselLegendrePiece> pieces;
  bool has_bound = false;
  double bound = 0.0;  // the first right end not certified in the last piece's bracket
  BracketTermination termination = BracketTermination::kNotRun;
  std::string message;
  double reach() const { return pieces.empty() ? 0.0 : pieces.back().hi; }
};

Cover GreedyCover(const BesselLegendreSolver& solver, double gamma, const SearchOptions& o, SearchRun* run) {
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
      ProbeOutcome out;
      out.certified = p->certified;
      out.margin = Steering(*p);
      out.solves = p->summary.solves;
      out.newton_steps = p->summary.newton_steps;
      if (p->certified && (!best || b > best->hi)) best = p;
      return run->Record(b, "piece " + std::to_string(c.pieces.size()) + ", order " + std::to_string(solver.order()),
                         out, Since(t0));
    };
    if (run->stop().StopRequested()) break;
    BracketSearchOptions bo;
    bo.algorithm = o.algorithm;
    bo.limit = o.tau_bar_limit_s;
    bo.abs_tol = o.tau_tolerance_s;
    if (c.pieces.empty()) {
      // A piece [0, b] with b far below the loop's time scale 1/ρ is thin: R grows like 1/b and
      // the certificate's scaled margins fall like (b ρ)², below its tolerance when b ρ ≲ 1e-2.
      // The first probe is therefore at least 0.05/ρ, ρ the largest mode magnitude of A + B2K.
      const Plant& pl = solver.plant();
      const double rho = sim::SpectralRadius(pl.A + pl.B2 * solver.gain());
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
    BracketSearchSummary s = BracketWithContinuation(oracle, BracketGoal::kLargest, bo, *run);
    // If the first probe did not certify, try ten times shorter (twice for the first piece, once
    // for the others).
    for (int k = 0; !best && s.termination == BracketTermination::kNoCertifiedPoint && k < (c.pieces.empty() ? 2 : 1) &&
                    !run->stop().StopRequested();
         ++k) {
      bo.bad = bo.good;
      bo.good = a + 0.1 * (bo.good - a);
      s = BracketWithContinuation(oracle, BracketGoal::kLargest, bo, *run);
    }
    // The first piece [0, b] may also fail because b is too short (thin, above), not too long:
    // an unstable random plant failed at 17.6, 1.76 and 0.176 ms and certified at 50 ms. Its
    // matrices certify every [0, b'] with b' < b as well (Φ is convex in τ: affine plus τ² FᵀRF
    // with R ≻ 0, so Φ(b') ≺ 0 between Φ(0) and Φ(b)), so a longer piece that certifies is the
    // answer for the shorter ones too. Probe 3, 9 and 27 times the first value.
    for (double f : {3.0, 9.0, 27.0}) {
      if (best || !c.pieces.empty() || s.termination != BracketTermination::kNoCertifiedPoint) break;
      if (run->stop().StopRequested()) break;
      if (!(f * first_good < o.tau_bar_limit_s)) break;
      bo.good = f * first_good;
      bo.bad = std::min(o.tau_bar_limit_s, 4.0 * bo.good);
      if (!(bo.bad > bo.good)) break;
      s = BracketWithContinuation(oracle, BracketGoal::kLargest, bo, *run);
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

CoverResult FromCover(const Cover& c, const BesselLegendreSolver& solver, double gamma) {
  CoverResult out;
  out.termination = c.termination;
  out.message = c.message + " (" + std::to_string(c.pieces.size()) + " pieces)";
  if (!c.pieces.empty()) {
    DesignResult r = solver.Assemble(c.pieces, gamma);
    out.certified = r.certified;
    out.reach = r.certified ? c.reach() : 0.0;
    if (!r.certified) out.message += "; the assembled cover did not certify: " + r.certificate_message;
    out.design = r;
  }
  out.has_bound = c.has_bound;
  out.bound = c.bound;
  return out;
}

}  // namespace

CoverResult CoverMaxTauBar(const Plant& plant, const MatrixXd& K, double gamma, const SearchOptions& o, double target,
                           SearchRun* run) {
  return CoverMaxTauBar(std::vector<ClosedLoop>{{plant, K}}, gamma, o, target, run);
}

CoverResult CoverMaxTauBar(const std::vector<ClosedLoop>& loops, double gamma, const SearchOptions& o, double target,
                           SearchRun* run) {
  CoverResult best;
  bool have = false;
  const DesignOptions& d = o.design;
  const int top = std::isfinite(target) ? std::max(d.order, d.true_norm.max_order) : d.order;
  for (int N = d.order; N <= top; ++N) {
    if (have && run->stop().StopRequested()) break;
    SearchOptions on = o;
    on.design.order = N;
    const BesselLegendreSolver solver(loops, run->ProbeOptions(on.design), run->stop());
    CoverResult s = FromCover(GreedyCover(solver, gamma, on, run), solver, gamma);
    if (!have || (s.certified && (!best.certified || s.reach > best.reach))) {
      best = s;
      have = true;
    }
    if (!std::isfinite(target) || (s.certified && s.reach >= (1.0 - d.true_norm.tau_tolerance) * target)) break;
  }
  return best;
}

SearchSummary CoverSummary(const CoverResult& c, const SearchRun& run) {
  BracketSearchSummary b;
  b.termination = c.termination;
  b.message = c.message;
  b.has_certified = c.certified;
  b.best_certified = c.reach;
  b.has_bound = c.has_bound;
  b.not_found_beyond = c.bound;
  SearchSummary out = run.Finish(b, "bessel_legendre");
  if (c.design) out.design = *c.design;
  return out;
}

}  // namespace tausynth::synth
