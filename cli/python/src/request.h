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

namespace tausynth::python {

/// request["config_path"] (LoadConfig), else the paper's defaults with request["plant"] (the
/// plant object of a design file, PlantFromJson).
contract::Config ConfigOf(const nlohmann::json& request);
/// request["solver"]: every field of contract::SolverSettings by its own name.
contract::SolverSettings SolverOf(const nlohmann::json& request);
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
