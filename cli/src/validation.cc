#include "validation.h"

#include <algorithm>
#include <cmath>

#include "output.h"
#include "tausynth/roads/bump_road.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::cli {

nlohmann::json GainValidation::ToJson() const {
  nlohmann::json g = nlohmann::json::array();
  for (const auto& p : grid)
    g.push_back({{"tau_s", p.tau_s}, {"stable", p.stable}, {"norm", NumberOrNull(p.norm)},
                 {"peak_omega_rad_s", NumberOrNull(p.peak_omega_rad_s)}});
  return {{"delay_margin_s", NumberOrNull(delay_margin_s)},
          {"margin_exceeds_tau_bar", margin_exceeds_tau_bar},
          {"max_hinf_norm", NumberOrNull(max_hinf_norm)},
          {"stable_on_grid", stable_on_grid},
          {"hinf_within_gamma", hinf_within_gamma},
          {"bump_bounded", bump_bounded},
          {"passed", passed()},
          {"hinf", g}};
}

GainValidation ValidateGain(const PlantConfig& plant, const Eigen::MatrixXd& K, double tau_bar_s,
                            double gamma, const ValidationOptions& options) {
  GainValidation v;
  const sim::DelayedPlant& g = plant.dynamics;
  sim::DelayMarginOptions mo;
  mo.tau_max_s = std::max(tau_bar_s, 1e-3);
  const sim::DelayMarginResult margin = sim::ComputeDelayMargin(g, K, mo);
  v.delay_margin_s = margin.delay_margin_s;
  v.margin_exceeds_tau_bar = margin.summary.IsUsable() && margin.stable_at_zero && margin.delay_margin_s > tau_bar_s;

  if (plant.performance.q() > 0) {
    const int points = tau_bar_s > 0 ? std::max(2, options.grid_points) : 1;
    const sim::HinfDelaySweep sweep = sim::HinfNormOverDelays(g, plant.performance, K, tau_bar_s, points);
    v.grid = sweep.points;
    v.max_hinf_norm = sweep.max_norm;
    v.stable_on_grid = sweep.stable_on_grid;
    v.hinf_within_gamma = sweep.stable_on_grid && sweep.max_norm <= gamma * (1 + options.hinf_tolerance);
  } else {
    v.stable_on_grid = v.margin_exceeds_tau_bar;
    v.max_hinf_norm = 0;
    v.hinf_within_gamma = true;
  }

  // Bump response at the largest delay: the paper's Eq. (30) bump as the disturbance w = ż_r.
  roads::BumpRoad bump(roads::BumpRoadParams{});
  sim::Disturbance w = sim::Disturbance::FromFunction(g.p(), [&bump](double t, double* out) {
    out[0] = bump.w_m_per_s(t);
  });
  if (g.p() > 1)
    w = sim::Disturbance::FromFunction(g.p(), [&bump, p = g.p()](double t, double* out) {
      out[0] = bump.w_m_per_s(t);
      for (int i = 1; i < p; ++i) out[i] = 0.0;
    });
  if (g.B1.isZero(0.0)) {
    // No disturbance input (a pure stability problem): nothing to drive, the margin decides.
    v.bump_bounded = v.margin_exceeds_tau_bar;
    return v;
  }
  sim::SimulatorOptions so;
  so.duration_s = options.bump_duration_s;
  // A fixed-step RK4 needs h |λ| well inside its stability region: a high-gain loop (e.g. a BRL
  // design at its minimal γ) has poles far beyond 1/(1 ms), so the step follows the fastest scale.
  const double fastest = std::max({(g.A + g.B2 * K).eigenvalues().cwiseAbs().maxCoeff(),
                                   g.A.eigenvalues().cwiseAbs().maxCoeff(), (g.B2 * K).norm()});
  so.dt_s = std::min(so.dt_s, 0.5 / std::max(fastest, 1e-12));
  so.dt_s = std::max(so.dt_s, options.bump_duration_s / 2e7);  // at most 2e7 steps
  so.output_stride = std::max(1, static_cast<int>(std::lround(1e-3 / so.dt_s)));
  so.store_outputs = false;
  so.store_states = true;
  const sim::SimulationResult r = sim::Simulate(g, plant.physical, K, tau_bar_s, w, so);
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

}  // namespace tausynth::cli
