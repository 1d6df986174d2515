// The block SDP of a convex LmiProblem (sdp_form.h).

#include "backends/sdp_form.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "backends/affine_terms.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

bool SdpForm::EveryVariableConstrained() const {
  std::vector<bool> seen(globals.size(), false);
  for (const SdpMatrixBlock& b : blocks)
    for (size_t i = 0; i < b.coef.size(); ++i)
      if (!b.coef[i].empty()) seen[i] = true;
  for (const SdpLpRow& r : lp)
    for (const auto& [i, v] : r.coef)
      if (v != 0.0) seen[i] = true;
  return std::all_of(seen.begin(), seen.end(), [](bool s) { return s; });
}

SolveTermination StopTermination(const StopToken& stop) {
  return stop.reason() == StopReason::kCancelled ? SolveTermination::kUserStop : SolveTermination::kTimeLimit;
}

void CheckSdpCall(const LmiProblem& lmi, const VectorXd& x0, const VectorXd* x, const SolveRequest& r,
                  const std::string& who) {
  if (!lmi.finalized()) throw std::invalid_argument(who + ": LmiProblem not finalized");
  if (x0.size() != lmi.variables().size()) throw std::invalid_argument(who + ": x0 size");
  if (x == nullptr) throw std::invalid_argument(who + ": x is null");
  if (r.fixed && static_cast<int>(r.fixed->size()) != lmi.variables().size())
    throw std::invalid_argument(who + ": fixed must have one flag per variable");
  if (r.fixed && (*r.fixed)[lmi.margin_variable().offset]) throw std::invalid_argument(who + ": the margin cannot be fixed");
  if (r.accept || r.stop_when_infeasible)
    throw std::invalid_argument(who + ": accept and stop_when_infeasible need the accept capability (the library "
                                      "has no per-iteration access to its iterate)");
  if (r.margin_weights) {
    if (!lmi.maximizes_margin()) throw std::invalid_argument(who + ": margin_weights need max-margin mode");
    if (static_cast<int>(r.margin_weights->size()) != lmi.num_inequalities())
      throw std::invalid_argument(who + ": margin_weights: one vector per inequality");
    for (int k = 0; k < lmi.num_inequalities(); ++k)
      if ((*r.margin_weights)[k].size() != lmi.inequality(k).rows() || !((*r.margin_weights)[k].minCoeff() > 0.0))
        throw std::invalid_argument(who + ": margin_weights[" + std::to_string(k) +
                                    "] must be positive, of the inequality's size");
  }
}

