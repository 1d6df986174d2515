#include "tausynth/contract/search_json.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "tausynth/contract/common.h"
#include "tausynth/contract/design_report.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/validation_policy.h"

namespace tausynth::contract {
namespace {

// The synth options of a request: its probes, progress and stop go to the callers's callbacks.
synth::SearchOptions MakeSearchOptions(const Config& config, const SearchRequest& req) {
  synth::SearchOptions o;
  o.design = MakeDesignOptions(config, req.solver);
  // The search's time limit is the whole search's; each probe gets what is left of it.
  o.time_limit_s = o.design.time_limit_s;
  o.design.time_limit_s = 0.0;
  o.fixed_gain = req.K;
  o.method = req.method;
  o.algorithm = req.algorithm;
  o.tau_tolerance_s = req.tol_s;
  o.gamma_relative_tolerance = req.rel_tol;
  o.on_probe = req.on_probe;
  o.design.progress = req.progress;
  // The limit counts from here, and the validation of the result gets what is left of it.
  o.stop = req.stop.WithTimeLimit(o.time_limit_s);  // 0: no limit, the token as it is
  return o;
}

// The JSON of a search (DESIGN.md: quantity, best_certified, not_found_beyond, design, solves,
// wall_s), with the validated design and its conservatism.
nlohmann::json SearchToJson(const Config& config, const SearchRequest& req, const synth::SearchSummary& s,
                            const synth::StopToken& stop) {
  nlohmann::json j;
  j["quantity"] = synth::ToString(s.quantity);
  j["condition"] = s.condition;
  if (req.K) j["K"] = MatrixToJson(*req.K);
  j["best_certified"] = s.has_certified ? nlohmann::json(s.best_certified) : nlohmann::json(nullptr);
  j["not_found_beyond"] = s.has_bound ? nlohmann::json(s.not_found_beyond) : nlohmann::json(nullptr);
  j["bracket_width"] = NumberOrNull(s.Width());
  j["termination"] = synth::ToString(s.termination);
  j["message"] = s.message;
  // Why no probe ran: the plant allows no certified design (synth::Diagnose).
  j["diagnosis"] = s.design && !s.design->diagnosis.empty() ? nlohmann::json(s.design->diagnosis) : nlohmann::json(nullptr);
  j["algorithm"] = synth::ToString(s.algorithm);
  j["nlopt_result"] = s.nlopt_result;
  j["solves"] = s.solves;
  j["probe_count"] = s.probe_count();
  j["newton_steps"] = s.newton_steps;
  j["wall_s"] = s.wall_s;
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& p : s.probes)
    probes.push_back({{"value", p.value}, {"certified", p.certified}, {"margin", NumberOrNull(p.margin)},
                      {"solves", p.solves}, {"newton_steps", p.newton_steps}, {"wall_s", p.wall_s}, {"kind", p.kind}});
  j["probes"] = probes;
  if (s.design) {
    nlohmann::json d = DesignToJson(*s.design);
    if (req.progress) {
      // The validation and the true figures can take seconds: the caller's progress says so.
      synth::ProgressEvent ev;
      ev.kind = "stage";
      ev.detail = "validating the best design in the simulator and its true figures";
      req.progress(ev);
    }
    // The plant, so that `check` re-verifies the design from this file alone, as a design file.
    d["plant"] = PlantToJson(config.plant);
    if (HasProblemSections(config)) {
      // [controller] / [robust]: the design's fields as a design file has them (controller,
      // worst_case, robust; the validation of a gain loop and its true figures).
      AttachDesignFields(config, *s.design, nlohmann::json::array(), req.validate, &d, nullptr, stop);
      j["controller"] = d["controller"];
      j["worst_case"] = d["worst_case"];
      j["conservatism"] = DelayMarginConservatism(d);
      const nlohmann::json t = d.value("conservatism", nlohmann::json());
      if (t.is_object()) {
        if (j["conservatism"].is_null()) j["conservatism"] = nlohmann::json::object();
        j["conservatism"]["true_tau_limit_s"] = t["true_tau_limit_s"];
        j["conservatism"]["tau_bar_over_true_limit"] = t["tau_bar_over_true_limit"];
        j["conservatism"]["true_max_hinf_norm_refined"] = t["true_max_hinf_norm"];
      }
      j["design"] = d;
      return j;
    }
    if (req.validate) AttachValidation(config, *s.design, &d, nullptr, stop);
    j["conservatism"] = DelayMarginConservatism(d);
    // The ratios against the gain's true figures: τ̄ over the delay where the true norm reaches γ
    // (a τ̄ search), γ over the true worst-case norm on [0, τ̄].
    const nlohmann::json t = s.design->certified ? TrueNormJson(config, *s.design, stop) : nlohmann::json(nullptr);
    if (!t.is_null()) {
      if (j["conservatism"].is_null()) j["conservatism"] = nlohmann::json::object();
      j["conservatism"]["true_tau_limit_s"] = t["true_tau_limit_s"];
      j["conservatism"]["tau_bar_over_true_limit"] = t["tau_bar_over_true_limit"];
      j["conservatism"]["true_max_hinf_norm_refined"] = t["true_max_hinf_norm"];
      d["conservatism"] = t;
    }
    j["design"] = d;
  } else {
    j["design"] = nullptr;
    j["conservatism"] = nullptr;
    if (HasProblemSections(config)) {
      j["controller"] = nullptr;
      j["worst_case"] = nullptr;
    }
  }
  return j;
}

}  // namespace

