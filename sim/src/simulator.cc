#include "tausynth/sim/simulator.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "integrator.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/roads/enum_string.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::sim {

bool SimulatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return fail("dt_s must be finite and > 0");
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) return fail("duration_s must be finite and >= 0");
  if (output_stride < 1) return fail("output_stride must be >= 1");
  if (!(metrics_start_s >= 0.0) || !std::isfinite(metrics_start_s))
    return fail("metrics_start_s must be finite and >= 0");
  if (breakpoint_count < 0) return fail("breakpoint_count must be >= 0");
  if (max_delay_iterations < 1) return fail("max_delay_iterations must be >= 1");
  if (!(delay_iteration_tol > 0.0)) return fail("delay_iteration_tol must be > 0");
  if (!(divergence_bound > 0.0)) return fail("divergence_bound must be > 0");
  if (!(wall_limit_s >= 0.0)) return fail("wall_limit_s must be >= 0");
  if (duration_s / dt_s > 4e12) return fail("duration_s / dt_s is too large");
  return true;
}

std::string ToString(SimulationTermination t) {
  switch (t) {
    case SimulationTermination::kNotRun: return "not_run";
    case SimulationTermination::kCompleted: return "completed";
    case SimulationTermination::kDiverged: return "diverged";
    case SimulationTermination::kUnresolved: return "unresolved";
    case SimulationTermination::kTimeLimit: return "time_limit";
  }
  return "unknown";
}

std::string ToString(SimulationIntegrator i) {
  switch (i) {
    case SimulationIntegrator::kRk4: return "rk4";
    case SimulationIntegrator::kExponential: return "exponential";
  }
  return "unknown";
}

SimulationTermination SimulationTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s,
                               {SimulationTermination::kNotRun, SimulationTermination::kCompleted,
                                SimulationTermination::kDiverged, SimulationTermination::kUnresolved,
                                 SimulationTermination::kTimeLimit},
                               ToString, "SimulationTermination");
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream s;
  s << "simulation " << ToString(termination) << ": " << steps << " " << ToString(integrator) << " steps";
  if (substeps) s << " (+" << substeps << " breakpoint sub-steps)";
  if (delay_iterations) s << ", " << delay_iterations << " delay iterations";
  s << ", t_end = " << t_end_s << " s, " << wall_s << " s wall";
  if (!message.empty()) s << "; " << message;
  return s.str();
}

namespace {

using internal::Integrator;
using internal::Problem;

template <int N, int M>
void RunWith(const Problem& pr, SimulationResult* res) {
  Integrator<N, M> integ(pr);
  integ.Run(res);
}

// Fixed sizes only where they pay: the quarter car (n = 4, one actuator), which the Monte Carlo
// tables and figures run for hours of simulated time. Every other size takes the dynamic path
// (test/bench/simulator_bench.cc measures both); each fixed size costs the build seconds of
// compile time.
void Dispatch(const Problem& pr, SimulationResult* res) {
  if (pr.plant->m() == 1) {
    if (pr.plant->n() == 4) return RunWith<4, 1>(pr, res);
    return RunWith<Eigen::Dynamic, 1>(pr, res);
  }
  return RunWith<Eigen::Dynamic, Eigen::Dynamic>(pr, res);
}

}  // namespace

SimulationResult Simulate(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd& K,
                          double tau_s, const Disturbance& w, const SimulatorOptions& options) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument("Simulate: plant: " + why);
  if (!outputs.IsValid(plant, &why)) throw std::invalid_argument("Simulate: outputs: " + why);
  if (K.rows() != plant.m() || K.cols() != plant.n())
    throw std::invalid_argument("Simulate: K must be m x n (" + std::to_string(plant.m()) + "x" +
                                std::to_string(plant.n()) + ")");
  if (!K.allFinite()) throw std::invalid_argument("Simulate: K must be finite");
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s)) throw std::invalid_argument("Simulate: tau_s must be finite and >= 0");
  if (!options.IsValid(&why)) throw std::invalid_argument("Simulate: options: " + why);
  if (w.p() != plant.p())
    throw std::invalid_argument("Simulate: w has p = " + std::to_string(w.p()) + ", the plant has p = " +
                                std::to_string(plant.p()));
  const double r = options.duration_s / options.dt_s;
  const long steps = static_cast<long>(std::ceil(r - 1e-9));
  if (w.is_sampled()) {
    const double ratio = 0.5 * options.dt_s / w.spacing_s();
    const double rr = std::round(ratio);
    if (rr < 1.0 || std::abs(ratio - rr) > 1e-9 * ratio)
      throw std::invalid_argument("Simulate: w: dt/2 must be a whole multiple of the sample spacing");
    if (!w.is_periodic() && (w.samples().cols() - 1) < 2 * steps * static_cast<long>(rr))
      throw std::invalid_argument("Simulate: w: the samples do not cover [0, duration]");
  }
  // The fastest rate of the loop (simulator.h, "Stiff loops").
  const bool no_delay = !(tau_s > 0.0) || K.isZero(0.0);
  const double rho = std::max(SpectralRadius(plant.A), SpectralRadius(plant.A + plant.B2 * K));
  const bool beyond = options.dt_s * rho > kRk4ResolvedLimit;
  Problem pr{&plant, &outputs, K, tau_s, &w, options, std::max(0L, steps), no_delay && beyond};
  SimulationResult res;
  Dispatch(pr, &res);
  res.integrator = pr.exponential ? SimulationIntegrator::kExponential : SimulationIntegrator::kRk4;
  res.fastest_rate_per_s = rho;
  res.rk4_step_limit_s = rho > 0 ? kRk4ResolvedLimit / rho : std::numeric_limits<double>::infinity();
  if (!no_delay && beyond) {
    // RK4 with an explicit delayed input at dt ρ > limit: growth may be the method's. It is the
    // loop's only if the exact delay-margin analysis finds the loop unstable at τ.
    bool unstable = false;
    if (res.termination == SimulationTermination::kDiverged) {
      DelayMarginOptions mo;
      mo.tau_max_s = tau_s;
      const DelayMarginResult dm = ComputeDelayMargin(plant, K, mo);
      unstable = dm.summary.IsUsable() && (!dm.stable_at_zero || tau_s >= dm.delay_margin_s);
    }
    if (!unstable) {
      std::ostringstream s;
      s << "the step does not resolve the loop: dt * rho = " << options.dt_s * rho << " > " << kRk4ResolvedLimit
        << " (rho = " << rho << " 1/s, the fastest eigenvalue of A and A + B2 K); with a delay the "
        << "integrator is RK4, which needs dt <= " << res.rk4_step_limit_s << " s";
      if (res.termination == SimulationTermination::kDiverged) s << " (" << res.message << ")";
      res.termination = SimulationTermination::kUnresolved;
      res.message = s.str();
    }
  }
  return res;
}

}  // namespace tausynth::sim