SdpForm BuildSdpForm(const LmiProblem& lmi, const VectorXd& x0, const SolveRequest& r, const std::string& who) {
  const std::vector<bool>* fixed = r.fixed;
  const bool maxm = lmi.maximizes_margin();
  FreeVariableMap ym;
  // (y index or −1, row, col) → value, per block; rows of the lower triangle.
  std::vector<std::map<std::tuple<int, int, int>, double>> acc(lmi.num_inequalities());
  std::vector<int> sizes;
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    const PolyMatrix& G = lmi.inequality(k);
    sizes.push_back(G.rows());
    for (int i = 0; i < G.rows(); ++i)
      for (int j = 0; j <= i; ++j)
        AffineTerms(G(i, j), -1.0, x0, fixed, &ym, who + ": " + lmi.inequality_name(k), [&](int y, double v) {
          if (v != 0.0) acc[k][{y, i, j}] += v;
        });
  }
  SdpForm f;
  // Scalar constraints: g − lower ≥ 0, upper − g ≥ 0.
  for (int i = 0; i < lmi.num_scalar_constraints(); ++i) {
    for (double sign : {1.0, -1.0}) {
      const double bound = sign > 0 ? lmi.scalar_lower(i) : lmi.scalar_upper(i);
      if (!std::isfinite(bound)) continue;
      SdpLpRow row;
      row.constant = -sign * bound;
      std::map<int, double> terms;
      AffineTerms(lmi.scalar_constraint(i), sign, x0, fixed, &ym, who + ": scalar constraint " + lmi.scalar_constraint_name(i),
                  [&](int y, double v) {
                    if (y < 0) {
                      row.constant += v;
                    } else {
                      terms[y] += v;
                    }
                  });
      row.coef.assign(terms.begin(), terms.end());
      f.lp.push_back(std::move(row));
    }
  }
  // Simple bounds of the variables that appear (not t: the barrier's semantics).
  {
    const auto& lo = lmi.variables().lower_bounds();
    const auto& up = lmi.variables().upper_bounds();
    const std::vector<int> present = ym.globals();
    for (int yi = 0; yi < static_cast<int>(present.size()); ++yi)
      for (double sign : {1.0, -1.0}) {
        const double bound = sign > 0 ? lo[present[yi]] : up[present[yi]];
        if (!std::isfinite(bound)) continue;
        SdpLpRow row;
        row.constant = -sign * bound;
        row.coef.push_back({yi, sign});
        f.lp.push_back(std::move(row));
      }
  }
  std::vector<std::pair<int, double>> obj;
  if (maxm) {
    f.ty = ym.Index(lmi.margin_variable().offset);
    obj.push_back({f.ty, -1.0});
    for (int k = 0; k < lmi.num_inequalities(); ++k)
      for (int i = 0; i < sizes[k]; ++i)
        acc[k][{f.ty, i, i}] += r.margin_weights ? -(*r.margin_weights)[k][i] : -1.0;
  } else {
    for (int k = 0; k < lmi.num_inequalities(); ++k)
      for (int i = 0; i < sizes[k]; ++i) acc[k][{-1, i, i}] -= lmi.margin_lower();
    AffineTerms(lmi.objective(), 1.0, x0, fixed, &ym, who + ": the objective", [&](int y, double v) {
      if (y >= 0) obj.push_back({y, v});
    });
  }
  f.globals = ym.globals();
  const int N = f.num_vars();
  f.c = VectorXd::Zero(N);
  for (const auto& [i, v] : obj) f.c[i] += v;
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    SdpMatrixBlock b;
    b.m = sizes[k];
    b.coef.assign(N, {});
    for (const auto& [key, v] : acc[k]) {
      if (v == 0.0) continue;
      const auto [y, i, j] = key;
      (y < 0 ? b.constant : b.coef[y]).push_back({i, j, v});
    }
    f.blocks.push_back(std::move(b));
  }
  // The start: t as the barrier starts it (below every −λ_max(G_k)), for the box's centre.
  f.y0.resize(N);
  for (int i = 0; i < N; ++i) f.y0[i] = x0[f.globals[i]];
  if (maxm) {
    VectorXd x = x0;
    double worst = -kInf;
    for (int k = 0; k < lmi.num_inequalities(); ++k) {
      const double w = r.margin_weights ? (*r.margin_weights)[k].minCoeff() : 1.0;
      worst = std::max(worst, sim::SymmetricEigenvalues(lmi.InequalityValue(k, x)).maxCoeff() / w);
    }
    f.y0[f.ty] = std::isfinite(worst) ? -worst - 0.1 * (1.0 + std::abs(worst)) : 0.0;
  }
  return f;
}

void AddBox(SdpForm* f, double ball_radius_factor) {
  const int N = f->num_vars();
  const double R = ball_radius_factor * (1.0 + f->y0.norm());
  const double half = R / std::sqrt(static_cast<double>(std::max(1, N)));
  for (int i = 0; i < N; ++i) {
    // half − (y_i − y0_i) ≥ 0 and half + (y_i − y0_i) ≥ 0.
    f->lp.push_back({half + f->y0[i], {{i, -1.0}}});
    f->lp.push_back({half - f->y0[i], {{i, 1.0}}});
  }
  f->boxed = true;
}

