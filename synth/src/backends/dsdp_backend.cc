// The DSDP backend (sdp_backends.h): the SDP of sdp_form.h by DSDP 5's dual-scaling method.
//
// DSDP solves   (D) max bᵀy  s.t. C − Σ y_i A_i ⪰ 0 (SDP cone), c − Σ y_i a_i ≥ 0 (LP cone),
// the form of sdp_form.h with C = F_0, A_i = −F_i, b = −c (and the LP rows likewise). Its
// matrices are given by their lower triangles packed by rows, entry (i, j), i ≥ j, at
// i(i+1)/2 + j; DSDP keeps pointers to the arrays, which therefore live until DSDPDestroy.
// The monitor (DSDPSetMonitor) runs once per iteration: it counts, reports progress and ends
// the solve on the stop token (DSDP_USER_TERMINATION). DSDP prints nothing without its
// standard monitor.

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>

#include "backends/sdp_backends.h"
#include "backends/sdp_form.h"

#ifdef TAUSYNTH_HAVE_DSDP
extern "C" {
#include <dsdp/dsdp5.h>
}
#endif

namespace tausynth::synth {

#ifdef TAUSYNTH_HAVE_DSDP
namespace {

std::mutex dsdp_turn;

struct DsdpMonitor {
  const SdpOptions* options = nullptr;
  const SolveRequest* request = nullptr;
  int iterations = 0;
  bool stopped = false;
  std::chrono::steady_clock::time_point t0;
};

int Monitor(DSDP dsdp, void* ctx) {
  DsdpMonitor* m = static_cast<DsdpMonitor*>(ctx);
  int its = 0;
  DSDPGetIts(dsdp, &its);
  m->iterations = its;
  if (m->request->progress) {
    double dobj = 0.0;
    DSDPGetDObjective(dsdp, &dobj);
    ProgressEvent ev;
    ev.kind = "iteration";
    ev.detail = "dsdp iteration " + std::to_string(its) + ", objective " + std::to_string(-dobj);
    ev.done = its;
    ev.total = m->options->max_iterations;
    ev.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - m->t0).count();
    m->request->progress(ev);
  }
  if (m->request->stop.StopRequested()) {
    m->stopped = true;
    DSDPSetConvergenceFlag(dsdp, DSDP_USER_TERMINATION);
  }
  return 0;
}

SdpRun RunDsdp(const SdpForm& f, const SdpOptions& options, const SolveRequest& request) {
  const int N = f.num_vars();
  const int nmat = static_cast<int>(f.blocks.size());
  const int nlp = static_cast<int>(f.lp.size());
  // The data, alive until DSDPDestroy: per block, per variable (0 = C) the packed indices and
  // values.
  std::vector<std::vector<std::vector<int>>> ind(nmat, std::vector<std::vector<int>>(N + 1));
  std::vector<std::vector<std::vector<double>>> val(nmat, std::vector<std::vector<double>>(N + 1));
  auto packed = [](const SdpEntry& e) { return e.row * (e.row + 1) / 2 + e.col; };
  for (int k = 0; k < nmat; ++k) {
    const SdpMatrixBlock& b = f.blocks[k];
    for (const SdpEntry& e : b.constant) {
      ind[k][0].push_back(packed(e));
      val[k][0].push_back(e.value);
    }
    for (int i = 0; i < N; ++i)
      for (const SdpEntry& e : b.coef[i]) {
        ind[k][i + 1].push_back(packed(e));
        val[k][i + 1].push_back(-e.value);
      }
  }
  // The LP cone by columns: 0 = c, i + 1 = a_i (rows ascending).
  std::vector<int> lp_ik(N + 2, 0), lp_rows;
  std::vector<double> lp_vals;
  {
    std::vector<std::vector<std::pair<int, double>>> cols(N + 1);
    for (int r = 0; r < nlp; ++r) {
      if (f.lp[r].constant != 0.0) cols[0].push_back({r, f.lp[r].constant});
      for (const auto& [y, v] : f.lp[r].coef)
        if (v != 0.0) cols[y + 1].push_back({r, -v});
    }
    for (int i = 0; i <= N; ++i) {
      for (const auto& [r, v] : cols[i]) {
        lp_rows.push_back(r);
        lp_vals.push_back(v);
      }
      lp_ik[i + 1] = static_cast<int>(lp_rows.size());
    }
  }
  SdpRun run;
  DsdpMonitor mon;
  mon.options = &options;
  mon.request = &request;
  mon.t0 = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(dsdp_turn);
  DSDP dsdp;
  if (DSDPCreate(N, &dsdp) != 0) {
    run.message = "DSDP: DSDPCreate failed";
    return run;
  }
  int err = 0;
  for (int i = 0; i < N; ++i) err |= DSDPSetDualObjective(dsdp, i + 1, -f.c[i]);
  SDPCone sdpcone;
  err |= DSDPCreateSDPCone(dsdp, nmat, &sdpcone);
  for (int k = 0; k < nmat && !err; ++k) {
    err |= SDPConeSetBlockSize(sdpcone, k, f.blocks[k].m);
    for (int i = 0; i <= N; ++i)
      if (!ind[k][i].empty())
        err |= SDPConeSetASparseVecMat(sdpcone, k, i, f.blocks[k].m, 1.0, 0, ind[k][i].data(), val[k][i].data(),
                                       static_cast<int>(ind[k][i].size()));
  }
  if (nlp > 0 && !err) {
    LPCone lpcone;
    err |= DSDPCreateLPCone(dsdp, &lpcone);
    err |= LPConeSetData(lpcone, nlp, lp_ik.data(), lp_rows.data(), lp_vals.data());
  }
  err |= DSDPSetGapTolerance(dsdp, options.gap_tolerance);
  err |= DSDPSetMaxIts(dsdp, options.max_iterations);
  err |= DSDPSetMonitor(dsdp, Monitor, &mon);
  if (!err) err |= DSDPSetup(dsdp);
  if (!err) err |= DSDPSolve(dsdp);
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  DSDPStopReason(dsdp, &reason);
  DSDPGetSolutionType(dsdp, &type);
  int its = 0;
  DSDPGetIts(dsdp, &its);
  run.iterations = its;
  run.y.resize(N);
  DSDPGetY(dsdp, run.y.data(), N);
  // DSDP starts infeasible with S = C − Σ y_i A_i + r I and drives r to 0: an r left positive is
  // its verdict that the LMIs are infeasible. Its y are bounded (DSDPGetYBounds, ±10⁷ by
  // default): a y at that bound is an unbounded problem.
  double r = 0.0, ylo = 0.0, yhi = 0.0;
  DSDPGetR(dsdp, &r);
  DSDPGetYBounds(dsdp, &ylo, &yhi);
  DSDPDestroy(dsdp);
  const double ymax = N > 0 ? run.y.cwiseAbs().maxCoeff() : 0.0;
  if (!mon.stopped && reason == DSDP_CONVERGED && r > 0.0) type = DSDP_INFEASIBLE;
  if (!mon.stopped && reason == DSDP_CONVERGED && type != DSDP_INFEASIBLE && ymax >= 0.5 * std::min(-ylo, yhi))
    type = DSDP_UNBOUNDED;
  if (mon.stopped || reason == DSDP_USER_TERMINATION) {
    run.outcome = SdpOutcome::kStopped;
    run.message = "DSDP: stopped by the stop token";
  } else if (type == DSDP_UNBOUNDED) {
    run.outcome = SdpOutcome::kUnbounded;
    run.message = "DSDP: (D) unbounded (the LMI problem is unbounded)";
  } else if (type == DSDP_INFEASIBLE) {
    run.outcome = SdpOutcome::kInfeasible;
    run.message = "DSDP: (D) infeasible (the LMIs are infeasible)";
  } else if (err) {
    run.outcome = SdpOutcome::kFailed;
    run.message = "DSDP: error code " + std::to_string(err);
  } else if (reason == DSDP_CONVERGED) {
    run.outcome = type == DSDP_PDFEASIBLE ? SdpOutcome::kOptimal : SdpOutcome::kNearOptimal;
    run.message = type == DSDP_PDFEASIBLE ? "solved" : "DSDP: converged, feasibility of (P) unknown";
  } else if (reason == DSDP_SMALL_STEPS && type == DSDP_PDFEASIBLE && !(r > 0.0)) {
    // Short steps at a feasible point (r = 0, both sides feasible): short of the gap tolerance.
    run.outcome = SdpOutcome::kNearOptimal;
    run.message = "DSDP: short steps at a feasible point (gap tolerance not reached)";
  } else if (reason == DSDP_MAX_IT) {
    run.outcome = SdpOutcome::kIterationLimit;
    run.message = "DSDP: iteration limit";
  } else {
    run.outcome = SdpOutcome::kFailed;
    run.message = "DSDP: stop reason " + std::to_string(static_cast<int>(reason));
  }
  return run;
}

}  // namespace
#endif

DsdpBackend::DsdpBackend(SdpOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("SdpOptions: " + why);
#ifndef TAUSYNTH_HAVE_DSDP
  throw std::invalid_argument("backend dsdp: this build has no DSDP (install libdsdp-dev and configure again)");
#endif
}

BackendSummary DsdpBackend::Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                                  const SolveRequest& request) const {
#ifdef TAUSYNTH_HAVE_DSDP
  return SolveWithSdpLibrary(problem, x0, x, request, Backend::kDsdp, options_, RunDsdp);
#else
  (void)problem, (void)x0, (void)x, (void)request;
  throw std::invalid_argument("backend dsdp: this build has no DSDP");
#endif
}

}  // namespace tausynth::synth
