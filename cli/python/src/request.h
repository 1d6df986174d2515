#pragma once
// Reading a request of the Python layer: the plant (design-file form, or a config file), the
// solver settings, matrices.

#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/synth/controller.h"

namespace tausynth::python {

/// request["config_path"] (LoadConfig), else the paper's defaults with request["plant"] (the
/// plant object of a design file, PlantFromJson).
/// With request["controller"] / request["robust"]: the [controller] / [robust] tables of a config
/// (their TOML keys, as JSON), read by the file contract (ApplyProblem).
contract::Config ConfigOf(const nlohmann::json& request);
/// Reads request["controller"] and request["robust"] into the config as LoadConfig reads a config's
/// [controller] and [robust] (contract::LoadProblemSections: the same checks, the same errors, the
/// file named "(python)"); a config that has the section already refuses it.
void ApplyProblem(const nlohmann::json& request, contract::Config* config);
/// request["solver"]: every field of contract::SolverSettings by its own name.
contract::SolverSettings SolverOf(const nlohmann::json& request);
/// The controller a call analyses or certifies: state feedback by request["K"], or the given
/// output feedback of [controller] (F, or Ac, Bc, Cc, Dc), checked against the plant.
synth::Controller ControllerOf(const contract::Config& config, const nlohmann::json& request);
Eigen::MatrixXd MatrixOf(const nlohmann::json& request, const char* key);
std::vector<double> DoublesOf(const nlohmann::json& request, const char* key);

/// Holds the Ipopt turn (ipopt_turn.h) while the settings select the Ipopt backend.
class IpoptTurn {
 public:
  explicit IpoptTurn(const contract::SolverSettings& settings);
  void Release();

 private:
  std::unique_lock<std::mutex> lock_;
};

}  // namespace tausynth::python