void SdpPoint(const LmiProblem& lmi, const SdpForm& f, const VectorXd& y, const SolveRequest& r, const VectorXd& x0,
              VectorXd* x, BackendSummary* sum) {
  *x = x0;
  for (int i = 0; i < f.num_vars(); ++i) (*x)[f.globals[i]] = y[i];
  double t = kInf, wmin = r.margin_weights ? kInf : 1.0;
  for (int k = 0; k < lmi.num_inequalities(); ++k) {
    MatrixXd F = -lmi.InequalityValue(k, *x);
    if (r.margin_weights) {
      const VectorXd is = (*r.margin_weights)[k].cwiseSqrt().cwiseInverse();
      F = is.asDiagonal() * F * is.asDiagonal();
      wmin = std::min(wmin, (*r.margin_weights)[k].minCoeff());
    }
    t = std::min(t, sim::SymmetricEigenvalues(F).minCoeff());
  }
  if (r.margin_weights && t > 0.0) t *= wmin;
  if (!std::isfinite(t)) t = -kInf;
  (*x)[lmi.margin_variable().offset] = t;
  sum->margin = t;
  sum->objective = lmi.maximizes_margin() ? -t : lmi.objective().Evaluate(*x);
}

bool SdpOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(gap_tolerance > 0.0) || !std::isfinite(gap_tolerance)) return fail("gap_tolerance must be > 0");
  if (!(feasibility_tolerance > 0.0) || !std::isfinite(feasibility_tolerance))
    return fail("feasibility_tolerance must be > 0");
  return true;
}

BackendSummary SolveWithSdpLibrary(const LmiProblem& lmi, const VectorXd& x0, VectorXd* x, const SolveRequest& r,
                                   Backend kind, const SdpOptions& options, const SdpLibrary& library) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string who = ToString(kind) + " backend";
  CheckSdpCall(lmi, x0, x, r, who);
  BackendSummary sum;
  sum.backend = kind;
  sum.solver = ToString(kind);
  sum.convex_solves = 1;
  SdpForm form = BuildSdpForm(lmi, x0, r, who);
  auto finish = [&](const VectorXd& y) {
    SdpPoint(lmi, form, y.size() == form.num_vars() && y.allFinite() ? y : form.y0, r, x0, x, &sum);
    sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return sum;
  };
  if (r.stop.StopRequested()) {
    sum.termination = StopTermination(r.stop);
    sum.message = "stopped before the solve";
    return finish(form.y0);
  }
  // A variable in no block and no row (only in the objective) leaves the library's Schur system
  // singular: the box bounds it, as the barrier's ball does.
  if (!form.EveryVariableConstrained()) AddBox(&form, BarrierOptions{}.ball_radius_factor);
  SdpRun run = library(form, options, r);
  int iterations = run.iterations;
  if (run.outcome == SdpOutcome::kUnbounded && !form.boxed && !r.stop.StopRequested()) {
    AddBox(&form, BarrierOptions{}.ball_radius_factor);
    run = library(form, options, r);
    iterations += run.iterations;
    run.message += " (unbounded: solved in the box of the barrier's ball)";
  }
  sum.iterations = iterations;
  sum.message = run.message;
  switch (run.outcome) {
    case SdpOutcome::kOptimal: sum.termination = SolveTermination::kConverged; break;
    case SdpOutcome::kNearOptimal: sum.termination = SolveTermination::kAcceptable; break;
    case SdpOutcome::kUnbounded: sum.termination = SolveTermination::kDiverging; break;
    case SdpOutcome::kInfeasible: sum.termination = SolveTermination::kLocallyInfeasible; break;
    case SdpOutcome::kIterationLimit: sum.termination = SolveTermination::kIterationLimit; break;
    case SdpOutcome::kStopped: sum.termination = StopTermination(r.stop); break;
    case SdpOutcome::kFailed: sum.termination = SolveTermination::kNumericalFailure; break;
  }
  // A solve that did not finish while the stop arrived reports the stop.
  if (r.stop.StopRequested() && run.outcome != SdpOutcome::kOptimal && run.outcome != SdpOutcome::kInfeasible) {
    sum.termination = StopTermination(r.stop);
    sum.message += sum.termination == SolveTermination::kUserStop ? "; stopped on request" : "; time limit";
  }
  if (run.outcome == SdpOutcome::kInfeasible) return finish(form.y0);
  return finish(run.y);
}

}  // namespace tausynth::synth
