#pragma once
/// \file simulation_verdict.h
/// The verdict on a time-domain run (`tausynth simulate`, Python's simulate): divergence judged
/// twice, from the rightmost characteristic root at this τ (the loop of Eq. 4 unstable: every
/// response except a measure-zero set grows like e^{σt}) and from the growth of the response
/// itself. Either makes a run that reached its end "diverging"; a run that overflowed is
/// "diverged" and one whose step does not resolve the loop "unresolved" (the simulator's own
/// statuses).

#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tausynth/sim/loop_stability.h"
#include "tausynth/sim/response_growth.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::contract {

struct SimulationVerdict {
  std::string termination;  ///< "completed", "diverged", "diverging" or "unresolved"
  std::string diverging;    ///< why "diverging" (empty otherwise)
  std::string message;      ///< `diverging`, else the simulator's message
  sim::LoopStability stability;
  sim::ResponseGrowth growth;
  int exit_code = 0;        ///< 0 completed, 1 diverged or diverging, 4 unresolved (errors.h)
};

/// The verdict on run `r` of u = K x(t − τ) on plant g; `outputs` the run's outputs (rows) whose
/// growth is judged (the physical outputs).
SimulationVerdict JudgeSimulation(const sim::DelayedPlant& g, const Eigen::MatrixXd& K, double tau_s,
                                  const sim::SimulationResult& r, const Eigen::MatrixXd& outputs);

/// The run's JSON fields of the verdict: termination, message, integrator, fastest_rate_per_s,
/// rk4_step_limit_s, stable, spectral_abscissa, delay_margin_s, response_growth {rate_per_s,
/// growth_factor, growing}.
void AddSimulationVerdict(const SimulationVerdict& v, const sim::SimulationResult& r, nlohmann::json* j);

}  // namespace tausynth::contract
