#include "tausynth/sim/loop_stability.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tausynth/sim/characteristic_roots.h"
#include "tausynth/sim/delay_margin.h"

namespace tausynth::sim {

LoopStability DelayedLoopStability(const DelayedPlant& g, const Eigen::MatrixXd& K, double tau_s) {
  std::string why;
  if (!g.IsValid(&why)) throw std::invalid_argument("DelayedLoopStability: plant: " + why);
  if (K.rows() != g.m() || K.cols() != g.n()) throw std::invalid_argument("DelayedLoopStability: K must be m x n");
  if (!K.allFinite()) throw std::invalid_argument("DelayedLoopStability: K has a non-finite entry");
  if (!(std::isfinite(tau_s) && tau_s >= 0)) throw std::invalid_argument("DelayedLoopStability: tau_s must be finite and >= 0");

  LoopStability s;
  s.tau_s = tau_s;
  DelayMarginOptions mo;
  // The range only has to reach τ (the margin does not depend on it); a fast loop lists ω τ / 2π
  // crossings over a long one.
  mo.tau_max_s = std::max(1e-3, 1.5 * tau_s);
  const DelayMarginResult margin = ComputeDelayMargin(g, K, mo);
  s.delay_margin_s = margin.delay_margin_s;

  const CharacteristicRootsResult roots = RightmostRoots(g, K, tau_s);
  const bool roots_usable = roots.summary.IsUsable() && std::isfinite(roots.spectral_abscissa);
  if (roots_usable) s.spectral_abscissa = roots.spectral_abscissa;

  if (margin.summary.IsUsable()) {
    s.basis = "stability_intervals";
    s.stable = margin.stable_at_zero && margin.IsStableAt(tau_s);
    // At a crossing delay the abscissa is 0 up to rounding: compare only away from it.
    const double scale = 1e-9 * (g.A.norm() + (g.B2 * K).norm() + 1.0);
    if (roots_usable && std::abs(roots.spectral_abscissa) > scale)
      s.methods_agree = s.stable == (roots.spectral_abscissa < 0);
  } else {
    s.basis = "rightmost_roots";
    s.stable = roots_usable && roots.spectral_abscissa < 0;
  }
  return s;
}

}  // namespace tausynth::sim
