// Results over a plant set and for output feedback (problem_results.h).

#include "tausynth/contract/problem_results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {

synth::DesignResult CertifyCells(const Config& config, const std::string& method, const synth::DesignResult& design,
                                 bool min_gamma, double gamma, double tau_bar_s, const synth::DesignOptions& options,
                                 nlohmann::json* cells_json) {
  *cells_json = nlohmann::json::array();
  if (!design.diagnosis.empty()) return design;
  const synth::Controller& c = design.controller;
  if (!c.IsValid(ToSynthPlant(config.plant), nullptr)) return design;
  synth::DesignResult out = design;
  out.certified = true;
  out.certificate.clear();
  out.checks.clear();
  out.certificate_message.clear();
  double worst_gamma = 0.0;
  std::string failed;
  const int n = CellCount(config);
  for (int i = 0; i < n; ++i) {
    const synth::Problem pb = ProblemOf(config, i);
    // The cell's true worst case (its corners and grid) is the floor of its min-gamma bisection:
    // no certificate goes below it.
    const double floor = synth::EvaluateWorstCase(pb.set, c, tau_bar_s, 5).norm;
    // The order is raised (as the design's certification does, TrueNormOptions::max_order) until
    // the cell's gamma is within gamma_tolerance of that floor, or it certifies at gamma.
    synth::DesignResult rc;
    synth::DesignOptions oc = options;
    const int top = std::max(options.order, options.true_norm.max_order);
    for (; oc.order <= top; ++oc.order) {
      synth::DesignResult t = min_gamma ? synth::CertifyMinGamma(pb, method, c, tau_bar_s, oc, nullptr,
                                                                 std::isfinite(floor) ? floor : 0.0)
                                        : synth::Certify(pb, method, c, gamma, tau_bar_s, oc);
      out.summary.Accumulate(t.summary);
      out.summary.wall_time_s += t.summary.wall_time_s;
      const bool better = t.certified && (!rc.certified || t.gamma < rc.gamma);
      if (better || oc.order == options.order) rc = std::move(t);
      if (rc.certified && (!min_gamma || !std::isfinite(floor) ||
                           rc.gamma <= floor * (1.0 + options.true_norm.gamma_tolerance)))
        break;
    }
    nlohmann::json e = DesignToJson(rc);
    nlohmann::json cell = {{"index", i},
                           {"certified", rc.certified},
                           {"gamma", e["gamma"]},
                           {"order", rc.order},
                           {"breakpoints_s", rc.breakpoints_s},
                           {"certificate", e["certificate"]},
                           {"certificate_margin", e["certificate_margin"]},
                           {"certificate_message", rc.certificate_message},
                           {"robust", PlantSetToJson(pb.set, rc.certified ? "hull" : "")}};
    cells_json->push_back(cell);
    for (synth::CertificateCheck k : rc.checks) {
      k.name = "cell" + std::to_string(i) + "." + k.name;
      out.checks.push_back(k);
    }
    if (!rc.certified) {
      out.certified = false;
      failed += (failed.empty() ? "" : ", ") + std::string("cell ") + std::to_string(i) + " (" + pb.set.description + ")";
    } else {
      worst_gamma = std::max(worst_gamma, rc.gamma);
    }
  }
  if (min_gamma && out.certified) out.gamma = worst_gamma;
  if (!min_gamma) out.gamma = gamma;
  out.set_claim = out.certified ? "hull" : "";
  out.certificate_message = out.certified ? "" : "not certified in " + failed;
  if (out.true_norm && std::isfinite(out.gamma)) out.true_norm->gamma = out.gamma;
  return out;
}

