#pragma once
// Convex backends that hand the LMIs to an SDP library from Debian: the problem as a block SDP
// (sdp_form.h: the barrier backend's problem and semantics) solved by a primal–dual
// interior-point method to its global optimum. Each library is an optional dependency found by
// CMake (TAUSYNTH_HAVE_CSDP, _DSDP, _SDPA); without it the backend's constructor throws
// std::invalid_argument naming the missing package.
//
//  - CsdpBackend: CSDP 6 (libsdp-dev, easy_sdp). CSDP takes its parameters from initparams and
//    polls user_exit once per iteration, both through libsdp.so's PLT: this library defines
//    both (csdp_backend.cc), so the parameters are the options (and CSDP prints nothing), and the
//    stop token is checked in every iteration.
//  - DsdpBackend: DSDP 5 (libdsdp-dev). Its monitor runs once per iteration and checks the stop
//    token (DSDP_USER_TERMINATION).
//  - SdpaBackend: SDPA 7 (libsdpa-dev, SDPA::solve). SDPA has no per-iteration hook: the stop
//    token is checked before and after the solve only (capability `interruptible` false), and a
//    solve runs to its iteration limit or convergence.
//
// Capabilities: margin weights and fixed variables (both are part of the SDP's data); no
// accept/stop_when_infeasible (no access to the iterate inside the library); affine blocks only.
// Every solve returns the point the library ended at with its margin entry the margin its
// blocks have there (SdpPoint), and the library's status as a SolveTermination; each library
// is called by one thread at a time (a mutex per library: they keep global state).

#include "backends/lmi_backend.h"

namespace tausynth::synth {

class CsdpBackend final : public LmiBackend {
 public:
  explicit CsdpBackend(SdpOptions options = {});
  Backend kind() const override { return Backend::kCsdp; }
  BackendCapabilities capabilities() const override { return {false, true, true, false}; }
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                       const SolveRequest& request = {}) const override;

 private:
  SdpOptions options_;
};

class DsdpBackend final : public LmiBackend {
 public:
  explicit DsdpBackend(SdpOptions options = {});
  Backend kind() const override { return Backend::kDsdp; }
  BackendCapabilities capabilities() const override { return {false, true, true, false}; }
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                       const SolveRequest& request = {}) const override;

 private:
  SdpOptions options_;
};

class SdpaBackend final : public LmiBackend {
 public:
  explicit SdpaBackend(SdpOptions options = {});
  Backend kind() const override { return Backend::kSdpa; }
  BackendCapabilities capabilities() const override { return {false, true, true, false, false}; }
  BackendSummary Solve(const LmiProblem& problem, const Eigen::VectorXd& x0, Eigen::VectorXd* x,
                       const SolveRequest& request = {}) const override;

 private:
  SdpOptions options_;
};

}  // namespace tausynth::synth
