#pragma once
/// \file monte_carlo.h
/// Seeded Monte Carlo of Eqs. (33)–(35): N draws of the random road of Eq. (32) (phases φ_n),
/// each simulated from zero state over [0, T]; J_i = mean over draws of (1/T) ∫_0^T y_i² dt and
/// the reported RMS is sqrt(J_i).
///
/// Draw i uses the seed DrawSeed(base_seed, i) and nothing else, and the draws are reduced in
/// index order, so the numbers are bit-identical for any thread count.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/delayed_plant.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::sim {

/// Seed of draw i: SplitMix64 of (base_seed, i). Different (base, i) pairs give unrelated seeds.
std::uint64_t DrawSeed(std::uint64_t base_seed, std::uint64_t i);

/// Options of RunMonteCarlo.
struct MonteCarloOptions {
  /// Number of road draws N (paper: 100). Must be >= 1.
  int runs = 100;
  /// T of Eqs. (33)–(35), s (paper: 100 s = 20 periods of the road). Must be > 0 and finite.
  double duration_s = 100.0;
  /// Step and integrator settings. duration_s, store_outputs and store_states are overridden
  /// (streaming: only metrics are accumulated). Must be valid.
  SimulatorOptions simulator;
  /// Base seed; draw i uses DrawSeed(base_seed, i).
  std::uint64_t base_seed = 20090601;
  /// Worker threads (std::thread); 0 = std::thread::hardware_concurrency(). Must be >= 0.
  int threads = 0;
  /// Which disturbance channel carries the road velocity w = ż_r; the others are zero.
  /// Must be in [0, p).
  int disturbance_index = 0;
  /// Called after each finished draw with (done, total), serialised (never concurrently), done
  /// increasing. May be empty.
  std::function<void(int done, int total)> progress;

  bool IsValid(std::string* why) const;
};

/// How a Monte Carlo ended.
enum class MonteCarloTermination {
  kNotRun,        ///< not started
  kCompleted,     ///< every draw completed
  kSomeDiverged,  ///< at least one draw diverged (the loop is unstable); statistics use the rest
};
std::string ToString(MonteCarloTermination t);
/// Throws std::invalid_argument for an unknown name.
MonteCarloTermination MonteCarloTerminationFromString(const std::string& s);

/// Statistics over the draws. Vectors have one entry per output (q).
struct MonteCarloSummary {
  MonteCarloTermination termination = MonteCarloTermination::kNotRun;
  std::string message;
  int runs = 0;       ///< draws requested
  int completed = 0;  ///< draws that completed
  int diverged = 0;   ///< draws that diverged
  int threads_used = 0;
  double wall_s = 0.0;
  std::vector<std::string> names;
  Eigen::VectorXd mean_square;      ///< J_i: mean over completed draws of the per-draw mean square
  Eigen::VectorXd rms;              ///< sqrt(J_i), the RMS of Eqs. (33)–(35)
  Eigen::VectorXd mean_square_std;  ///< sample standard deviation of the per-draw mean square
  Eigen::VectorXd rms_mean;         ///< mean over draws of the per-draw RMS
  Eigen::VectorXd rms_std;          ///< sample standard deviation of the per-draw RMS
  Eigen::VectorXd rms_min, rms_max; ///< range of the per-draw RMS
  Eigen::VectorXd peak_abs;         ///< largest |y| over all draws
  Eigen::MatrixXd per_draw_mean_square;  ///< q x runs; NaN columns for diverged draws
  std::vector<std::uint64_t> seeds;      ///< seed of each draw

  bool IsUsable() const { return termination == MonteCarloTermination::kCompleted; }
  std::string BriefReport() const;
};

/// Runs the Monte Carlo. The road is sampled at every half step: by an inverse FFT of one period
/// when dt/2 divides the period (the paper's case), else by the phasor sampler over [0, T].
/// Throws std::invalid_argument on invalid plant, outputs, K, τ or options.
MonteCarloSummary RunMonteCarlo(const DelayedPlant& plant, const PlantOutputs& outputs,
                                const Eigen::MatrixXd& K, double tau_s,
                                const roads::HarmonicRoadParams& road,
                                const MonteCarloOptions& options);

}  // namespace tausynth::sim
