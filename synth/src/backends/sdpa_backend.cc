// The SDPA backend (sdp_backends.h): the SDP of sdp_form.h by SDPA 7's primal–dual method.
//
// SDPA solves   (P) min Σ c_k x_k  s.t. X = Σ F_k x_k − F_0 ⪰ 0,  and its dual (D),
// the form of sdp_form.h with x = y and SDPA's F_0 = −F_0 (blocks 1-based, upper-triangle
// entries (i ≤ j) 1-based, the LP rows one LP block). Its phase at the end: pdOPT solved; pdFEAS
// both feasible short of the gap tolerance. SDPA 7 names the phases with "p" for the problem in
// Y and "d" for the one in x (ours), measured on an unbounded and an infeasible LMI problem
// (sdp_backends_test.cc): pINF_dFEAS or dUNBD is the LMI problem unbounded, pFEAS_dINF, pUNBD
// or pdINF the LMIs infeasible.
// SDPA::solve has no per-iteration hook: the stop token is checked before and after the solve
// (BackendCapabilities::interruptible false). setDisplay(nullptr) silences its iteration log;
// its warnings go to std::cout, which is sent nowhere during the solve (under the mutex, so
// only std::cout output of other threads in that time is lost; tausynth prints with stdio).
// One thread.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <streambuf>

#include "backends/sdp_backends.h"
#include "backends/sdp_form.h"

#ifdef TAUSYNTH_HAVE_SDPA
#include <sdpa_call.h>
#endif

namespace tausynth::synth {

#ifdef TAUSYNTH_HAVE_SDPA
namespace {

std::mutex sdpa_turn;

// A stream buffer that discards everything.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// std::cout discarded for the scope's lifetime.
class SilentCout {
 public:
  SilentCout() : old_(std::cout.rdbuf(&null_)) {}
  ~SilentCout() { std::cout.rdbuf(old_); }

 private:
  NullBuffer null_;
  std::streambuf* old_;
};

SdpRun RunSdpa(const SdpForm& f, const SdpOptions& options, const SolveRequest&) {
  const int N = f.num_vars();
  const int nmat = static_cast<int>(f.blocks.size());
  const int nlp = static_cast<int>(f.lp.size());
  std::lock_guard<std::mutex> lock(sdpa_turn);
  const SilentCout silent;
  SDPA sdpa;
  sdpa.setDisplay(nullptr);
  sdpa.setResultFile(nullptr);
  sdpa.setParameterType(SDPA::PARAMETER_DEFAULT);
  sdpa.setParameterMaxIteration(options.max_iterations);
  sdpa.setParameterEpsilonStar(options.gap_tolerance);
  sdpa.setParameterEpsilonDash(options.feasibility_tolerance);
  // SDPA's defaults ±1e5 end a solve whose objective passes them as unbounded.
  sdpa.setParameterLowerBound(-1e30);
  sdpa.setParameterUpperBound(1e30);
  sdpa.setNumThreads(1);
  // The initial point λ* I must be of the size of the solution (SDPA's manual): its default 100
  // is too small for the box of an unbounded problem (entries ~10⁴, sdp_form.h).
  double scale = 1.0;
  for (const SdpMatrixBlock& b : f.blocks)
    for (const SdpEntry& e : b.constant) scale = std::max(scale, std::abs(e.value));
  for (const SdpLpRow& r : f.lp) scale = std::max(scale, std::abs(r.constant));
  sdpa.setParameterLambdaStar(std::max(100.0, 10.0 * scale));
  sdpa.inputConstraintNumber(N);
  sdpa.inputBlockNumber(nmat + (nlp > 0 ? 1 : 0));
  for (int k = 0; k < nmat; ++k) {
    sdpa.inputBlockSize(k + 1, f.blocks[k].m);
    sdpa.inputBlockType(k + 1, SDPA::SDP);
  }
  if (nlp > 0) {
    sdpa.inputBlockSize(nmat + 1, nlp);
    sdpa.inputBlockType(nmat + 1, SDPA::LP);
  }
  sdpa.initializeUpperTriangleSpace();
  for (int i = 0; i < N; ++i) sdpa.inputCVec(i + 1, f.c[i]);
  for (int k = 0; k < nmat; ++k) {
    for (const SdpEntry& e : f.blocks[k].constant) sdpa.inputElement(0, k + 1, e.col + 1, e.row + 1, -e.value);
    for (int i = 0; i < N; ++i)
      for (const SdpEntry& e : f.blocks[k].coef[i]) sdpa.inputElement(i + 1, k + 1, e.col + 1, e.row + 1, e.value);
  }
  for (int r = 0; r < nlp; ++r) {
    if (f.lp[r].constant != 0.0) sdpa.inputElement(0, nmat + 1, r + 1, r + 1, -f.lp[r].constant);
    for (const auto& [y, v] : f.lp[r].coef)
      if (v != 0.0) sdpa.inputElement(y + 1, nmat + 1, r + 1, r + 1, v);
  }
  sdpa.initializeUpperTriangle();
  sdpa.initializeSolve();
  sdpa.solve();
  SdpRun run;
  run.iterations = sdpa.getIteration();
  run.y.resize(N);
  const double* xv = sdpa.getResultXVec();
  for (int i = 0; i < N; ++i) run.y[i] = xv ? xv[i] : 0.0;
  char phase[64] = {0};
  sdpa.getPhaseString(phase);
  run.message = std::string("SDPA: ") + phase;
  switch (sdpa.getPhaseValue()) {
    case SDPA::pdOPT:
      run.outcome = SdpOutcome::kOptimal;
      run.message = "solved";
      break;
    case SDPA::pdFEAS: run.outcome = SdpOutcome::kNearOptimal; break;
    case SDPA::pINF_dFEAS:
    case SDPA::dUNBD: run.outcome = SdpOutcome::kUnbounded; break;
    case SDPA::pFEAS_dINF:
    case SDPA::pUNBD:
    case SDPA::pdINF: run.outcome = SdpOutcome::kInfeasible; break;
    default:
      run.outcome = run.iterations >= options.max_iterations ? SdpOutcome::kIterationLimit : SdpOutcome::kFailed;
      break;
  }
  sdpa.terminate();
  return run;
}

}  // namespace
#endif

SdpaBackend::SdpaBackend(SdpOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("SdpOptions: " + why);
#ifndef TAUSYNTH_HAVE_SDPA
  throw std::invalid_argument("backend sdpa: this build has no SDPA (install libsdpa-dev and configure again)");
#endif
}

BackendSummary SdpaBackend::Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                                  const SolveRequest& request) const {
#ifdef TAUSYNTH_HAVE_SDPA
  return SolveWithSdpLibrary(problem, x0, x, request, Backend::kSdpa, options_, RunSdpa);
#else
  (void)problem, (void)x0, (void)x, (void)request;
  throw std::invalid_argument("backend sdpa: this build has no SDPA");
#endif
}

}  // namespace tausynth::synth
