#pragma once
// Where the delay τ falls on the simulator's step grid t_k = k dt (simulator.h, "Method"): its
// whole steps and fraction, the derivative breakpoints jτ that need sub-steps, the first step of
// the fast loop, and the fast loop's fixed Hermite weights.

#include <algorithm>
#include <cmath>
#include <vector>

#include "delay_history.h"

namespace tausynth::sim::internal {

struct DelayGrid {
  bool no_delay = true;      ///< τ = 0, or K = 0 (open loop): the delay has no effect
  long whole_steps = 0;      ///< d = floor(τ / dt) (τ within 1e−9 steps of a whole number: that number)
  double fraction = 0.0;     ///< τ / dt − d, in [0, 1)
  bool on_grid = false;      ///< τ is a whole number >= 1 of steps: breakpoints fall on grid nodes
  std::vector<double> breakpoints_s;  ///< breakpoints jτ between grid nodes, ascending
  long first_fast_step = 0;  ///< the fast loop runs from this step on (N: never, as for τ < dt)
  /// Fast loop: t_k − τ = t_{j0} + θ0 dt with j0 = k − d − 1, and t_k + dt/2 − τ lies in interval
  /// j0 + half_offset at θh. The Hermite weights at θ0 (end) and θh (half step).
  long half_offset = 0;
  double w_end[4] = {0, 0, 0, 0};
  double w_half[4] = {0, 0, 0, 0};
};

/// The grid of `steps` steps of dt_s for the delay tau_s; `open_loop` when K = 0.
inline DelayGrid PlaceDelay(double tau_s, double dt_s, long steps, int breakpoint_count, bool open_loop) {
  DelayGrid g;
  // With K = 0 (open loop) the delay has no effect: no history, no breakpoints.
  g.no_delay = !(tau_s > 0.0) || open_loop;
  // A delay within 1e-9 steps of a whole number is taken as whole, so that breakpoints on grid
  // nodes do not produce vanishing sub-steps.
  const double r = tau_s / dt_s;
  const double rr = std::round(r);
  if (!g.no_delay && std::abs(r - rr) <= 1e-9 * std::max(1.0, r)) {
    g.whole_steps = static_cast<long>(rr);
    g.fraction = 0.0;
    g.on_grid = true;
  } else {
    g.whole_steps = static_cast<long>(std::floor(r));
    g.fraction = r - static_cast<double>(g.whole_steps);
    g.on_grid = false;
  }
  if (!g.no_delay && g.whole_steps == 0) g.on_grid = false;  // τ < dt is always the iterated path

  // Breakpoints jτ that do not fall on grid nodes (those need no sub-step).
  const double T = static_cast<double>(steps) * dt_s;
  if (!g.no_delay && !g.on_grid) {
    for (int j = 1; j <= breakpoint_count; ++j) {
      const double b = j * tau_s;
      if (b >= T) break;
      const double pos = b / dt_s;
      if (std::abs(pos - std::round(pos)) <= 1e-9 * std::max(1.0, pos)) continue;
      g.breakpoints_s.push_back(b);
    }
  }
  const double bp_max = g.breakpoints_s.empty() ? 0.0 : g.breakpoints_s.back();
  const long d = g.whole_steps;
  if (g.no_delay) {
    g.first_fast_step = 0;
  } else if (d == 0) {
    g.first_fast_step = steps;  // τ < dt: every step iterated
  } else {
    g.first_fast_step = std::max(d + 1, static_cast<long>(std::ceil(bp_max / dt_s)) + d + 1);
    g.first_fast_step = std::min(g.first_fast_step, steps);
  }

  const double th0 = 1.0 - g.fraction;
  double thh = th0 + 0.5;
  g.half_offset = 0;
  if (thh > 1.0) {
    thh -= 1.0;
    g.half_offset = 1;
  }
  HermiteWeights(th0, dt_s, g.w_end);
  HermiteWeights(thh, dt_s, g.w_half);
  return g;
}

}  // namespace tausynth::sim::internal
