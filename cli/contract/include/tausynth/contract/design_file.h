#pragma once
/// \file design_file.h
/// The bridge between the config and synth, and the JSON form of a design (the contract fields:
/// certified, method, gamma, tau_bar_s, K, margin {raw, relative}, certificate {matrices},
/// validation {delay_margin_s, max_hinf_norm, stable_on_grid}): writing a design and reading one
/// back for its re-verification.

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/contract/validation.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stored_design.h"

namespace CLI {
class App;
}

namespace tausynth::contract {

/// The generalised plant of Eq. (4) from the config: A, B1, B2, and z = C1 x + D12 u(t − τ).
synth::Plant ToSynthPlant(const PlantConfig& plant);

/// From this many states on, "auto" is CSDP when the build has it (else the barrier). Measured
/// (whole commands, 2-core machine): on the 8-state half car the decentralised static output
/// design (data/examples/half_car_decentralised.toml) takes 40 s with CSDP against 187 s with the
/// barrier, the Theorem 1 max τ̄ at γ = 8 34 s against 60 s and its min γ at 20 ms 12.6 s against
/// 16 s; scale_bench's Bessel–Legendre certificates at 8 states are 3 to 5 times faster with CSDP;
/// on the 12-state half car with a seat and actuator lags a Theorem 1 design at γ = 20,
/// τ̄ = 20 ms takes 7.7 s against 11.2 s and its min γ 65 s against 104 s, at about half the
/// memory. At 4 states the barrier is as fast or faster (the paper's searches: 0.80 s each).
inline constexpr int kAutoSdpStates = 8;
/// The backend "auto" stands for on a plant of n states.
synth::Backend AutoBackend(int n);

/// The solver settings of design, search and sweep (the command line's solver flags, Python's
/// keyword arguments). Every field is used as given (checked by MakeDesignOptions).
struct SolverSettings {
  int max_iterations = 300;
  int random_starts = 2;
  uint64_t seed = 1;
  bool brl_seed = true;
  bool paper_seeds = true;  ///< quarter car: also start from the published gains
  int print_level = 0;
  /// "auto" (default): AutoBackend of the plant's state count; "barrier": convex subproblems by
  /// the dense log-barrier Newton method, Theorem 1 by alternating them; "ipopt": the NLP over
  /// Cholesky and slack factors, solved by Ipopt; "csdp", "dsdp", "sdpa": the convex subproblems
  /// by an SDP library (synth::Backend).
  std::string solver = "auto";
  /// --time-limit in s (0 = none): of the design; search: of the whole search; sweep: of each point.
  double time_limit_s = 0.0;
  /// --memory-limit in GB (> 0): the most one backend solve may need (estimated before it runs);
  /// unset = synth::DefaultMemoryLimitBytes() (4 GiB or half the RAM).
  std::optional<double> memory_limit_gb;
  /// bessel_legendre: the order N and the number of pieces (0 = automatic); −1 = [design] order /
  /// pieces of the config.
  int order = -1;
  int pieces = -1;
};
/// The synth options of the settings and the config (seed gains: the published ones for the
/// quarter car, and [gain] K). Throws UsageError naming the flag for an invalid value.
synth::DesignOptions MakeDesignOptions(const Config& config, const SolverSettings& settings);
/// The backend of a --solver name (synth::BackendFromString; "auto" is AutoBackend of the plant
/// and not taken here); throws UsageError naming --solver for an unknown name or a backend this
/// build lacks.
synth::Backend ParseSolver(const std::string& name);
/// "barrier, ipopt, csdp, dsdp (not built), …": the backends of this build, for help and errors.
std::string SolverAvailability();

/// The plant a design was made for, as a design file embeds it (DESIGN.md: a design file is
/// self-contained): {"type", "A", "B1", "B2", "C1", "D12"} (the matrices synth worked on, original
/// coordinates), and for a quarter car also "quarter_car" {ms, mu, ks, cs, kt, ct} and "weights"
/// {alpha, beta}.
nlohmann::json PlantToJson(const PlantConfig& plant);
/// The plant back from PlantToJson's object, with the outputs validation needs (the physical
/// outputs from the quarter-car parameters, or those of a matrix plant). `where` names the file
/// (and line) in errors; throws InputError for a malformed object.
PlantConfig PlantFromJson(const nlohmann::json& j, const std::string& where);
/// Largest |a - b| / max(1, |a|) over A, B1, B2, C1, D12 of two plants (infinity if the sizes
/// differ): how far a design file's plant is from a config's.
double PlantDistance(const synth::Plant& a, const synth::Plant& b);

/// The design's JSON object (no envelope). Validation is added by the caller
/// (validation_policy.h).
nlohmann::json DesignToJson(const synth::DesignResult& r);

/// The fields of a design's JSON object that its certificate is rebuilt from, on `plant` (the
/// plant the file embeds, or the config's). `where` names the file (and line). Throws InputError
/// naming the key for a missing or malformed field.
synth::StoredDesign StoredDesignFromJson(const nlohmann::json& d, const PlantConfig& plant, const std::string& where);

}  // namespace tausynth::contract
