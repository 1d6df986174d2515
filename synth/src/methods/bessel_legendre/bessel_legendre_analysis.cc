// The certificate of a given gain by the Bessel–Legendre hierarchy (bessel_legendre_analysis.h):
// the placement of the pieces over [0, τ̄] at γ, and the smallest γ.

#include "methods/bessel_legendre/bessel_legendre_analysis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "methods/bessel_legendre/bessel_legendre_solver.h"
#include "methods/lmi_driver.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> Uniform(double tau_bar, int pieces) {
  std::vector<double> b(pieces + 1);
  for (int i = 0; i <= pieces; ++i) b[i] = tau_bar * i / pieces;
  b.back() = tau_bar;
  return b;
}

}  // namespace

DesignResult AnalyzeBesselLegendre(const Plant& plant, const MatrixXd& K, double gamma, double tau_bar_s,
                                   const DesignOptions& o, const StopToken& stop) {
  return AnalyzeBesselLegendre(std::vector<ClosedLoop>{{plant, K}}, gamma, tau_bar_s, o, stop);
}

DesignResult AnalyzeBesselLegendre(const std::vector<ClosedLoop>& loops, double gamma, double tau_bar_s,
                                   const DesignOptions& o, const StopToken& stop) {
  const auto t0 = Clock::now();
  const BesselLegendreSolver solver(loops, o, stop);
  const Plant& plant = solver.plant();
  const MatrixXd& K = solver.gain();
  // A short [0, τ̄] is thin (R grows like 1/τ̄, see bessel_legendre_search.cc) and may fail where
  // a longer piece certifies; the longer piece's matrices also certify [0, τ̄] (Φ is convex in τ:
  // affine plus τ² FᵀRF, R ≻ 0). So one piece [0, f τ̄], f = 3, 9, 27, … up to 2/ρ (ρ the
  // largest mode magnitude of A + B2K: the thinness is in τ̄ ρ), its matrices re-checked on
  // [0, τ̄]. Tried before halving when τ̄ ρ < 0.05, after it otherwise.
  const double rho = sim::SpectralRadius(plant.A + plant.B2 * K);
  const bool thin = rho > 0.0 && std::isfinite(rho) && tau_bar_s * rho < 0.05;
  DesignSummary extra;  // the solves of the longer pieces
  auto longer_piece = [&](DesignResult* out) {
    const double top = std::max(27.0 * tau_bar_s, rho > 0.0 && std::isfinite(rho) ? 2.0 / rho : 0.0);
    for (double f = 3.0; f * tau_bar_s <= top * (1.0 + 1e-12); f *= 3.0) {
      BesselLegendrePiece longer = solver.MaxMargin(0.0, f * tau_bar_s, gamma);
      extra.Accumulate(longer.summary);
      if (!longer.certified) continue;
      longer.hi = tau_bar_s;
      DesignResult again = solver.Assemble({longer}, gamma);
      if (!again.certified) continue;
      again.summary.solves = again.summary.newton_steps = again.summary.ipopt_iterations = 0;
      again.summary.message += "; the matrices of one piece [0, " + std::to_string(f * tau_bar_s) + " s]";
      *out = std::move(again);
      return true;
    }
    return false;
  };
  std::vector<BesselLegendrePiece> pieces;
  DesignResult r;
  bool done = false;
  if (o.pieces > 0) {
    const std::vector<double> b = Uniform(tau_bar_s, o.pieces);
    for (int i = 0; i < o.pieces; ++i) pieces.push_back(solver.MaxMargin(b[i], b[i + 1], gamma));
  } else {
    // Automatic: halve every piece that does not certify, up to max_pieces.
    pieces.push_back(solver.MaxMargin(0.0, tau_bar_s, gamma));
    if (!pieces.front().certified && thin && longer_piece(&r)) {
      done = true;
      r.summary.Accumulate(pieces.front().summary);
    }
    DesignSummary spent;
    for (; !done && !stop.StopRequested();) {
      int failing = 0;
      for (const auto& p : pieces) failing += !p.certified;
      if (failing == 0 || static_cast<int>(pieces.size()) + failing > o.max_pieces) break;
      std::vector<BesselLegendrePiece> next;
      for (auto& p : pieces) {
        if (p.certified) {
          next.push_back(std::move(p));
          continue;
        }
        spent.Accumulate(p.summary);
        const double mid = 0.5 * (p.lo + p.hi);
        next.push_back(solver.MaxMargin(p.lo, mid, gamma, &p));
        next.push_back(solver.MaxMargin(mid, p.hi, gamma, &p));
      }
      pieces = std::move(next);
    }
    if (!pieces.empty()) pieces.front().summary.Accumulate(spent);
  }
  if (!done) {
    r = solver.Assemble(pieces, gamma);  // its summary counts every piece's solves
    if (!r.certified && o.pieces == 0 && !thin) {
      const DesignSummary pieces_spent = r.summary;
      DesignResult again;
      if (longer_piece(&again)) {
        r = std::move(again);
        r.summary.SetCounts(pieces_spent);
      }
    }
  }
  r.summary.Accumulate(extra);
  r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!r.certified && !r.certificate_message.empty()) r.summary.message += "; not certified: " + r.certificate_message;
  MarkStopped(stop, &r.summary);
  return r;
}

