#pragma once
// The figures of `tausynth reproduce`: their file names (by the paper's figure number), the data
// of Figs. 8-12 (the exact ratio curves and the seeded Monte Carlo of Figs. 10-12) and the
// figures the paper's claims are measured on.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/contract/config.h"
#include "tausynth/sim/paper_ratio_curves.h"
#include "contract_names.h"

namespace tausynth::cli {

/// One PNG the plotting script writes: `number` is the paper's figure number (0: beyond the paper).
struct FigureFile {
  int number = 0;
  std::string file;
  std::string what;
};
/// Figs. 2-12 in order, then the gamma-tau_bar frontier when `with_frontier`.
std::vector<FigureFile> ReproduceFigureFiles(bool with_frontier);

/// What Figs. 8-12 show, measured.
struct RatioFigureFacts {
  sim::RatioObservations exact;  ///< the three observations on the exact curve
  /// The same on the Monte Carlo of the paper's level (S_g(Omega0) = 256e-6 m^3), on its tau grid:
  /// the largest grid delay up to which every ratio meets the condition (NaN: fails at 0).
  double mc_no_degradation_until_s = 0.0;
  double mc_better_than_open_loop_until_s = 0.0;
  /// Largest |Monte Carlo - exact| / exact over levels, stable delays and the three
  /// J_i(tau)/J_i(0) (the Monte Carlo over T from rest carries the start-up transient, slowest to
  /// decay near the delay margin), the delay where it occurs, and that difference in units of its
  /// standard error.
  double largest_mc_relative_difference = 0.0;
  double largest_mc_difference_tau_s = 0.0;
  double largest_mc_difference_in_se = 0.0;
  std::vector<double> mc_tau_s;  ///< the Monte Carlo's delays
  int runs = 0;
  double duration_s = 0.0;
  uint64_t base_seed = 0;
  double mc_wall_s = 0.0;
};

/// Writes rms_ratio_vs_tau.csv (exact, Figs. 8-12) and rms_ratio_monte_carlo.csv (Figs. 10-12, and
/// the markers of Figs. 8-9) into `dir`, for gain K on the config's road, `runs` draws per level
/// and delay, T = [road] T.
RatioFigureFacts WriteRatioFigureData(const Config& config, const Eigen::MatrixXd& K, int runs, const std::string& dir,
                                      bool quiet);

}  // namespace tausynth::cli
