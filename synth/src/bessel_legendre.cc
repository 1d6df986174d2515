// Fixed-gain analysis by the Bessel–Legendre hierarchy (bessel_legendre.h): the per-piece
// solves, their assembly into one certified result, and the placement of the pieces.

#include "tausynth/synth/bessel_legendre.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bessel_legendre_solve.h"
#include "solve_condition.h"
#include "tausynth/synth/bessel_legendre_certificate.h"
#include "tausynth/synth/ipopt_backend.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// blkdiag(D, …, D) with `blocks` copies of the diagonal D.
Eigen::VectorXd Repeat(const Eigen::VectorXd& d, int blocks) {
  Eigen::VectorXd r(d.size() * blocks);
  for (int b = 0; b < blocks; ++b) r.segment(b * d.size(), d.size()) = d;
  return r;
}

void CheckArgs(const Plant& plant, const MatrixXd& K, const DesignOptions& o) {
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (K.rows() != plant.m() || K.cols() != plant.n() || !K.allFinite())
    throw std::invalid_argument("K must be m x n and finite");
}
void CheckTau(double tau) {
  if (!(tau > 0.0) || !std::isfinite(tau)) throw std::invalid_argument("tau_bar_s must be > 0 and finite");
}

std::vector<double> Uniform(double tau_bar, int pieces) {
  std::vector<double> b(pieces + 1);
  for (int i = 0; i <= pieces; ++i) b[i] = tau_bar * i / pieces;
  b.back() = tau_bar;
  return b;
}

}  // namespace

void AccumulatePieces(const std::vector<BesselLegendrePiece>& pieces, DesignSummary* s) {
  for (const auto& p : pieces) s->Accumulate(p.summary);
}

BesselLegendreSolver::BesselLegendreSolver(const Plant& plant, const MatrixXd& K, const DesignOptions& o)
    : plant_(plant), K_(K), o_(o) {
  CheckArgs(plant, K, o);
  sc_ = o.balance ? PlantScaling::Balance(plant) : PlantScaling::Identity(plant.n(), plant.m());
  sp_ = sc_.ToScaled(plant);
  Kt_ = sc_.GainToScaled(K);
}

BesselLegendreSpec BesselLegendreSolver::Spec(double lo, double hi) const {
  BesselLegendreSpec s;
  s.order = o_.order;
  s.tau_lo = lo;
  s.tau_hi = hi;
  s.K = Kt_;
  // P free symmetric with −P ≺ 0 in both backends: as a Cholesky product (the NLP's usual
  // parameterisation) −P drops out of the margin and Ipopt was seen to end with P singular
  // after the Jacobi scaling of the certificate (quarter car, order 1 and 2).
  s.cholesky = false;
  s.cholesky_delta = o_.cholesky_delta;
  s.min_gamma_margin = o_.min_gamma_margin;
  return s;
}

BackendSummary BesselLegendreSolver::Run(const BesselLegendreCondition& cond, const Eigen::VectorXd& x0,
                                         Eigen::VectorXd* x) const {
  if (o_.backend == Backend::kIpopt) return IpoptBackend(o_.ipopt).Solve(cond.lmi(), x0, x);
  if (!cond.lmi().maximizes_margin()) return SolveConvexProblem(cond.lmi(), x0, o_, x);
  // A certificate, not the largest margin, is the goal: the solve ends at the first centred
  // point whose Jacobi-scaled blocks (what CheckBesselLegendre tests) are below −accept
  // (10 eps_scaled, 1e-6 by default: `check --min-margin 1e-6` passes; the Jacobi-scaled
  // eigenvalues are invariant under the diagonal balancing, so the original coordinates see
  // the same up to round-off), or as soon as the gap bound proves the piece infeasible. A solve
  // that runs to the end is re-weighted only while its Jacobi-scaled margin is below
  // 2 eps_scaled: short pieces near τ = 0 are thin (R grows like 1/τ, the Ω blocks of P like
  // 1/τ²) and their best scaled margin is of that order, which more solves would not change.
  const double accept = 10.0 * o_.certificate.eps_scaled, enough = 2.0 * o_.certificate.eps_scaled;
  BarrierOptions bo = o_.barrier;
  bo.stop_when_infeasible = true;
  const LmiProblem& lmi = cond.lmi();
  bo.accept = [&lmi, accept](const Eigen::VectorXd& xa) {
    if (!(lmi.Margin(xa) > 0.0)) return false;
    std::vector<Eigen::VectorXd> w;
    return JacobiWorst(lmi, xa, &w) < -accept;
  };
  // A margin at round-off level (a piece exactly at its limit) is not worth re-weighting.
  return SolveConvexProblem(lmi, x0, o_, x, &bo, enough, 1e-9);
}

