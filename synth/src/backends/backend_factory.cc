// The backend factory (lmi_backend.h): the user's choice and what the problem needs.

#include <stdexcept>

#include "backends/barrier_backend.h"
#include "backends/bilinear_alternation.h"
#include "backends/ipopt_backend.h"
#include "backends/lmi_backend.h"
#include "backends/sdp_backends.h"

namespace tausynth::synth {
namespace {

bool Affine(const LmiProblem& p) {
  for (int k = 0; k < p.num_inequalities(); ++k)
    if (p.inequality(k).Degree() > 1) return false;
  for (int i = 0; i < p.num_scalar_constraints(); ++i)
    if (p.scalar_constraint(i).Degree() > 1) return false;
  return p.maximizes_margin() || p.objective().Degree() <= 1;
}

}  // namespace

std::unique_ptr<LmiBackend> MakeConvexBackend(const BackendSettings& s) {
  switch (s.backend) {
    case Backend::kBarrier: return std::make_unique<BarrierBackend>(s.barrier);
    case Backend::kIpopt: return std::make_unique<IpoptBackend>(s.ipopt);
    case Backend::kCsdp: return std::make_unique<CsdpBackend>(s.sdp);
    case Backend::kDsdp: return std::make_unique<DsdpBackend>(s.sdp);
    case Backend::kSdpa: return std::make_unique<SdpaBackend>(s.sdp);
  }
  throw std::invalid_argument("unknown backend");
}

std::unique_ptr<LmiBackend> MakeBackend(const LmiProblem& problem, const BackendSettings& s) {
  if (!problem.finalized()) throw std::invalid_argument("MakeBackend: the problem is not finalized");
  std::unique_ptr<LmiBackend> convex = MakeConvexBackend(s);
  if (Affine(problem) || convex->capabilities().polynomial) return convex;
  if (problem.has_alternation_groups()) return std::make_unique<BilinearAlternation>(s.alternation, s);
  throw std::invalid_argument("backend " + ToString(s.backend) +
                              " solves convex LMIs only, and the problem is neither affine nor bilinear with "
                              "alternation groups");
}

}  // namespace tausynth::synth