nlohmann::json WorstCaseJson(const Config& config, const synth::DesignResult& r) {
  if (r.worst_case) return WorstCaseToJson(*r.worst_case);
  synth::WorstCase w;  // one plant: its worst delay on [0, tau_bar]
  w.label = "nominal";
  if (r.true_norm) {
    w.tau_s = r.true_norm->tau_at_max_s;
    w.norm = r.true_norm->max_norm;
    return WorstCaseToJson(w);
  }
  // A state-feedback design of Theorem 1 or the BRL: sim's exact norm of its loop u = K x(t - tau)
  // at 21 delays of [0, tau_bar] (one, tau = 0, for the BRL), refined around the largest.
  const synth::Plant plant = ToSynthPlant(config.plant);
  if (r.controller.type != synth::ControllerType::kState || r.K.rows() != plant.m() || r.K.cols() != plant.n() ||
      !r.K.allFinite() || !synth::HasDisturbanceBlock(plant) || !synth::HasOutputBlock(plant) ||
      !(r.tau_bar_s >= 0.0) || !std::isfinite(r.tau_bar_s))
    return nullptr;
  const synth::TrueNormFigures t = synth::EvaluateTrueNorm(plant, r.K, NAN, r.tau_bar_s, 21);
  w.tau_s = t.tau_at_max_s;
  w.norm = t.max_norm;
  return WorstCaseToJson(w);
}

std::string WorstCaseText(const nlohmann::json& d) {
  if (!d.contains("worst_case") || d["worst_case"].is_null()) return "";
  const auto& w = d["worst_case"];
  char b[256];
  std::snprintf(b, sizeof b, "worst case (true norm): plant %s, tau %s s, norm %s\n", w["plant"].get<std::string>().c_str(),
                w["tau_s"].dump().c_str(), w["norm"].is_null() ? "inf (unstable)" : w["norm"].dump().c_str());
  return b;
}

void AttachProblem(const Config& config, const synth::DesignResult& r, const nlohmann::json& cells,
                   nlohmann::json* d) {
  (*d)["controller"] = ControllerToJson(r.controller, config.controller.spec);
  if (r.controller.type == synth::ControllerType::kDynamicOutput) (*d)["K"] = nullptr;
  (*d)["worst_case"] = WorstCaseJson(config, r);
  if (!config.robust.present) return;
  const synth::PlantSet set = BuildPlantSet(config);
  nlohmann::json rb = PlantSetToJson(set, r.set_claim);
  const int n = CellCount(config);
  std::string proved;
  if (!r.certified) proved = "nothing (not certified)";
  else if (n > 1)
    proved = std::to_string(n) + " cells, each with its own common functional at its corners: every plant of " +
             set.description;
  else if (r.set_claim == "hull")
    proved = "one common functional at the " + std::to_string(set.vertices.size()) + " vertices: every plant of " +
             set.description;
  else
    proved = "one common functional at the " + std::to_string(set.vertices.size()) + " vertices: those plants only";
  rb["proved"] = proved;
  rb["cells"] = n;
  (*d)["robust"] = rb;
  if (n > 1) (*d)["cells"] = cells;
}

std::string ProblemText(const nlohmann::json& d) {
  std::string s;
  char b[512];
  if (d.contains("controller")) {
    const auto& c = d["controller"];
    std::snprintf(b, sizeof b, "controller: %s%s, %s\n", c["type"].get<std::string>().c_str(),
                  c["order"].get<int>() > 0 ? (" of order " + c["order"].dump()).c_str() : "",
                  c["matrices"].dump().c_str());
    s += b;
  }
  s += WorstCaseText(d);
  if (d.contains("robust")) {
    std::snprintf(b, sizeof b, "plant set: %s; proved: %s\n", d["robust"]["description"].get<std::string>().c_str(),
                  d["robust"].value("proved", std::string("(analysis, no claim)")).c_str());
    s += b;
  }
  if (d.contains("cells"))
    for (const auto& c : d["cells"]) {
      std::snprintf(b, sizeof b, "  cell %d: %s, gamma %s (%s)\n", c["index"].get<int>(),
                    c["certified"].get<bool>() ? "certified" : "not certified", c["gamma"].dump().c_str(),
                    c["robust"]["description"].get<std::string>().c_str());
      s += b;
    }
  return s;
}

}  // namespace tausynth::contract