BesselLegendrePiece BesselLegendreSolver::Finish(const BesselLegendreCondition& cond, const Eigen::VectorXd& x,
                                                 const BackendSummary& bs, double gamma) const {
  BesselLegendrePiece r;
  r.lo = cond.spec().tau_lo;
  r.hi = cond.spec().tau_hi;
  r.summary = SummaryOfSolve(bs, "bessel_legendre");
  if (!x.allFinite()) {
    r.message = "the solve returned a non-finite point";
    return r;
  }
  r.valid = true;
  r.scaled = cond.AsPoint(x);
  r.gamma = std::isfinite(gamma) ? gamma : r.scaled.gamma;
  const int blocks = o_.order + 1;
  const Eigen::VectorXd Ti = Repeat(sc_.state.cwiseInverse(), blocks);
  // P̃ = blkdiag(T) P blkdiag(T) (ξ's blocks are all states), S̃ = T S T, R̃ = T R T.
  r.P = Sym(Ti.asDiagonal() * r.scaled.P * Ti.asDiagonal());
  r.S = Sym(sc_.FormToOriginal(r.scaled.S));
  r.R = Sym(sc_.FormToOriginal(r.scaled.R));
  r.margin.raw = cond.lmi().Margin(x);
  const double scale = cond.lmi().BlockScale(x);
  r.margin.relative = scale > 0.0 ? r.margin.raw / scale : r.margin.raw;
  MatrixMap m;
  m[BesselLegendreMatrixName(0, "P")] = r.P;
  m[BesselLegendreMatrixName(0, "S")] = r.S;
  m[BesselLegendreMatrixName(0, "R")] = r.R;
  const double g = plant_.IsPureStability() ? 1.0 : r.gamma;
  const CertificateReport rep = CheckBesselLegendre(plant_, K_, g, o_.order, {r.lo, r.hi}, m, o_.certificate);
  r.certified = rep.certified;
  r.message = rep.message;
  if (!r.certified && std::isfinite(r.margin.raw) && r.margin.raw <= 0.0)
    r.message = "margin " + std::to_string(r.margin.raw) + " <= 0 (infeasible); " + rep.message;
  return r;
}

