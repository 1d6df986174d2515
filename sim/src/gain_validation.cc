#include "tausynth/sim/gain_validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tausynth/roads/bump_road.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/simulator.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::sim {

bool GainValidationOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (grid_points < 2) return fail("grid_points must be >= 2");
  if (!(bump_duration_s > 0.0) || !std::isfinite(bump_duration_s)) return fail("bump_duration_s must be finite and > 0");
  if (!(hinf_tolerance >= 0.0) || !std::isfinite(hinf_tolerance)) return fail("hinf_tolerance must be finite and >= 0");
  if (!(bump_wall_limit_s >= 0.0)) return fail("bump_wall_limit_s must be >= 0");
  return true;
}

GainValidation ValidateGain(const DelayedPlant& g, const PlantOutputs& performance, const PlantOutputs& physical,
                            const Eigen::MatrixXd& K, double tau_bar_s, double gamma,
                            const GainValidationOptions& options) {
  std::string why;
  if (!g.IsValid(&why)) throw std::invalid_argument("ValidateGain: dynamics: " + why);
  if (performance.q() > 0 && !performance.IsValid(g, &why))
    throw std::invalid_argument("ValidateGain: performance: " + why);
  if (!physical.IsValid(g, &why)) throw std::invalid_argument("ValidateGain: physical: " + why);
  if (K.rows() != g.m() || K.cols() != g.n())
    throw std::invalid_argument("ValidateGain: K must be m x n (" + std::to_string(g.m()) + "x" +
                                std::to_string(g.n()) + ")");
  if (!K.allFinite()) throw std::invalid_argument("ValidateGain: K must be finite");
  if (!(tau_bar_s >= 0.0) || !std::isfinite(tau_bar_s))
    throw std::invalid_argument("ValidateGain: tau_bar_s must be finite and >= 0");
  if (!(gamma >= 0.0)) throw std::invalid_argument("ValidateGain: gamma must be >= 0 (+infinity allowed)");
  if (!options.IsValid(&why)) throw std::invalid_argument("ValidateGain: options: " + why);

  GainValidation v;
  DelayMarginOptions mo;
  mo.tau_max_s = std::max(tau_bar_s, 1e-3);
  const DelayMarginResult margin = ComputeDelayMargin(g, K, mo);
  v.delay_margin_s = margin.delay_margin_s;
  v.margin_exceeds_tau_bar = margin.summary.IsUsable() && margin.stable_at_zero && margin.delay_margin_s > tau_bar_s;

  if (performance.q() > 0) {
    const int points = tau_bar_s > 0 ? options.grid_points : 1;
    const HinfDelaySweep sweep = HinfNormOverDelays(g, performance, K, tau_bar_s, points);
    v.grid = sweep.points;
    v.max_hinf_norm = sweep.max_norm;
    v.stable_on_grid = sweep.stable_on_grid;
    v.hinf_within_gamma = sweep.stable_on_grid && sweep.max_norm <= gamma * (1 + options.hinf_tolerance);
  } else {
    // No performance output: the norm is 0 where the loop is stable, and not finite where not.
    v.stable_on_grid = v.margin_exceeds_tau_bar;
    v.max_hinf_norm = v.stable_on_grid ? 0.0 : std::numeric_limits<double>::infinity();
    v.hinf_within_gamma = v.stable_on_grid;
  }

  if (g.B1.isZero(0.0)) {
    // No disturbance input (a pure stability problem): nothing to drive, the margin decides.
    v.bump_bounded = v.margin_exceeds_tau_bar;
    return v;
  }
  // Bump response at the largest delay: the paper's Eq. (30) bump as the disturbance w = ż_r.
  const roads::BumpRoad bump(roads::BumpRoadParams{});
  const Disturbance w = Disturbance::FromFunction(g.p(), [&bump, p = g.p()](double t, double* out) {
    out[0] = bump.w_m_per_s(t);
    for (int i = 1; i < p; ++i) out[i] = 0.0;
  });
  SimulatorOptions so;
  so.duration_s = options.bump_duration_s;
  if (tau_bar_s > 0.0) {
    // With a delay the simulator is RK4 with an explicit delayed input, which needs dt ρ within
    // kRk4ResolvedLimit: a high-gain loop has its step follow the fastest scale (at most 2e7
    // steps; beyond, the run reports that it does not resolve the loop). Without delay a stiff
    // loop is stepped exactly at the default dt.
    const double fastest = std::max({SpectralRadius(g.A + g.B2 * K),
                                     SpectralRadius(g.A), (g.B2 * K).norm()});
    so.dt_s = std::min(so.dt_s, 0.5 / std::max(fastest, 1e-12));
    so.dt_s = std::max(so.dt_s, options.bump_duration_s / 2e7);
  }
  so.output_stride = std::max(1, static_cast<int>(std::lround(1e-3 / so.dt_s)));
  so.wall_limit_s = options.bump_wall_limit_s;
  so.store_outputs = false;
  so.store_states = true;
  const SimulationResult r = Simulate(g, physical, K, tau_bar_s, w, so);
  v.bump_termination = ToString(r.termination);
  v.bump_integrator = ToString(r.integrator);
  v.bump_dt_s = so.dt_s;
  v.bump_fastest_rate_per_s = r.fastest_rate_per_s;
  v.bump_resolved = r.termination != SimulationTermination::kUnresolved && r.termination != SimulationTermination::kTimeLimit;
  if (r.IsUsable() && r.x.cols() > 4) {
    // Bounded and decaying: the state norm over the last fifth of the run is below its peak.
    const long n = r.x.cols();
    double peak = 0, tail = 0;
    for (long i = 0; i < n; ++i) {
      const double s = r.x.col(i).norm();
      peak = std::max(peak, s);
      if (i >= n - n / 5) tail = std::max(tail, s);
    }
    v.bump_bounded = std::isfinite(peak) && tail <= 0.5 * peak;
  }
  return v;
}

}  // namespace tausynth::sim
