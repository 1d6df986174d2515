// The CSDP backend (sdp_backends.h): the SDP of sdp_form.h by CSDP's easy_sdp.
//
// CSDP solves   max tr(C X)  s.t. tr(A_i X) = a_i, X ⪰ 0,   and its dual
//               min aᵀy      s.t. Σ y_i A_i − C ⪰ 0,
// the form of sdp_form.h with A_i = F_i, C = −F_0, a = c. Its return codes: 0 solved; 1 its
// primal infeasible (our problem unbounded); 2 its dual infeasible (our LMIs infeasible); 3
// partial success; 4 iteration limit; 5–9 numerical trouble (stuck at an edge, lack of
// progress, singular X, Z or Schur matrix, NaN).
//
// easy_sdp takes its parameters from initparams (which would read param.csdp from the working
// directory and print every iteration to stdout) and calls user_exit once per iteration. Both
// are global functions of libsdp.so called through its PLT, so the definitions below take their
// place (ELF symbol interposition): initparams sets the options of the running solve and
// printlevel 0, user_exit counts iterations, reports progress and stops on the token. A
// thread-local pointer carries the running solve to them.

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "backends/sdp_backends.h"
#include "backends/sdp_form.h"

#ifdef TAUSYNTH_HAVE_CSDP
#include <csdp/declarations.h>
#endif

namespace tausynth::synth {

#ifdef TAUSYNTH_HAVE_CSDP
namespace {

struct CsdpContext {
  const SdpOptions* options = nullptr;
  const SolveRequest* request = nullptr;
  int iterations = 0;
  bool stopped = false;
  bool hooked = false;  // initparams ran (the hooks are in place)
  std::chrono::steady_clock::time_point t0;
};
thread_local CsdpContext* current = nullptr;
std::mutex csdp_turn;

template <class T>
T* Alloc(size_t n) {
  T* p = static_cast<T*>(std::calloc(n, sizeof(T)));
  if (!p) throw std::bad_alloc();
  return p;
}

SdpRun RunCsdp(const SdpForm& f, const SdpOptions& options, const SolveRequest& request) {
  const int N = f.num_vars();
  const int nmat = static_cast<int>(f.blocks.size());
  const int nlp = static_cast<int>(f.lp.size());
  const int nblocks = nmat + (nlp > 0 ? 1 : 0);
  int n = nlp;
  for (const SdpMatrixBlock& b : f.blocks) n += b.m;

  struct blockmatrix C;
  C.nblocks = nblocks;
  C.blocks = Alloc<struct blockrec>(nblocks + 1);
  for (int k = 0; k < nmat; ++k) {
    const SdpMatrixBlock& b = f.blocks[k];
    struct blockrec& r = C.blocks[k + 1];
    r.blockcategory = MATRIX;
    r.blocksize = b.m;
    r.data.mat = Alloc<double>(static_cast<size_t>(b.m) * b.m);
    for (const SdpEntry& e : b.constant) {
      r.data.mat[ijtok(e.row + 1, e.col + 1, b.m)] = -e.value;
      r.data.mat[ijtok(e.col + 1, e.row + 1, b.m)] = -e.value;
    }
  }
  // The LP rows of each variable: (row, coefficient).
  std::vector<std::vector<std::pair<int, double>>> lp_of(N);
  if (nlp > 0) {
    struct blockrec& r = C.blocks[nblocks];
    r.blockcategory = DIAG;
    r.blocksize = nlp;
    r.data.vec = Alloc<double>(nlp + 1);
    for (int i = 0; i < nlp; ++i) {
      r.data.vec[i + 1] = -f.lp[i].constant;
      for (const auto& [y, v] : f.lp[i].coef)
        if (v != 0.0) lp_of[y].push_back({i, v});
    }
  }
  double* a = Alloc<double>(N + 1);
  for (int i = 0; i < N; ++i) a[i + 1] = f.c[i];
  struct constraintmatrix* constraints = Alloc<struct constraintmatrix>(N + 1);
  for (int i = 0; i < N; ++i) {
    struct sparseblock** tail = &constraints[i + 1].blocks;
    auto add_block = [&](int blocknum, int blocksize, int count) {
      struct sparseblock* p = Alloc<struct sparseblock>(1);
      p->blocknum = blocknum;
      p->blocksize = blocksize;
      p->constraintnum = i + 1;
      p->numentries = count;
      p->issparse = 1;
      p->entries = Alloc<double>(count + 1);
      p->iindices = Alloc<int>(count + 1);
      p->jindices = Alloc<int>(count + 1);
      *tail = p;
      tail = &p->next;
      return p;
    };
    for (int k = 0; k < nmat; ++k) {
      const std::vector<SdpEntry>& es = f.blocks[k].coef[i];
      if (es.empty()) continue;
      struct sparseblock* p = add_block(k + 1, f.blocks[k].m, static_cast<int>(es.size()));
      for (size_t e = 0; e < es.size(); ++e) {  // CSDP takes the upper triangle, 1-based
        p->iindices[e + 1] = es[e].col + 1;
        p->jindices[e + 1] = es[e].row + 1;
        p->entries[e + 1] = es[e].value;
      }
    }
    if (!lp_of[i].empty()) {
      struct sparseblock* p = add_block(nblocks, nlp, static_cast<int>(lp_of[i].size()));
      for (size_t e = 0; e < lp_of[i].size(); ++e) {
        p->iindices[e + 1] = lp_of[i][e].first + 1;
        p->jindices[e + 1] = lp_of[i][e].first + 1;
        p->entries[e + 1] = lp_of[i][e].second;
      }
    }
  }

  CsdpContext ctx;
  ctx.options = &options;
  ctx.request = &request;
  ctx.t0 = std::chrono::steady_clock::now();
  struct blockmatrix X, Z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  int ret;
  {
    std::lock_guard<std::mutex> lock(csdp_turn);
    current = &ctx;
    // easy_sdp starts from the point initsoln allocates (its default interior point).
    initsoln(n, N, C, a, constraints, &X, &y, &Z);
    ret = easy_sdp(n, N, C, a, constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
    current = nullptr;
  }
  SdpRun run;
  run.iterations = ctx.iterations;
  run.y.resize(N);
  for (int i = 0; i < N; ++i) run.y[i] = y[i + 1];
  free_prob(n, N, C, a, constraints, X, y, Z);
  static const char* const what[] = {"solved",
                                     "CSDP: primal infeasible (the LMI problem is unbounded)",
                                     "CSDP: dual infeasible (the LMIs are infeasible)",
                                     "CSDP: partial success (full accuracy not reached)",
                                     "CSDP: iteration limit",
                                     "CSDP: stuck at the edge of primal feasibility",
                                     "CSDP: stuck at the edge of dual feasibility",
                                     "CSDP: lack of progress",
                                     "CSDP: X, Z or O singular",
                                     "CSDP: NaN or Inf detected"};
  run.message = ret >= 0 && ret <= 9 ? what[ret] : "CSDP: return code " + std::to_string(ret);
  // The library's own initparams ran: its defaults and its output, not the options.
  if (!ctx.hooked) run.message += " (CSDP's own parameters: the initparams interposition failed)";
  if (ctx.stopped) {
    run.outcome = SdpOutcome::kStopped;
    run.message = "CSDP: stopped by the stop token";
    return run;
  }
  switch (ret) {
    case 0: run.outcome = SdpOutcome::kOptimal; break;
    case 1: run.outcome = SdpOutcome::kUnbounded; break;
    case 2: run.outcome = SdpOutcome::kInfeasible; break;
    case 3: run.outcome = SdpOutcome::kNearOptimal; break;
    case 4: run.outcome = SdpOutcome::kIterationLimit; break;
    default: run.outcome = SdpOutcome::kFailed; break;
  }
  return run;
}

}  // namespace
#endif

CsdpBackend::CsdpBackend(SdpOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("SdpOptions: " + why);
#ifndef TAUSYNTH_HAVE_CSDP
  throw std::invalid_argument("backend csdp: this build has no CSDP (install libsdp-dev and configure again)");
#endif
}

BackendSummary CsdpBackend::Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                                  const SolveRequest& request) const {
#ifdef TAUSYNTH_HAVE_CSDP
  return SolveWithSdpLibrary(problem, x0, x, request, Backend::kCsdp, options_, RunCsdp);
#else
  (void)problem, (void)x0, (void)x, (void)request;
  throw std::invalid_argument("backend csdp: this build has no CSDP");
#endif
}

}  // namespace tausynth::synth

