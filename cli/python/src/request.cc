// Reading a request of the Python layer (request.h).

#include "request.h"

#include "tausynth/contract/ipopt_turn.h"
#include "tausynth/contract/output.h"

namespace tausynth::python {

contract::Config ConfigOf(const nlohmann::json& req) {
  if (req.contains("config_path") && req["config_path"].is_string())
    return contract::LoadConfig(req["config_path"].get<std::string>());
  contract::Config c = contract::DefaultConfig();
  c.path = "(python)";
  c.plant = contract::PlantFromJson(req.at("plant"), "plant");
  return c;
}

contract::SolverSettings SolverOf(const nlohmann::json& req) {
  contract::SolverSettings s;
  if (!req.contains("solver")) return s;
  const nlohmann::json& j = req["solver"];
  s.max_iterations = j.value("max_iterations", s.max_iterations);
  s.random_starts = j.value("random_starts", s.random_starts);
  s.seed = j.value("seed", s.seed);
  s.brl_seed = j.value("brl_seed", s.brl_seed);
  s.paper_seeds = j.value("paper_seeds", s.paper_seeds);
  s.print_level = j.value("print_level", s.print_level);
  s.solver = j.value("solver", s.solver);
  s.time_limit_s = j.value("time_limit_s", s.time_limit_s);
  s.order = j.value("order", s.order);
  s.pieces = j.value("pieces", s.pieces);
  return s;
}

Eigen::MatrixXd MatrixOf(const nlohmann::json& req, const char* key) { return contract::MatrixFromJson(req.at(key), key); }

std::vector<double> DoublesOf(const nlohmann::json& req, const char* key) {
  std::vector<double> v;
  if (req.contains(key) && req[key].is_array())
    for (const auto& x : req[key]) v.push_back(x.get<double>());
  return v;
}

IpoptTurn::IpoptTurn(const contract::SolverSettings& s) : lock_(contract::IpoptMutex(), std::defer_lock) {
  if (s.solver == "ipopt") lock_.lock();
}

void IpoptTurn::Release() {
  if (lock_.owns_lock()) lock_.unlock();
}

}  // namespace tausynth::python
