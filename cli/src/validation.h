#pragma once
// Validation of a gain in the simulator, independent of how the gain was obtained (DESIGN.md,
// "Validation"): the exact delay margin must exceed τ̄, the true H∞ norm of the delayed loop must
// be <= γ at every τ of a grid over [0, τ̄], and the bump response at τ = τ̄ must stay bounded.

#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "config.h"
#include "tausynth/sim/hinf_norm.h"

namespace tausynth::cli {

struct ValidationOptions {
  int grid_points = 11;        ///< τ grid over [0, τ̄] for the H∞ norm
  double bump_duration_s = 5;  ///< bump-response run length
  double hinf_tolerance = 1e-6;  ///< relative slack on norm <= γ (grid + refinement accuracy)
};

struct GainValidation {
  double delay_margin_s = 0;          ///< +inf if stable for every delay
  bool margin_exceeds_tau_bar = false;
  double max_hinf_norm = 0;           ///< over the grid; +inf if some point is unstable
  bool stable_on_grid = false;
  bool hinf_within_gamma = false;     ///< max norm <= γ (1 + tolerance); true when no output z
  bool bump_bounded = false;          ///< bump response at τ = τ̄ completed and decays
  std::vector<sim::HinfDelayPoint> grid;
  bool passed() const { return margin_exceeds_tau_bar && stable_on_grid && hinf_within_gamma && bump_bounded; }
  nlohmann::json ToJson() const;
};

GainValidation ValidateGain(const PlantConfig& plant, const Eigen::MatrixXd& K, double tau_bar_s,
                            double gamma, const ValidationOptions& options = {});

}  // namespace tausynth::cli
