#include "backends/bilinear_alternation.h"

#include "backends/barrier_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace tausynth::synth {

bool AlternationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  std::string sub;
  if (!barrier.IsValid(&sub)) return fail("barrier." + sub);
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (!(margin_tolerance > 0.0) || !std::isfinite(margin_tolerance)) return fail("margin_tolerance must be > 0");
  if (!(objective_tolerance > 0.0) || !std::isfinite(objective_tolerance)) return fail("objective_tolerance must be > 0");
  if (!(step_gap_tolerance > 0.0) || !std::isfinite(step_gap_tolerance)) return fail("step_gap_tolerance must be > 0");
  if (!(warm_backoff > 0.0) || !std::isfinite(warm_backoff)) return fail("warm_backoff must be > 0");
  return true;
}

BilinearAlternation::BilinearAlternation(AlternationOptions options, BackendSettings convex)
    : options_(std::move(options)), convex_(std::move(convex)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("AlternationOptions: " + why);
}

BackendSummary BilinearAlternation::Solve(const LmiProblem& lmi, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                                          const SolveRequest& request) const {
  const auto t0 = std::chrono::steady_clock::now();
  if (x == nullptr) throw std::invalid_argument("alternation backend: x is null");
  if (!lmi.finalized()) throw std::invalid_argument("alternation backend: LmiProblem not finalized");
  if (!lmi.has_alternation_groups()) throw std::invalid_argument("alternation backend: the problem has no alternation groups");
  if (x0.size() != lmi.variables().size()) throw std::invalid_argument("alternation backend: x0 size");
  const int nv = lmi.variables().size();
  std::vector<bool> fixed[2] = {std::vector<bool>(nv, false), std::vector<bool>(nv, false)};
  for (int h = 0; h < 2; ++h)
    for (const MatrixVariable& v : lmi.alternation_group(h))
      for (int i = 0; i < v.size; ++i) fixed[h][v.offset + i] = true;

  const bool minm = !lmi.maximizes_margin();
  const double tol = minm ? options_.objective_tolerance : options_.margin_tolerance;
  // The intermediate steps need not be solved to the final accuracy: each is a start of the next.
  BarrierOptions coarse = options_.barrier;
  coarse.gap_tolerance = std::max(coarse.gap_tolerance, options_.step_gap_tolerance);

  BackendSummary sum;
  sum.backend = convex_.backend;
  sum.solver = "alternation";
  *x = x0;
  Eigen::VectorXd cur = x0, best;
  double best_objective = std::numeric_limits<double>::infinity(), first = 0.0;
  bool ok = false, out_of_time = false;
  for (int round = 0; round < options_.max_rounds; ++round) {
    const double before = ok ? best_objective : std::numeric_limits<double>::infinity();
    for (int step = 0; step < 2; ++step) {
      // After the first step the start is the previous optimum: resume the central path near it
      // (a small backoff of the margin, the barrier weight fitted to the point).
      BarrierOptions os = coarse;
      if (round > 0 || step > 0) {
        os.start_backoff = options_.warm_backoff;
        os.fit_initial_weight = true;
      }
      // Each step must be solved well inside the improvement the stopping test looks for.
      if (ok)
        os.gap_tolerance = std::max(options_.barrier.gap_tolerance,
                                    std::min(coarse.gap_tolerance, 0.1 * tol * std::abs(best_objective)));
      if (request.stop.StopRequested()) {
        out_of_time = true;
        round = options_.max_rounds;
        break;
      }
      SolveRequest half;
      half.fixed = &fixed[step];
      half.stop = request.stop;
      half.progress = request.progress;
      Eigen::VectorXd xn;
      BackendSettings step_settings = convex_;
      step_settings.barrier = os;
      // An SDP library's half-steps: the same gap tolerance (its feasibility tolerance stays).
      step_settings.sdp.gap_tolerance = std::max(convex_.sdp.gap_tolerance, os.gap_tolerance);
      const BackendSummary bs = MakeConvexBackend(step_settings)->Solve(lmi, cur, &xn, half);
      if (bs.termination == SolveTermination::kTimeLimit || bs.termination == SolveTermination::kUserStop)
        out_of_time = true;
      sum.iterations += bs.iterations;
      sum.convex_solves += 1;
      if (bs.termination == SolveTermination::kLocallyInfeasible ||
          bs.termination == SolveTermination::kNumericalFailure || !xn.allFinite()) {
        if (!ok) {
          sum.termination = bs.termination;
          sum.message = "alternation: first step: " + bs.message;
        } else {
          round = options_.max_rounds;  // keep the best point so far
        }
        break;
      }
      const double obj = minm ? bs.objective : -lmi.Margin(xn);
      if (!ok || obj <= best_objective) {
        best = xn;
        best_objective = obj;
        ok = true;
      }
      cur = best;
    }
    if (!ok || round >= options_.max_rounds) break;
    // Relative to the objective itself: near the edge of feasibility the margin is orders of
    // magnitude below 1 and still improving by a large fraction each round. The floor (relative
    // to the first round's objective) ends the rounds when t passes through 0.
    if (round == 0) first = std::abs(best_objective);
    if (!(before - best_objective > tol * (std::abs(best_objective) + 1e-3 * first))) break;
  }
  if (ok) {
    *x = best;
    sum.termination = !out_of_time ? SolveTermination::kConverged
                      : request.stop.reason() == StopReason::kCancelled ? SolveTermination::kUserStop
                                                                         : SolveTermination::kTimeLimit;
    sum.message = "alternating " + ToString(convex_.backend) + " (" + std::to_string(sum.convex_solves) + " convex solves" +
                  (out_of_time ? ", time limit)" : ")");
    sum.margin = lmi.Margin(best);
    sum.objective = minm ? lmi.objective().Evaluate(best) : -sum.margin;
  }
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace tausynth::synth
