#pragma once
// The TOML config: one file from which the CLI builds both sides, the simulator's physical plant
// (sim) and the synthesizer's generalised plant (synth). See data/quarter_car.toml for a
// commented example of every key.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <toml++/toml.h>

#include "tausynth/contract/problem_config.h"
#include "tausynth/roads/two_slope_psd.h"
#include "tausynth/sim/delayed_plant.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::contract {

/// [plant] and [weights].
struct PlantConfig {
  std::string type = "quarter_car";  ///< "quarter_car" or "matrices"
  sim::QuarterCarParams quarter_car; ///< used when type = "quarter_car"
  double alpha = 21.0;               ///< Eq. (5) weight on the suspension deflection
  double beta = 42.0;                ///< Eq. (5) weight on the tyre deflection
  sim::DelayedPlant dynamics;        ///< A, B1, B2 (Eq. 3 or the config's matrices)
  sim::PlantOutputs physical;        ///< outputs for simulate / rms / tables
  sim::PlantOutputs performance;     ///< z = C1 x + D12 u(t − τ) (Eq. 5); q = 0 if none given
  /// [plant] C2: the measured output y = C2 x of an output-feedback controller (py x n); empty:
  /// every state is measured (C2 = I, the paper's case).
  Eigen::MatrixXd C2;
  int C2_line = 0;
};

/// [design].
struct DesignConfig {
  bool present = false;
  std::string method = "theorem1";  ///< "theorem1", "brl" or "bessel_legendre"
  double gamma = 11.0;              ///< H∞ level
  double tau_bar_s = 0.026;         ///< delay bound, s
  int order = 3;                    ///< bessel_legendre: order N of the hierarchy
  int pieces = 0;                   ///< bessel_legendre: pieces of [0, τ̄] (0 = automatic)
  /// The certificate margin a design must reach (`check --min-margin`); 0 = certified is enough.
  /// Used by `design` only (min_margin_line != 0 when given).
  double min_margin = 0.0;
  /// Lines of the [design] header and of its keys (the header's when a key is absent; 0 without
  /// [design]), for messages that blame a config value.
  int line = 0, method_line = 0, gamma_line = 0, tau_bar_line = 0, min_margin_line = 0;
};

/// [simulation]: the time-domain runs.
struct SimulationConfig {
  double dt_s = 1e-3;     ///< fixed step
  double t_end_s = 0.0;   ///< 0: a default per road (bump: 3 s; random: T)
  int threads = 0;        ///< 0: all cores
  uint64_t seed = 1;      ///< base seed of the random roads
  int runs = 100;         ///< Monte Carlo draws (Section 5.2)
};

/// [road]: what drives simulate / rms / tables.
struct RoadConfig {
  std::string type = "random";        ///< "random" (Eq. 32), "bump" (Eq. 30), "profile" (CSV); "fitted" loads as "random"
  // Eq. (30).
  double bump_height_m = 0.1;
  double bump_length_m = 2.0;
  double bump_speed_m_s = 12.5;
  // Eqs. (31)-(32).
  roads::TwoSlopePsd psd;             ///< S_g(Ω0), n1, n2, Ω0
  double speed_m_s = 20.0;            ///< v0
  double segment_length_m = 100.0;    ///< l
  int harmonics = 200;                ///< Nf
  double duration_s = 100.0;          ///< T of Eqs. (33)-(35)
  // A measured profile (type = "profile"): CSV of distance_m, elevation_m.
  std::string profile_path;
  std::string model_path;             ///< type = "fitted": the fit JSON the PSD came from
  int line = 0;                       ///< line of the [road] header, for messages
};

/// [sweep]: the grid of `tausynth sweep` (each list may be omitted: then the single value of
/// [design] / [weights] / [plant] is used). Every list is strictly a set: a duplicate value is an
/// error, so that a grid point is never solved twice.
struct SweepConfig {
  bool present = false;
  int line = 0;                                ///< of the [sweep] header, for messages
  std::vector<double> gamma, alpha, beta, tau_bar_s;
  /// Quarter-car parameter axes (keys ms, mu, ks, cs, kt, ct in SI), in that order; only the
  /// parameters given as lists.
  std::vector<std::pair<std::string, std::vector<double>>> plant;
  std::string method;          ///< empty: [design] method
  /// "design" (a design per point), "max_tau_bar" (the largest certified tau_bar per point, no
  /// tau_bar list) or "min_gamma" (the smallest certified gamma per point, no gamma list).
  std::string mode = "design";
  bool fixed_gain = false;     ///< analyse [gain] K (Theorem 1 with K fixed) instead of designing
  double tau_bar_tol_s = 1e-4; ///< max_tau_bar: bracket width, s
  double gamma_rel_tol = 1e-3; ///< min_gamma: relative bracket width
};

struct Config {
  std::string path;
  std::string sha256;                 ///< of the file's bytes
  PlantConfig plant;
  std::optional<Eigen::MatrixXd> gain;  ///< [gain] K, m x n
  DesignConfig design;
  SimulationConfig simulation;
  RoadConfig road;
  SweepConfig sweep;
  ControllerConfig controller;        ///< [controller] (problem_config.h)
  RobustConfig robust;                ///< [robust]
  int gain_line = 0;                  ///< of the [gain] header (0 without it)
};

/// Load and validate a config; every problem is an InputError naming file, line and key.
Config LoadConfig(const std::string& path);

/// Set one quarter-car parameter by its config key (ms, mu, ks, cs, kt, ct; SI units).
/// Throws std::invalid_argument for another key.
void SetQuarterCarParam(const std::string& key, double value, sim::QuarterCarParams* q);

/// Fill a matrix plant's derived outputs from dynamics and performance.C/D: performance.E, names
/// and units (z1, z2, ...), and the physical outputs (the performance outputs, then the states,
/// then the inputs). Used for type = "matrices" and for plants read back from a design file.
void CompleteMatrixPlantOutputs(PlantConfig* plant);

/// A config with every default (the paper's quarter car), for commands run without --config.
Config DefaultConfig();

}  // namespace tausynth::contract
