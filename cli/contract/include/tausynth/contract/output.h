#pragma once
// Machine output: the JSON envelope that every result carries (schema, versions, config hash,
// seeds), Eigen <-> JSON, and atomic writes (temp file + rename: a killed run never leaves a
// half-written result).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace tausynth::contract {

struct Config;

/// {"schema": "tausynth.<command>/1", "tausynth_version", "versions": {ipopt, nlopt, ceres, eigen,
/// fftw}, "config": path, "config_hash": "sha256:…", "seeds": [...]}.
nlohmann::json Envelope(const std::string& command, const Config& config,
                        const std::vector<uint64_t>& seeds = {});

/// The versions alone (also printed by `tausynth --version`).
nlohmann::json Versions();

nlohmann::json MatrixToJson(const Eigen::MatrixXd& M);  ///< array of rows
Eigen::MatrixXd MatrixFromJson(const nlohmann::json& j, const std::string& what);
nlohmann::json NumberOrNull(double v);  ///< null for a non-finite value (JSON has no inf/nan)

/// Write `text` to `path` atomically (roads::WriteFileAtomic: a temp file in the same folder,
/// flushed and fsync'ed, then renamed). Throws std::runtime_error naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& text);

/// Emit a JSON result: to `out_path` (atomically) if not empty, else to stdout if `to_stdout`
/// (--json with -o: the JSON goes to the file only).
void EmitJson(const nlohmann::json& j, const std::string& out_path, bool to_stdout);

}  // namespace tausynth::contract
