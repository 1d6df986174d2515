// The verdict on a time-domain run (simulation_verdict.h).

#include "tausynth/contract/simulation_verdict.h"

#include <cmath>
#include <cstdio>

#include "tausynth/contract/common.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"

namespace tausynth::contract {

SimulationVerdict JudgeSimulation(const sim::DelayedPlant& g, const Eigen::MatrixXd& K, double tau_s,
                                  const sim::SimulationResult& r, const Eigen::MatrixXd& outputs) {
  SimulationVerdict v;
  v.stability = sim::DelayedLoopStability(g, K, tau_s);
  v.growth = sim::EstimateResponseGrowth(r.t_s, outputs);
  const sim::LoopStability& st = v.stability;
  v.termination = sim::ToString(r.termination);
  if (r.termination == sim::SimulationTermination::kCompleted && (!st.stable || v.growth.growing)) {
    v.termination = "diverging";
    if (!st.stable)
      v.diverging = "the closed loop is unstable at this delay (rightmost characteristic root " +
                    (std::isfinite(st.spectral_abscissa) ? FormatNumber(st.spectral_abscissa) + " 1/s" : std::string("?")) +
                    ", delay margin " +
                    (std::isfinite(st.delay_margin_s) ? Ms(st.delay_margin_s, 3) : std::string("infinite")) + ")";
    if (v.growth.growing)
      v.diverging += std::string(v.diverging.empty() ? "" : "; ") + "the response grows by a factor " +
                     FormatNumber(v.growth.growth_factor) + " over the last half of the run (rate " +
                     FormatNumber(v.growth.rate_per_s) + " 1/s)";
  }
  v.message = v.diverging.empty() ? r.message : v.diverging;
  v.exit_code = r.termination == sim::SimulationTermination::kUnresolved ? kExitIncomplete
                : r.IsUsable() && v.diverging.empty()                    ? kExitOk
                                                                         : kExitNotCertified;
  return v;
}

void AddSimulationVerdict(const SimulationVerdict& v, const sim::SimulationResult& r, nlohmann::json* j) {
  (*j)["termination"] = v.termination;
  (*j)["message"] = v.message;
  (*j)["integrator"] = sim::ToString(r.integrator);
  (*j)["fastest_rate_per_s"] = NumberOrNull(r.fastest_rate_per_s);
  (*j)["rk4_step_limit_s"] = NumberOrNull(r.rk4_step_limit_s);
  (*j)["stable"] = v.stability.stable;
  (*j)["spectral_abscissa"] = NumberOrNull(v.stability.spectral_abscissa);
  (*j)["delay_margin_s"] = NumberOrNull(v.stability.delay_margin_s);
  (*j)["response_growth"] = {{"rate_per_s", NumberOrNull(v.growth.rate_per_s)},
                             {"growth_factor", NumberOrNull(v.growth.growth_factor)},
                             {"growing", v.growth.growing}};
}

}  // namespace tausynth::contract
