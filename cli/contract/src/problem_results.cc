// Results over a plant set and for output feedback (problem_results.h).

#include "tausynth/contract/problem_results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/value_checks.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {

namespace {

// Why a common functional at a cell's corners proves the whole cell. For the quarter car every
// entry of A, B1, B2, C1, D12 (Eqs. 3, 5) is a sum of products of distinct factors among (1/ms,
// 1/mu, ks, cs, kt, ct), each to the first power: the plant is multi-affine in those coordinates,
// and for a fixed controller so is the closed loop (A + B2 K, B1, C1 + D12 K, or the augmented
// loop of an output feedback). The Bessel-Legendre matrix of a piece in its Schur form
// (bessel_legendre_certificate.h) is affine in the closed loop's matrices for fixed (P, S, R, tau),
// so it is multi-affine in the coordinates; on a box it is then a convex combination (the
// multilinear interpolation weights, all >= 0) of its values at the box's corners, and a convex
// combination of negative definite matrices is negative definite. The cell is a box in those
// coordinates: each is a monotone function of one parameter, so the parameter box maps onto it
// exactly (no overbounding), and a split at the midpoint in 1/ms keeps both halves boxes.
struct Cell {
  CellBox box;
  bool done = false;
  synth::DesignResult r;
};

// One cell's certificate at gamma: the order raised from options.order up to
// true_norm.max_order until it certifies.
synth::DesignResult CertifyCell(const Config& config, const CellBox& box, const std::string& method,
                                const synth::Controller& c, double gamma, double tau_bar_s,
                                const synth::DesignOptions& options, synth::DesignSummary* spent) {
  synth::Problem pb;
  pb.set = BuildPlantSetBox(config, box);
  pb.controller = config.controller.spec;
  synth::DesignResult best;
  synth::DesignOptions oc = options;
  const int top = std::max(options.order, options.true_norm.max_order);
  for (oc.order = options.order; oc.order <= top && !options.stop.StopRequested(); ++oc.order) {
    synth::DesignResult t = synth::Certify(pb, method, c, gamma, tau_bar_s, oc);
    spent->Accumulate(t.summary);
    spent->wall_time_s += t.summary.wall_time_s;
    if (t.certified || oc.order == options.order) best = std::move(t);
    if (best.certified) break;
  }
  return best;
}

void Stage(const synth::DesignOptions& o, const std::string& what, int done, int total) {
  if (!o.progress) return;
  synth::ProgressEvent ev;
  ev.kind = "stage";
  ev.detail = what;
  ev.done = done;
  ev.total = total;
  o.progress(ev);
}

}  // namespace

