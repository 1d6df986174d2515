// The design commands of the module: the plant, design, certify, the searches, the frontier and
// check, each through the file contract as the command line runs them (cli/src/*_command.cc).

#include "call.h"
#include "request.h"
#include "tausynth/contract/controller_analysis.h"
#include "tausynth/contract/design_check.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_report.h"
#include "tausynth/contract/design_text.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/contract/search_json.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::python {
namespace {

using nlohmann::json;

// The plant object with the request's measured output y = C2 x, if it has one.
json WithC2(json plant, const json& req) {
  if (req.contains("C2") && !req["C2"].is_null()) plant["C2"] = req["C2"];
  return plant;
}

// {"kind": "matrices", A, B1, B2, C1, D12} | {"kind": "quarter_car", "quarter_car": {ms, ...},
// alpha, beta} | {"kind": "config", "config_path"} | {"kind": "design_file", "plant": a design
// file's plant object, "where"} -> {"plant": the design file's plant object,
// "design": the config's [design] values, "gain": [gain] K or null}.
json PlantCommand(const json& req, const CallContext&) {
  contract::Config c = contract::DefaultConfig();
  const std::string kind = req.at("kind");
  if (kind == "config") {
    c = contract::LoadConfig(req.at("config_path").get<std::string>());
  } else if (kind == "design_file") {
    c.plant = contract::PlantFromJson(req.at("plant"), req.value("where", std::string("plant")));
  } else if (kind == "quarter_car") {
    for (auto it = req.at("quarter_car").begin(); it != req.at("quarter_car").end(); ++it)
      contract::SetQuarterCarParam(it.key(), it.value().get<double>(), &c.plant.quarter_car);
    std::string why;
    if (!c.plant.quarter_car.IsValid(&why)) throw std::invalid_argument(why + " (SI units: kg, N/m, N s/m)");
    c.plant.alpha = req.at("alpha");
    c.plant.beta = req.at("beta");
    c.plant.dynamics = sim::QuarterCarPlant(c.plant.quarter_car);
    c.plant.physical = sim::QuarterCarOutputs(c.plant.quarter_car);
    c.plant.performance = sim::QuarterCarPerformance(c.plant.quarter_car, c.plant.alpha, c.plant.beta);
    if (req.contains("C2") && !req["C2"].is_null()) {
      c.plant.C2 = contract::MatrixFromJson(req["C2"], "C2");
      if (c.plant.C2.cols() != c.plant.dynamics.n() || c.plant.C2.rows() < 1)
        throw std::invalid_argument("C2: expected shape (py, n) = (py, " + std::to_string(c.plant.dynamics.n()) + ") with py >= 1");
    }
  } else {
    json p = {{"type", "matrices"}};
    for (const char* key : {"A", "B1", "B2", "C1", "D12"}) p[key] = req.at(key);
    c.plant = contract::PlantFromJson(WithC2(p, req), "plant");
  }
  json out;
  out["plant"] = contract::PlantToJson(c.plant);
  out["design"] = {{"method", c.design.method}, {"gamma", c.design.gamma}, {"tau_bar_s", c.design.tau_bar_s},
                   {"order", c.design.order}, {"pieces", c.design.pieces}, {"min_margin", c.design.min_margin}};
  out["gain"] = c.gain ? contract::MatrixToJson(*c.gain) : json(nullptr);
  // A config's [controller] and [robust] (problem_config.h), which its designs use.
  out["controller_type"] = c.controller.present ? json(synth::ToString(c.controller.spec.type)) : json(nullptr);
  out["robust"] = c.robust.present;
  return out;
}

// As `tausynth design`: {"file": the design file, "brief": its one-line text, "consistent",
// "below_target"}.
json DesignCommand(const json& req, const CallContext& ctx) {
  const contract::Config config = ConfigOf(req);
  const contract::SolverSettings s = SolverOf(req);
  const std::string method = req.at("method");
  const bool min_gamma = req.value("min_gamma", false);
  // [controller] and [robust] (output feedback, structure, plant sets), as `tausynth design`.
  const bool problem_mode = contract::HasProblemSections(config);
  if (problem_mode) contract::CheckProblemMethod(config, method, false);
  if (config.controller.given)
    throw std::invalid_argument("controller: a given controller (F, or Ac, Bc, Cc, Dc) is analysed by analyze and "
                                "certified by certify; design finds one (give its type, order and structure only)");
  const synth::Plant plant = contract::ToSynthPlant(config.plant);
  synth::DesignOptions opts = contract::MakeDesignOptions(config, s);
  if (req.contains("min_margin") && req["min_margin"].is_number()) opts.min_certificate_margin = req["min_margin"];
  opts.stop = ctx.stop;
  opts.progress = ctx.progress;
  const double gamma = req.at("gamma"), tau_bar = req.at("tau_bar");
  IpoptTurn turn(s);
  synth::DesignResult r;
  json cells, gain_design;
  if (problem_mode) {
    const synth::Problem problem = contract::ProblemOf(config);
    if (min_gamma && !config.robust.intervals.empty()) {
      // As `tausynth design`: the gains designed at tau_bar and slightly beyond, certified by cells.
      r = contract::DesignMinGammaOverCells(config, method, tau_bar, opts, &cells, &gain_design);
    } else {
      r = min_gamma ? synth::DesignMinGamma(problem, method, tau_bar, opts)
                    : synth::Design(problem, method, gamma, tau_bar, opts);
      if (contract::CellCount(config) > 1 && !ctx.stop.StopRequested())
        r = contract::CertifyCells(config, method, r, min_gamma, gamma, tau_bar, opts, &cells);
    }
  } else {
    r = min_gamma ? synth::DesignMinGamma(plant, method, tau_bar, opts) : synth::Design(plant, method, gamma, tau_bar, opts);
  }
  turn.Release();
  if (ctx.stop.StopRequested()) return json(nullptr);  // interrupted: nothing to report
  contract::DesignReportOptions ro;
  ro.seed = s.seed;
  ro.validate = req.value("validate", true);
  ro.min_gamma = min_gamma;
  ro.min_margin = opts.min_certificate_margin;
  ro.cells = cells;
  ro.gain_design = gain_design;
  const contract::DesignReport report = contract::MakeDesignReport(config, r, ro);
  return {{"file", report.file}, {"brief", contract::DesignBrief(report.file)}, {"consistent", report.consistent},
          {"below_target", report.below_target}};
}

// As `tausynth analyze --certify`: the certificate of a given gain, or with [controller] /
// [robust] of the given controller over the plant set.
json CertifyCommand(const json& req, const CallContext& ctx) {
  const contract::Config config = ConfigOf(req);
  const contract::SolverSettings s = SolverOf(req);
  json j = contract::Envelope("certify", config, {s.seed});
  IpoptTurn turn(s);
  if (contract::HasProblemSections(config)) {
    const std::string method = req.at("method");
    contract::CheckProblemMethod(config, method, false);
    synth::DesignOptions opts = contract::MakeDesignOptions(config, s);
    opts.stop = ctx.stop;
    opts.progress = ctx.progress;
    bool certified = false;
    j["certify"] = contract::CertifyControllerJson(config, method, ControllerOf(config, req), req.at("gamma"),
                                                   req.at("tau_bar"), opts, &certified);
    j["certified"] = certified;
  } else {
    contract::CertifyGainJson(config, MatrixOf(req, "K"), req.at("tau_bar"), req.at("gamma"), &j, req.at("method"), s,
                              ctx.stop, ctx.progress);
  }
  if (ctx.stop.StopRequested()) return json(nullptr);  // interrupted: nothing to report
  return j;
}

contract::SearchRequest SearchRequestOf(const json& req, const CallContext& ctx) {
  contract::SearchRequest r;
  if (req.contains("K") && !req["K"].is_null()) r.K = MatrixOf(req, "K");
  r.gamma = req.value("gamma", r.gamma);
  r.tau_bar_s = req.value("tau_bar", r.tau_bar_s);
  r.tau_bar_max_s = req.value("tau_bar_max", r.tau_bar_max_s);
  r.points = req.value("points", r.points);
  r.tol_s = req.value("tol", r.tol_s);
  r.rel_tol = req.value("rel_tol", r.rel_tol);
  if (!synth::FromString(req.value("algorithm", std::string("nlopt")), &r.algorithm))
    throw std::invalid_argument("algorithm: expected 'nlopt' or 'bisection'");
  r.method = req.value("method", r.method);
  r.solver = SolverOf(req);
  r.validate = req.value("validate", true);
  r.progress = ctx.progress;
  r.stop = ctx.stop;
  return r;
}

// As `tausynth search --max-tau-bar / --min-gamma / --frontier`.
json SearchCommand(const std::string& what, const json& req, const CallContext& ctx) {
  const contract::Config config = ConfigOf(req);
  // The command line's search takes [controller] / [robust] (its flag checks are the command's).
  contract::RefuseProblemSections(config, "the Python search (use `tausynth search`)");
  const contract::SearchRequest r = SearchRequestOf(req, ctx);
  json j = contract::Envelope("search", config, {r.solver.seed});
  IpoptTurn turn(r.solver);
  j.update(what == "max_tau_bar" ? contract::SearchMaxTauBar(config, r)
           : what == "min_gamma" ? contract::SearchMinGamma(config, r)
                                 : contract::Frontier(config, r));
  turn.Release();
  if (ctx.stop.StopRequested()) return json(nullptr);
  j["plant"] = contract::PlantToJson(config.plant);
  return j;
}

// As `tausynth check`: the report, with the counts.
json CheckCommand(const json& req, const CallContext& ctx) {
  contract::CheckRequest c;
  c.design_path = req.at("path");
  c.config_path = req.value("config_path", std::string());
  c.min_margin = req.value("min_margin", 0.0);
  c.validate = req.value("validate", false);
  c.eps = req.value("eps", c.eps);
  c.stop = ctx.stop;
  c.progress = ctx.progress;
  const contract::CheckOutcome out = contract::RunChecks(c);
  if (ctx.stop.StopRequested()) return json(nullptr);  // interrupted: the report is incomplete
  json j = out.report;
  j["passed_count"] = out.passed - out.allowed;
  j["failed_count"] = out.failed;
  return j;
}

// The command line's one-line summary of a design or a search (design_text.h).
json BriefCommand(const json& req, const CallContext&) {
  const json& d = req.at("design");
  return d.contains("quantity") ? contract::SearchBrief(d) : contract::DesignBrief(d);
}

}  // namespace

void RegisterDesignCommands() {
  Register("plant", PlantCommand);
  Register("design", DesignCommand);
  Register("certify", CertifyCommand);
  Register("search_max_tau_bar", [](const json& r, const CallContext& c) { return SearchCommand("max_tau_bar", r, c); });
  Register("search_min_gamma", [](const json& r, const CallContext& c) { return SearchCommand("min_gamma", r, c); });
  Register("frontier", [](const json& r, const CallContext& c) { return SearchCommand("frontier", r, c); });
  Register("check", CheckCommand);
  Register("brief", BriefCommand);
}

}  // namespace tausynth::python
