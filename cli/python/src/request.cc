// Reading a request of the Python layer (request.h).

#include "request.h"

#include <toml++/toml.h>

#include "tausynth/contract/ipopt_turn.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/toml_reader.h"

namespace tausynth::python {
namespace {

void Push(toml::array* a, const nlohmann::json& v);

// A JSON value as the TOML node a config would hold (objects as tables, arrays of objects as
// arrays of tables), so that the file contract reads it as it reads a config.
void Insert(toml::table* t, const std::string& key, const nlohmann::json& v) {
  if (v.is_object()) {
    toml::table sub;
    for (auto it = v.begin(); it != v.end(); ++it) Insert(&sub, it.key(), it.value());
    t->insert(key, std::move(sub));
  } else if (v.is_array()) {
    toml::array a;
    for (const auto& x : v) Push(&a, x);
    t->insert(key, std::move(a));
  } else if (v.is_boolean()) {
    t->insert(key, v.get<bool>());
  } else if (v.is_number_integer()) {
    t->insert(key, v.get<int64_t>());
  } else if (v.is_number()) {
    t->insert(key, v.get<double>());
  } else if (v.is_string()) {
    t->insert(key, v.get<std::string>());
  } else {
    throw std::invalid_argument(key + ": null is not a value");
  }
}

void Push(toml::array* a, const nlohmann::json& v) {
  toml::table holder;
  Insert(&holder, "v", v);
  a->push_back(std::move(*holder.get("v")));
}

}  // namespace

void ApplyProblem(const nlohmann::json& req, contract::Config* c) {
  toml::table root;
  for (const char* key : {"controller", "robust"}) {
    if (!req.contains(key) || req[key].is_null()) continue;
    if (c->controller.present && std::string(key) == "controller")
      throw std::invalid_argument("controller: the config " + c->path + " has a [controller] already (give one of them)");
    if (c->robust.present && std::string(key) == "robust")
      throw std::invalid_argument("robust: the config " + c->path + " has a [robust] already (give one of them)");
    Insert(&root, key, req[key]);
  }
  if (root.empty() && c->path != "(python)") return;  // a config's sections are read already
  if (c->path != "(python)") {
    // A config's [plant]: what it fixes cannot be an interval of the plant set.
    const toml::table file = contract::ParseTomlFile(c->path);
    if (const toml::table* plant = file["plant"].as_table()) root.insert("plant", *plant);
  }
  contract::LoadProblemSections(c->path, root, c);
}

contract::Config ConfigOf(const nlohmann::json& req) {
  if (req.contains("config_path") && req["config_path"].is_string()) {
    contract::Config c = contract::LoadConfig(req["config_path"].get<std::string>());
    ApplyProblem(req, &c);
    return c;
  }
  contract::Config c = contract::DefaultConfig();
  c.path = "(python)";
  c.plant = contract::PlantFromJson(req.at("plant"), "plant");
  ApplyProblem(req, &c);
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

synth::Controller ControllerOf(const contract::Config& c, const nlohmann::json& req) {
  const synth::ControllerType type = c.controller.spec.type;
  const bool has_K = req.contains("K") && !req["K"].is_null();
  synth::Controller controller;
  if (type == synth::ControllerType::kState) {
    if (!has_K) throw std::invalid_argument("K: required (the state-feedback gain, m x n)");
    controller = synth::Controller::State(MatrixOf(req, "K"));
  } else {
    if (has_K)
      throw std::invalid_argument("K: is a state-feedback gain; a " + synth::ToString(type) +
                                  " controller is given in the controller (F, or Ac, Bc, Cc, Dc)");
    if (req.contains("given") && !req["given"].is_null()) {
      // The matrices of a controller of the config's [controller] type (as `analyze --gain F`).
      if (c.controller.given)
        throw std::invalid_argument("controller: the config " + c.path + " gives the controller already (give one of them)");
      const nlohmann::json& g = req["given"];
      controller = type == synth::ControllerType::kStaticOutput
                       ? synth::Controller::StaticOutput(MatrixOf(g, "F"))
                       : synth::Controller::DynamicOutput(MatrixOf(g, "Ac"), MatrixOf(g, "Bc"), MatrixOf(g, "Cc"),
                                                          MatrixOf(g, "Dc"));
    } else if (c.controller.given) {
      controller = *c.controller.given;
    } else {
      throw std::invalid_argument("controller: give the " + synth::ToString(type) + " controller to analyse (" +
                                  (type == synth::ControllerType::kStaticOutput ? "F" : "Ac, Bc, Cc, Dc") + ")");
    }
  }
  std::string why;
  if (!controller.IsValid(contract::ToSynthPlant(c.plant), &why, &c.controller.spec))
    throw std::invalid_argument("controller: " + why);
  return controller;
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