DesignResult AnalyzeBesselLegendreMinGamma(const Plant& plant, const MatrixXd& K, double tau_bar_s,
                                           const DesignOptions& o, const StopToken& stop, double gamma_start,
                                           double relative_tolerance) {
  return AnalyzeBesselLegendreMinGamma(std::vector<ClosedLoop>{{plant, K}}, tau_bar_s, o, stop, gamma_start,
                                       relative_tolerance);
}

DesignResult AnalyzeBesselLegendreMinGamma(const std::vector<ClosedLoop>& loops, double tau_bar_s,
                                           const DesignOptions& o, const StopToken& stop, double gamma_start,
                                           double relative_tolerance) {
  const auto t0 = Clock::now();
  const Plant& plant = loops.front().plant;
  if (plant.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  if (!(gamma_start >= 0.0) || !std::isfinite(gamma_start)) throw std::invalid_argument("gamma_start must be >= 0");
  if (!(relative_tolerance > 0.0) || !std::isfinite(relative_tolerance))
    throw std::invalid_argument("relative_tolerance must be > 0");
  const BesselLegendreSolver solver(loops, o, stop);
  DesignSummary spent;
  // 1. One piece, min γ² (one barrier solve after a feasible one): an upper estimate, since
  //    pieces only lower it. Its point is on the margin floor; certified below by max margin.
  const BesselLegendrePiece one = solver.MinGamma(0.0, tau_bar_s, gamma_start);
  spent.Accumulate(one.summary);
  if (!(one.valid && std::isfinite(one.gamma) && one.gamma > 0.0)) {
    DesignResult r = solver.Assemble({one}, kNaN);
    r.summary.SetCounts(spent);
    r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.certificate_message = "no feasible gamma: " + one.message;
    return r;
  }
  // 2. A bisection on γ over the certified covers of [0, τ̄] (AnalyzeBesselLegendre: equal pieces,
  //    or automatic halving): between gamma_start (a lower bound when it is the true norm, which
  //    no certificate can beat) and the first γ that certifies above the single-piece minimum.
  auto analyze = [&](double g) {
    DesignResult r = AnalyzeBesselLegendre(loops, g, tau_bar_s, o, stop);
    spent.Accumulate(r.summary);
    return r;
  };
  DesignResult best;
  bool have = false;
  double hi = one.gamma;
  for (double up : {1e-4, 1e-3, 1e-2, 0.1, 1.0}) {
    if (stop.StopRequested()) break;
    best = analyze(hi * (1.0 + up));
    if (best.certified) {
      hi = best.gamma;
      have = true;
      break;
    }
  }
  if (!have) {
    best.summary.SetCounts(spent);
    best.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    MarkStopped(stop, &best.summary);
    return best;
  }
  double lo = gamma_start > 0.0 && gamma_start < hi ? gamma_start : one.gamma / 1.2;
  const bool pieces_help = o.pieces != 1;
  for (int it = 0; pieces_help && it < 30 && hi > lo * (1.0 + relative_tolerance) && !stop.StopRequested(); ++it) {
    const double g = 0.5 * (lo + hi);
    DesignResult r = analyze(g);
    if (r.certified) {
      best = std::move(r);
      hi = g;
    } else {
      lo = g;
    }
  }
  DesignResult r = std::move(best);
  r.summary.solves = spent.solves;
  r.summary.newton_steps = spent.newton_steps;
  r.summary.ipopt_iterations = spent.ipopt_iterations;
  r.summary.solver_min_gamma = lo;  // no cover of these pieces certified at or below it
  r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  MarkStopped(stop, &r.summary);
  return r;
}

}  // namespace tausynth::synth
