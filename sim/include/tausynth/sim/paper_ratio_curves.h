#pragma once
/// \file paper_ratio_curves.h
/// Figs. 8–12 of the paper: the RMS ratios J_i(τ)/J_i(0) and J_i(τ)/J_i0 (i = 1, 2, 3:
/// sprung-mass acceleration, suspension deflection, tyre deflection; Eqs. 33–35) against the
/// actuator delay τ on the random road of Eq. (32), and the three observations the paper draws
/// from them (Section 5.2).
///
/// Exact curve. The steady-state mean square (exact_rms.h) is linear in S_g(Ω0), so every ratio
/// is the same for every roughness level: one exact curve serves Figs. 8–12.
///
/// Monte Carlo, as the paper does it (Figs. 10–12): for each roughness level S_g(Ω0) one seeded
/// set of road draws (an independent road per level), each simulated from rest over T
/// (monte_carlo.h), shared by every τ of that level and by the open loop (common random numbers:
/// the ratio's scatter is then the scatter of the ratio, not of two unrelated means). With
/// a_k, b_k the k-th draw's mean square at τ and at the reference (τ = 0, or the open loop),
/// R = mean(a) / mean(b) and the RMS ratio is sqrt(R). Its standard error is the delta method's:
/// SE(R) = sd(a_k − R b_k) / (sqrt(N) mean(b)), SE(sqrt R) = SE(R) / (2 sqrt R).
/// The draws over a finite T estimate the finite-horizon expectation (finite_horizon_rms.h), which
/// differs from the steady state by the start-up transient (< 0.05 % at T = 100 s).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/delayed_plant.h"
#include "tausynth/sim/monte_carlo.h"

namespace tausynth::sim {

/// RMS ratio sqrt(mean(a) / mean(b)) of paired draws and its delta-method standard error
/// (NaN with fewer than 2 draws). Throws std::invalid_argument if the sizes differ, are 0, or
/// mean(b) <= 0.
struct PairedRatio {
  double ratio = 0.0;
  double standard_error = 0.0;
};
PairedRatio RmsRatioOfPairedDraws(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

/// The exact curves at the given delays: q x (number of delays) matrices; NaN columns where the
/// loop is unstable at τ (no steady state).
struct ExactRatioCurve {
  std::vector<double> tau_s;
  std::vector<std::string> names;
  Eigen::MatrixXd ratio_to_zero;  ///< J_i(τ)/J_i(0) (RMS ratios)
  Eigen::MatrixXd ratio_to_open;  ///< J_i(τ)/J_i0, J_i0 = open loop (u = 0)
  double delay_margin_s = 0.0;    ///< exact delay margin of the closed loop
};
/// Throws std::invalid_argument on invalid plant, outputs, K, road, or a negative delay.
ExactRatioCurve ComputeExactRatioCurve(const DelayedPlant& plant, const PlantOutputs& outputs,
                                       const Eigen::MatrixXd& K, const roads::HarmonicRoadParams& road,
                                       const std::vector<double>& tau_s);

/// The paper's three observations on Figs. 8 and 9, measured on the exact curve. Each is the end
/// of the interval [0, τ*] on which the condition holds (τ* found by a scan of `scan_step_s`, then
/// bisection to `resolution_s`, over [0, delay margin], at most [0, 1 s]); NaN if the condition fails
/// already at τ = 0; the end of that range if it holds on all of it (the conditions below fail
/// before the delay margin: the RMS grows without bound there).
struct RatioObservations {
  double ratio_threshold = 1.1;  ///< "no significant degradation": every J_i(τ)/J_i(0) <= this
  /// "no significant degradation up to 26 ms": the largest τ* with every J_i(τ)/J_i(0) <= 1.1 on [0, τ*].
  double no_degradation_until_s = 0.0;
  /// "better than the open loop up to about 80 ms": every J_i(τ)/J_i0 < 1 on [0, τ*].
  double better_than_open_loop_until_s = 0.0;
  /// "degradation beyond about 140 ms": the τ where J_1(τ)/J_1(0) reaches 2 (J_1 = first output).
  double accel_ratio_two_at_s = 0.0;
  double delay_margin_s = 0.0;  ///< exact delay margin of the closed loop
};
/// Throws std::invalid_argument on invalid arguments or steps <= 0.
RatioObservations ComputeRatioObservations(const DelayedPlant& plant, const PlantOutputs& outputs,
                                           const Eigen::MatrixXd& K, const roads::HarmonicRoadParams& road,
                                           double scan_step_s = 1e-3, double resolution_s = 1e-6);

/// Options of ComputeMonteCarloRatioCurves.
struct MonteCarloRatioOptions {
  /// Roughness levels S_g(Ω0), m³ (Figs. 10–12: 16, 64, 256, 1024 × 10⁻⁶). Each > 0 and finite.
  std::vector<double> Sg0_m3 = {16e-6, 64e-6, 256e-6, 1024e-6};
  /// Delays, s: ascending, distinct, the first 0 (the reference of J_i(τ)/J_i(0)).
  std::vector<double> tau_s;
  /// Everything of Eq. (32) but S_g(Ω0), which each level sets.
  roads::HarmonicRoadParams road;
  /// Runs (paper: 100), T (100 s), step, threads. Level l draws from base seed
  /// DrawSeed(monte_carlo.base_seed, l). Its progress callback is ignored.
  MonteCarloOptions monte_carlo;
  /// Called with (draws done, draws total) over every level. May be empty.
  std::function<void(int done, int total)> progress;
  bool IsValid(std::string* why) const;
};

/// One roughness level: q x (number of delays) matrices; NaN where the loop is unstable at τ
/// (decided from its exact stability intervals; no draws are run there) or a draw diverged.
struct MonteCarloRatioLevel {
  double Sg0_m3 = 0.0;
  std::uint64_t base_seed = 0;
  Eigen::MatrixXd rms;                 ///< closed-loop RMS sqrt(J_i(τ))
  Eigen::VectorXd open_loop_rms;       ///< sqrt(J_i0)
  Eigen::MatrixXd ratio_to_zero, ratio_to_zero_se;
  Eigen::MatrixXd ratio_to_open, ratio_to_open_se;
};

struct MonteCarloRatioCurves {
  std::vector<double> tau_s;
  std::vector<std::string> names;
  std::vector<MonteCarloRatioLevel> levels;
  int runs = 0;        ///< draws per (level, τ)
  int draws_total = 0; ///< simulated draws
  double wall_s = 0.0;
};

/// Throws std::invalid_argument on invalid arguments or options (naming the field).
MonteCarloRatioCurves ComputeMonteCarloRatioCurves(const DelayedPlant& plant, const PlantOutputs& outputs,
                                                   const Eigen::MatrixXd& K,
                                                   const MonteCarloRatioOptions& options);

}  // namespace tausynth::sim