BesselLegendrePiece BesselLegendreSolver::MaxMargin(double lo, double hi, double gamma,
                                                    const BesselLegendrePiece* warm) const {
  const auto t0 = Clock::now();
  BesselLegendreSpec spec = Spec(lo, hi);
  const bool pure = plant_.IsPureStability();
  spec.gamma = pure ? 1.0 : gamma;
  spec.gamma_ref = spec.gamma;
  const BesselLegendreCondition cond(sp_, spec);
  const BesselLegendrePoint start = warm && warm->valid ? warm->scaled : cond.DefaultStart();
  Eigen::VectorXd x;
  const BackendSummary bs = Run(cond, cond.StartVector(start), &x);
  BesselLegendrePiece r = Finish(cond, x, bs, spec.gamma);
  r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

BesselLegendrePiece BesselLegendreSolver::MinGamma(double lo, double hi, double gamma_start) const {
  const auto t0 = Clock::now();
  if (plant_.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  double gamma = gamma_start > 0.0 ? gamma_start : 10.0;
  DesignSummary total;
  // Phase 1: a feasible point (positive margin) at some γ.
  BesselLegendrePiece p1;
  for (int k = 0; k < 6; ++k) {
    p1 = MaxMargin(lo, hi, gamma, k > 0 && p1.valid ? &p1 : nullptr);
    total.Accumulate(p1.summary);
    if (p1.valid && p1.margin.raw > 0.0) break;
    gamma *= 10.0;
  }
  if (!(p1.valid && p1.margin.raw > 0.0)) {
    p1.summary.solves = total.solves;
    p1.summary.newton_steps = total.newton_steps;
    p1.summary.ipopt_iterations = total.ipopt_iterations;
    p1.message = "no gamma up to " + std::to_string(gamma / 10.0) + " gives a positive margin; " + p1.message;
    p1.gamma = kNaN;
    return p1;
  }
  // Phase 2: min γ² from the feasible point (a point on the margin floor, certified elsewhere).
  BesselLegendrePiece last = p1;
  double ref = gamma;
  const double t_min = std::min(o_.min_gamma_margin, 1e-3 * p1.margin.raw);
  for (int pass = 0; pass < 1; ++pass) {
    BesselLegendreSpec spec = Spec(lo, hi);
    spec.min_gamma = true;
    spec.gamma_ref = ref;
    spec.min_gamma_margin = t_min;
    const BesselLegendreCondition cond(sp_, spec);
    BesselLegendrePoint s = last.scaled;
    // The balanced point is in units of the previous γ_ref: the disturbance row scales with
    // 1/γ_ref, which leaves P, S, R unchanged; γ² is the variable.
    s.gamma = last.gamma;
    Eigen::VectorXd x;
    const BackendSummary bs = Run(cond, cond.StartVector(s), &x);
    BesselLegendrePiece c = Finish(cond, x, bs, kNaN);
    total.Accumulate(c.summary);
    // A min-mode point is usable when its blocks keep a positive margin.
    if (!(c.valid && std::isfinite(c.gamma) && c.gamma > 0.0 && c.gamma <= last.gamma * (1.0 + 1e-9))) break;
    const bool settled = std::abs(c.gamma - ref) < 1e-3 * ref;
    last = c;
    ref = c.gamma;
    if (settled) break;
  }
  last.summary.solves = total.solves;
  last.summary.newton_steps = total.newton_steps;
  last.summary.ipopt_iterations = total.ipopt_iterations;
  last.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return last;
}

DesignResult BesselLegendreSolver::Assemble(const std::vector<BesselLegendrePiece>& pieces, double gamma) const {
  DesignResult r;
  r.method = Method::kBesselLegendre;
  r.order = o_.order;
  r.K = K_;
  r.gamma = plant_.IsPureStability() ? gamma : gamma;
  if (pieces.empty()) {
    r.certificate_message = "no piece";
    return r;
  }
  r.tau_bar_s = pieces.back().hi;
  r.breakpoints_s.push_back(pieces.front().lo);
  bool all_valid = true;
  double raw = kInf, rel = kInf;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const BesselLegendrePiece& p = pieces[i];
    if (i > 0 && p.lo != pieces[i - 1].hi) throw std::invalid_argument("Bessel-Legendre: pieces must be contiguous");
    r.breakpoints_s.push_back(p.hi);
    all_valid = all_valid && p.valid;
    if (!p.valid) continue;
    const int k = static_cast<int>(i);
    r.certificate[BesselLegendreMatrixName(k, "P")] = p.P;
    r.certificate[BesselLegendreMatrixName(k, "S")] = p.S;
    r.certificate[BesselLegendreMatrixName(k, "R")] = p.R;
    raw = std::min(raw, p.margin.raw);
    rel = std::min(rel, p.margin.relative);
  }
  // The returned solve's status: that of the worst piece.
  size_t worst = 0;
  for (size_t i = 1; i < pieces.size(); ++i)
    if (!(pieces[i].margin.relative >= pieces[worst].margin.relative)) worst = i;
  r.summary = pieces[worst].summary;
  r.summary.solves = r.summary.newton_steps = r.summary.ipopt_iterations = 0;
  AccumulatePieces(pieces, &r.summary);
  r.margin.raw = all_valid ? raw : kNaN;
  r.margin.relative = all_valid ? rel : kNaN;
  if (!all_valid) {
    r.certificate_message = "a piece has no point: " + pieces[worst].message;
    return r;
  }
  const double g = plant_.IsPureStability() ? 1.0 : gamma;
  const CertificateReport rep = CheckBesselLegendre(plant_, K_, g, o_.order, r.breakpoints_s, r.certificate, o_.certificate);
  r.checks = rep.checks;
  r.certified = rep.certified;
  r.certificate_message = rep.message;
  return r;
}

DesignResult AnalyzeBesselLegendre(const Plant& plant, const MatrixXd& K, double gamma, double tau_bar_s,
                                   const DesignOptions& o) {
  const auto t0 = Clock::now();
  CheckArgs(plant, K, o);
  CheckTau(tau_bar_s);
  if (!plant.IsPureStability() && (!(gamma > 0.0) || !std::isfinite(gamma)))
    throw std::invalid_argument("gamma must be > 0 and finite");
  const BesselLegendreSolver solver(plant, K, o);
  // A short [0, τ̄] is thin (R grows like 1/τ̄, see bessel_legendre_search.cc) and may fail where
  // a longer piece certifies; the longer piece's matrices also certify [0, τ̄] (Φ is convex in τ:
  // affine plus τ² FᵀRF, R ≻ 0). So one piece [0, f τ̄], f = 3, 9, 27, … up to 2/ρ (ρ the
  // largest mode magnitude of A + B2K: the thinness is in τ̄ ρ), its matrices re-checked on
  // [0, τ̄]. Tried before halving when τ̄ ρ < 0.05, after it otherwise.
  const double rho = (plant.A + plant.B2 * K).eigenvalues().cwiseAbs().maxCoeff();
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
    for (; !done;) {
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
  return r;
}

DesignResult AnalyzeBesselLegendreMinGamma(const Plant& plant, const MatrixXd& K, double tau_bar_s,
                                           const DesignOptions& o, double gamma_start, double relative_tolerance) {
  const auto t0 = Clock::now();
  CheckArgs(plant, K, o);
  CheckTau(tau_bar_s);
  if (plant.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  if (!(gamma_start >= 0.0) || !std::isfinite(gamma_start)) throw std::invalid_argument("gamma_start must be >= 0");
  if (!(relative_tolerance > 0.0) || !std::isfinite(relative_tolerance))
    throw std::invalid_argument("relative_tolerance must be > 0");
  const BesselLegendreSolver solver(plant, K, o);
  DesignSummary spent;
  // 1. One piece, min γ² (one barrier solve after a feasible one): an upper estimate, since
  //    pieces only lower it. Its point is on the margin floor; certified below by max margin.
  const BesselLegendrePiece one = solver.MinGamma(0.0, tau_bar_s, gamma_start);
  spent.Accumulate(one.summary);
  if (!(one.valid && std::isfinite(one.gamma) && one.gamma > 0.0)) {
    DesignResult r = solver.Assemble({one}, kNaN);
    r.summary.Accumulate(spent);
    r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.certificate_message = "no feasible gamma: " + one.message;
    return r;
  }
  // 2. A bisection on γ over the certified covers of [0, τ̄] (AnalyzeBesselLegendre: equal pieces,
  //    or automatic halving): between gamma_start (a lower bound when it is the true norm, which
  //    no certificate can beat) and the first γ that certifies above the single-piece minimum.
  auto analyze = [&](double g) {
    DesignResult r = AnalyzeBesselLegendre(plant, K, g, tau_bar_s, o);
    spent.Accumulate(r.summary);
    return r;
  };
  DesignResult best;
  bool have = false;
  double hi = one.gamma;
  for (double up : {1e-4, 1e-3, 1e-2, 0.1, 1.0}) {
    best = analyze(hi * (1.0 + up));
    if (best.certified) {
      hi = best.gamma;
      have = true;
      break;
    }
  }
  if (!have) {
    best.summary.Accumulate(spent);
    best.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return best;
  }
  double lo = gamma_start > 0.0 && gamma_start < hi ? gamma_start : one.gamma / 1.2;
  const bool pieces_help = o.pieces != 1;
  for (int it = 0; pieces_help && it < 30 && hi > lo * (1.0 + relative_tolerance); ++it) {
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
  return r;
}

}  // namespace tausynth::synth