nlohmann::json SearchMaxTauBar(const Config& config, const SearchRequest& req) {
  const synth::SearchOptions o = MakeSearchOptions(config, req);
  // [controller] / [robust]: the searches of the problem (output feedback, structure masks, a
  // plant set with one common functional), each probe a design of the problem and its certificate.
  const synth::SearchSummary s = HasProblemSections(config)
                                     ? synth::SearchMaxTauBar(ProblemOf(config), req.gamma, o)
                                     : synth::SearchMaxTauBar(ToSynthPlant(config.plant), req.gamma, o);
  nlohmann::json j = SearchToJson(config, req, s, o.stop);
  j["gamma"] = req.gamma;
  return j;
}

nlohmann::json SearchMinGamma(const Config& config, const SearchRequest& req) {
  const synth::SearchOptions o = MakeSearchOptions(config, req);
  const synth::SearchSummary s = HasProblemSections(config)
                                     ? synth::SearchMinGamma(ProblemOf(config), req.tau_bar_s, o)
                                     : synth::SearchMinGamma(ToSynthPlant(config.plant), req.tau_bar_s, o);
  nlohmann::json j = SearchToJson(config, req, s, o.stop);
  j["tau_bar_s"] = req.tau_bar_s;
  if (s.estimate)
    j["min_gamma_nlp"] = {{"gamma", NumberOrNull(s.estimate->gamma)}, {"certified", s.estimate->certified},
                          {"termination", synth::ToString(s.estimate->summary.termination)}};
  return j;
}

nlohmann::json Frontier(const Config& config, const SearchRequest& req, const std::function<void(int, int)>& progress) {
  const synth::SearchOptions o = MakeSearchOptions(config, req);
  const synth::FrontierSummary f =
      synth::Frontier(ToSynthPlant(config.plant), Linspace(0.0, req.tau_bar_max_s, req.points), o, progress);
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : f.points) {
    const synth::DesignResult& r = p.design;
    nlohmann::json d = DesignToJson(r);
    if (req.validate && r.certified) AttachValidation(config, r, &d, nullptr, o.stop);
    nlohmann::json pt = {{"tau_bar_s", p.tau_bar_s}, {"gamma_min", NumberOrNull(r.gamma)}, {"certified", r.certified},
                         {"method", r.method}};
    // The interval [0, certified_tau_bar_s] the point's design is certified on: beyond tau_bar_s
    // where the right neighbour's design stands for a point (the frontier is nondecreasing).
    pt["certified_tau_bar_s"] = NumberOrNull(r.tau_bar_s);
    pt["conservatism"] = DelayMarginConservatism(d);
    pt["design"] = d;
    points.push_back(pt);
  }
  nlohmann::json j;
  j["quantity"] = "frontier";
  j["condition"] = f.condition;
  j["termination"] = f.time_limit ? "time_limit" : "completed";
  j["points"] = points;
  j["certified_points"] = f.certified_points;
  j["diagnosis"] = !f.points.empty() && !f.points[0].design.diagnosis.empty() ? nlohmann::json(f.points[0].design.diagnosis)
                                                                             : nlohmann::json(nullptr);
  j["solves"] = f.solves;
  j["wall_s"] = f.wall_s;
  return j;
}

std::string FrontierCsv(const nlohmann::json& f) {
  std::ostringstream s;
  s.precision(10);
  s << "tau_bar_s,gamma_min,certified,method,delay_margin_s,true_hinf_max,tau_bar_over_delay_margin,gamma_over_true_norm,certified_tau_bar_s\n";
  for (const auto& p : f["points"]) {
    auto num = [](const nlohmann::json& v) { return v.is_null() ? std::string("") : v.dump(); };
    const auto& c = p["conservatism"];
    s << p["tau_bar_s"].get<double>() << "," << num(p["gamma_min"]) << "," << (p["certified"].get<bool>() ? 1 : 0)
      << "," << p["method"].get<std::string>() << "," << (c.is_null() ? "" : num(c["delay_margin_s"])) << ","
      << (c.is_null() ? "" : num(c["max_true_hinf_norm"])) << ","
      << (c.is_null() ? "" : num(c["tau_bar_over_delay_margin"])) << ","
      << (c.is_null() ? "" : num(c["gamma_over_true_norm"])) << ","
      << num(p.value("certified_tau_bar_s", nlohmann::json())) << "\n";
  }
  return s.str();
}

}  // namespace tausynth::contract