synth::DesignResult CertifyCells(const Config& config, const std::string& method, const synth::DesignResult& design,
                                 bool min_gamma, double gamma, double tau_bar_s, const synth::DesignOptions& options,
                                 nlohmann::json* cells_json) {
  *cells_json = nlohmann::json::array();
  if (!design.diagnosis.empty() || config.robust.intervals.empty()) return design;
  const synth::Controller& c = design.controller;
  if (!c.IsValid(ToSynthPlant(config.plant), nullptr)) return design;
  const double tol = options.true_norm.gamma_tolerance;
  // The controller's true worst case over the box's grid: no certificate goes below it. It is
  // the floor of the min-gamma ladder, not a claim.
  const double floor = synth::EvaluateWorstCase(BuildPlantSet(config), c, tau_bar_s, 11).norm;
  // The design's own certificate over the whole box (one common functional) stands when it is
  // all that was asked: one cell, and at min gamma within the tolerance of the floor.
  if (design.certified && CellCount(config) == 1 &&
      (!min_gamma || (std::isfinite(floor) && design.gamma <= floor * (1.0 + tol))))
    return design;
  synth::DesignResult out = design;
  out.certified = false;
  out.certificate.clear();
  out.checks.clear();
  out.certificate_message.clear();
  std::vector<Cell> cells;
  for (const CellBox& b : UniformCells(config)) cells.push_back({b, false, {}});
  const size_t max_cells = static_cast<size_t>(config.robust.max_cells);
  synth::DesignSummary spent;
  std::string how;
  if (!min_gamma) {
    // At gamma: a cell that does not certify is split in two where the loop is affine (SplitCell),
    // and its halves tried in its place, while the count allows.
    for (size_t i = 0; i < cells.size() && !options.stop.StopRequested(); ++i) {
      Stage(options, "certifying cell " + std::to_string(i + 1) + " of " + std::to_string(cells.size()) + " at gamma " +
                         Fmt(gamma), static_cast<int>(i), static_cast<int>(cells.size()));
      cells[i].r = CertifyCell(config, cells[i].box, method, c, gamma, tau_bar_s, options, &spent);
      cells[i].done = cells[i].r.certified;
      if (!cells[i].done && cells.size() < max_cells) {
        const auto halves = SplitCell(config, cells[i].box);
        cells[i] = {halves.first, false, {}};
        cells.insert(cells.begin() + static_cast<long>(i) + 1, Cell{halves.second, false, {}});
        --i;
      }
    }
    how = "at gamma " + Fmt(gamma);
  } else if (std::isfinite(floor) && floor > 0.0) {
    // Min gamma for the set: a ladder gamma_f = J (1 + f tol) above the true worst case J. At
    // each rung the cells not yet certified are tried; one that fails is split in two (while the
    // count allows) and its halves wait for the next rung, so the cells become small where the
    // certificate is loosest. A cell certified at a rung keeps that gamma (a certificate at
    // gamma_c holds at every gamma >= gamma_c: the -gamma^2 I block only grows more negative);
    // the set's gamma is the largest cell's.
    for (double f : {1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0}) {
      if (options.stop.StopRequested()) break;
      const double g = floor * (1.0 + f * tol);
      std::vector<Cell> next;
      int pending = 0;
      for (const Cell& cell : cells) pending += !cell.done;
      int tried = 0;
      for (size_t i = 0; i < cells.size(); ++i) {
        Cell& cell = cells[i];
        if (cell.done || options.stop.StopRequested()) {
          next.push_back(std::move(cell));
          continue;
        }
        Stage(options, "certifying " + std::to_string(pending) + " of " + std::to_string(cells.size()) +
                           " cells at gamma " + Fmt(g) + " (true worst case x " + Fmt(1.0 + f * tol) + ")",
              tried++, pending);
        cell.r = CertifyCell(config, cell.box, method, c, g, tau_bar_s, options, &spent);
        cell.done = cell.r.certified;
        // The count once this cell is split: the cells kept so far, its two halves, the rest.
        if (cell.done || next.size() + 2 + (cells.size() - i - 1) > max_cells) {
          next.push_back(std::move(cell));
          continue;
        }
        const auto halves = SplitCell(config, cell.box);
        next.push_back({halves.first, false, {}});
        next.push_back({halves.second, false, {}});
      }
      cells = std::move(next);
      bool all = true;
      for (const Cell& cell : cells) all = all && cell.done;
      if (all) break;
    }
    how = "min gamma above the true worst case " + Fmt(floor);
  }
  out.summary.Accumulate(spent);
  out.summary.wall_time_s += spent.wall_time_s;
  out.certified = !cells.empty();
  double worst_gamma = 0.0;
  std::string failed;
  for (size_t i = 0; i < cells.size(); ++i) {
    const Cell& cell = cells[i];
    const synth::DesignResult& rc = cell.r;
    const synth::PlantSet set = BuildPlantSetBox(config, cell.box);
    nlohmann::json e = DesignToJson(rc);
    cells_json->push_back({{"index", static_cast<int>(i)},
                           {"box", CellBoxToJson(config, cell.box)},
                           {"certified", rc.certified},
                           {"gamma", e.contains("gamma") ? e["gamma"] : nlohmann::json(nullptr)},
                           {"order", rc.order},
                           {"breakpoints_s", rc.breakpoints_s},
                           {"certificate", e.contains("certificate") ? e["certificate"] : nlohmann::json::object()},
                           {"certificate_margin", e.contains("certificate_margin") ? e["certificate_margin"] : nlohmann::json(nullptr)},
                           {"certificate_message", rc.certificate_message},
                           {"robust", PlantSetToJson(set, rc.certified ? "hull" : "")}});
    for (synth::CertificateCheck k : rc.checks) {
      k.name = "cell" + std::to_string(i) + "." + k.name;
      out.checks.push_back(k);
    }
    if (!rc.certified) {
      out.certified = false;
      failed += (failed.empty() ? "" : ", ") + std::string("cell ") + std::to_string(i) + " (" + set.description + ")";
    } else {
      worst_gamma = std::max(worst_gamma, rc.gamma);
    }
  }
  if (min_gamma) out.gamma = out.certified ? worst_gamma : (std::isfinite(floor) ? floor : out.gamma);
  if (!min_gamma) out.gamma = gamma;
  out.set_claim = out.certified ? "hull" : "";
  out.certificate_message = out.certified ? ""
                            : !std::isfinite(floor) && min_gamma
                                ? "the controller is unstable at some plant of the box on [0, tau_bar] (true norm)"
                                : "not certified in " + failed;
  out.summary.message += "; " + std::to_string(cells.size()) + " cells (" + std::to_string(CellCount(config)) +
                         " uniform, split where a certificate failed, at most " + std::to_string(max_cells) + "), " + how;
  if (out.true_norm && std::isfinite(out.gamma)) {
    out.true_norm->gamma = out.gamma;
    if (out.true_norm->max_norm > 0.0) out.true_norm->gamma_ratio = out.gamma / out.true_norm->max_norm;
  }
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
  // No controller designed (no start was stable, a diagnosed plant): the controller asked for,
  // without matrices, and no gain.
  const synth::Controller& c = r.controller;
  const bool designed = c.K.size() > 0 || c.F.size() > 0 || c.Dc.size() > 0;
  if (designed) {
    (*d)["controller"] = ControllerToJson(c, config.controller.spec);
  } else {
    synth::Controller asked;
    asked.type = config.controller.spec.type;
    (*d)["controller"] = ControllerToJson(asked, config.controller.spec);
    (*d)["controller"]["order"] = config.controller.spec.order;
    (*d)["controller"]["matrices"] = nullptr;
    (*d)["K"] = nullptr;
  }
  if (c.type == synth::ControllerType::kDynamicOutput) (*d)["K"] = nullptr;
  (*d)["worst_case"] = WorstCaseJson(config, r);
  if (!config.robust.present) return;
  const synth::PlantSet set = BuildPlantSet(config);
  nlohmann::json rb = PlantSetToJson(set, r.set_claim);
  const int n = cells.is_array() && !cells.empty() ? static_cast<int>(cells.size()) : 1;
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
  if (!config.robust.intervals.empty()) {  // the whole box, which `check` finds the cells tile
    CellBox whole;
    for (const RobustInterval& in : config.robust.intervals) {
      whole.lo.push_back(in.min);
      whole.hi.push_back(in.max);
    }
    rb["intervals"] = CellBoxToJson(config, whole);
  }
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
                  c["matrices"].is_null() ? "none designed" : c["matrices"].dump().c_str());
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
