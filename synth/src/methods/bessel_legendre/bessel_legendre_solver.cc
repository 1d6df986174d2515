// The per-piece solves of the Bessel–Legendre hierarchy and their assembly into one certified
// result (bessel_legendre_solver.h).

#include "methods/bessel_legendre/bessel_legendre_solver.h"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "methods/lmi_driver.h"
#include "tausynth/synth/bessel_legendre_certificate.h"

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
}  // namespace

void AccumulatePieces(const std::vector<BesselLegendrePiece>& pieces, DesignSummary* s) {
  for (const auto& p : pieces) s->Accumulate(p.summary);
}

BesselLegendreSolver::BesselLegendreSolver(const Plant& plant, const MatrixXd& K, const DesignOptions& o,
                                           StopToken stop)
    : BesselLegendreSolver(std::vector<ClosedLoop>{{plant, K}}, o, std::move(stop)) {}

BesselLegendreSolver::BesselLegendreSolver(const std::vector<ClosedLoop>& loops, const DesignOptions& o, StopToken stop)
    : loops_(loops), o_(o), stop_(std::move(stop)) {
  if (loops.empty()) throw std::invalid_argument("Bessel-Legendre: no closed loop");
  for (const ClosedLoop& l : loops) {
    CheckArgs(l.plant, l.K, o);
    if (l.plant.n() != loops.front().plant.n() || l.plant.m() != loops.front().plant.m())
      throw std::invalid_argument("Bessel-Legendre: the loops of a set must have one size");
  }
  plant_ = loops.front().plant;
  K_ = loops.front().K;
  // One balancing for every loop: the functional is common, so are its coordinates.
  sc_ = o.balance ? PlantScaling::Balance(plant_) : PlantScaling::Identity(plant_.n(), plant_.m());
  for (const ClosedLoop& l : loops) scaled_.push_back({sc_.ToScaled(l.plant), sc_.GainToScaled(l.K)});
  sp_ = scaled_.front().plant;
  Kt_ = scaled_.front().K;
}

BesselLegendreSpec BesselLegendreSolver::Spec(double lo, double hi) const {
  BesselLegendreSpec s;
  s.order = o_.order;
  s.tau_lo = lo;
  s.tau_hi = hi;
  s.K = Kt_;
  s.min_gamma_margin = o_.min_gamma_margin;
  return s;
}

BackendSummary BesselLegendreSolver::Run(const BesselLegendreCondition& cond, const Eigen::VectorXd& x0,
                                         Eigen::VectorXd* x) const {
  SolveTweaks tw;
  char label[96];
  std::snprintf(label, sizeof label, "piece [%.6g, %.6g] s, order %d", cond.spec().tau_lo, cond.spec().tau_hi, o_.order);
  tw.label = label;
  const LmiProblem& lmi = cond.lmi();
  if (lmi.maximizes_margin()) {
    // A certificate, not the largest margin, is the goal: the solve ends at the first centred
    // point whose Jacobi-scaled blocks (what CheckBesselLegendre tests) are below −accept
    // (10 eps_scaled, 1e-6 by default: `check --min-margin 1e-6` passes; the Jacobi-scaled
    // eigenvalues are invariant under the diagonal balancing, so the original coordinates see
    // the same up to round-off), or as soon as the gap bound proves the piece infeasible. A solve
    // that runs to the end is re-weighted only while its Jacobi-scaled margin is below
    // 2 eps_scaled: short pieces near τ = 0 are thin (R grows like 1/τ, the Ω blocks of P like
    // 1/τ²) and their best scaled margin is of that order, which more solves would not change.
    // (Backends without early acceptance, Ipopt, solve to their own end.)
    const double accept = 10.0 * o_.certificate.eps_scaled;
    tw.stop_when_infeasible = true;
    tw.accept = [&lmi, accept](const Eigen::VectorXd& xa) {
      if (!(lmi.Margin(xa) > 0.0)) return false;
      std::vector<Eigen::VectorXd> w;
      return JacobiWorst(lmi, xa, &w) < -accept;
    };
    tw.enough = 2.0 * o_.certificate.eps_scaled;
    // A margin at round-off level (a piece exactly at its limit) is not worth re-weighting.
    tw.reweight_above = 1e-9;
  }
  return RunSolve(lmi, x0, o_, stop_, x, tw);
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
  const CertificateReport rep = CheckBesselLegendre(loops_, g, o_.order, {r.lo, r.hi}, m, o_.certificate);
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
  const BesselLegendreCondition cond(scaled_, spec);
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
    const BesselLegendreCondition cond(scaled_, spec);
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
  r.method = "bessel_legendre";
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
  const CertificateReport rep = CheckBesselLegendre(loops_, g, o_.order, r.breakpoints_s, r.certificate, o_.certificate);
  r.checks = rep.checks;
  r.certified = rep.certified;
  r.certificate_message = rep.message;
  return r;
}

}  // namespace tausynth::synth