#ifdef TAUSYNTH_HAVE_CSDP
// CSDP's parameters (its defaults, as CSDP 6 documents them, then the options of the running
// solve) and silence. Called by easy_sdp.
extern "C" void initparams(struct paramstruc* params, int* pprintlevel) {
  params->axtol = 1.0e-8;
  params->atytol = 1.0e-8;
  params->objtol = 1.0e-8;
  params->pinftol = 1.0e8;
  params->dinftol = 1.0e8;
  params->maxiter = 100;
  params->minstepfrac = 0.90;
  params->maxstepfrac = 0.97;
  params->minstepp = 1.0e-8;
  params->minstepd = 1.0e-8;
  params->usexzgap = 1;
  params->tweakgap = 0;
  params->affine = 0;
  params->perturbobj = 1;
  params->fastmode = 0;
  *pprintlevel = 0;
  using tausynth::synth::current;
  if (current) {
    current->hooked = true;
    params->axtol = current->options->feasibility_tolerance;
    params->atytol = current->options->feasibility_tolerance;
    params->objtol = current->options->gap_tolerance;
    params->maxiter = current->options->max_iterations;
  }
}

// Once per iteration of CSDP's sdp(): a positive value ends the solve.
extern "C" int user_exit(int, int, struct blockmatrix, double*, double dobj, double pobj, double, struct constraintmatrix*,
                         struct blockmatrix, double*, struct blockmatrix, struct paramstruc) {
  using tausynth::synth::current;
  if (!current) return 0;
  ++current->iterations;
  const tausynth::synth::SolveRequest& r = *current->request;
  if (r.progress) {
    tausynth::synth::ProgressEvent ev;
    ev.kind = "iteration";
    ev.detail = "csdp iteration " + std::to_string(current->iterations) + ", objective " + std::to_string(dobj) +
                " (bound " + std::to_string(pobj) + ")";
    ev.done = current->iterations;
    ev.total = current->options->max_iterations;
    ev.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - current->t0).count();
    r.progress(ev);
  }
  if (r.stop.StopRequested()) {
    current->stopped = true;
    return 1;
  }
  return 0;
}
#endif
