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


// The min-gamma ladder of one controller over the box: rungs gamma_f = J (1 + f tol) above its
// true worst case J on [0, tau_bar] over the box's grid (no certificate goes below J: it is the
// floor of the ladder, not a claim). At each rung the cells not yet certified are tried; one that
// fails is split in two (while the count allows) and its halves wait for the next rung, so the
// cells become small where the certificate is loosest. A cell certified at a rung keeps that gamma
// (a certificate at gamma_c holds at every gamma >= gamma_c: the -gamma^2 I block only grows more
// negative); the set's gamma is the largest cell's.
constexpr double kRungs[] = {1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0};
constexpr size_t kRungCount = sizeof kRungs / sizeof kRungs[0];

struct Ladder {
  synth::Controller c;
  double floor = NAN;
  std::vector<Cell> cells;
  size_t rung = 0;  // the next rung
  bool all = false;  // every cell certified

  bool Exhausted() const { return all || rung >= kRungCount || !std::isfinite(floor) || !(floor > 0.0); }
  double NextGamma(double tol) const { return Exhausted() ? NAN : floor * (1.0 + kRungs[rung] * tol); }
};

Ladder StartLadder(const Config& config, const synth::Controller& c, double tau_bar_s) {
  Ladder l;
  l.c = c;
  l.floor = synth::EvaluateWorstCase(BuildPlantSet(config), c, tau_bar_s, 11).norm;
  for (const CellBox& b : UniformCells(config)) l.cells.push_back({b, false, {}});
  return l;
}

// One rung of the ladder: its pending cells certified at its gamma, those that fail split.
void RunRung(const Config& config, const std::string& method, double tau_bar_s, const synth::DesignOptions& options,
             const std::string& label, Ladder* l, synth::DesignSummary* spent) {
  const double tol = options.true_norm.gamma_tolerance;
  const double f = kRungs[l->rung++];
  const double g = l->floor * (1.0 + f * tol);
  const size_t max_cells = static_cast<size_t>(config.robust.max_cells);
  std::vector<Cell>& cells = l->cells;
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
    Stage(options, "certifying " + std::to_string(pending) + " of " + std::to_string(cells.size()) + " cells" + label +
                       " at gamma " + Fmt(g) + " (true worst case x " + Fmt(1.0 + f * tol) + ")",
          tried++, pending);
    cell.r = CertifyCell(config, cell.box, method, l->c, g, tau_bar_s, options, spent);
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
  l->all = !cells.empty();
  for (const Cell& cell : cells) l->all = l->all && cell.done;
}

// The result of `design`'s controller certified on `cells` (its certificate replaced by theirs),
// and *cells_json, as CertifyCells returns them.
synth::DesignResult CellsResult(const Config& config, const synth::DesignResult& design, const std::vector<Cell>& cells,
                                double floor, bool min_gamma, double gamma, const std::string& how,
                                const synth::DesignSummary& spent, nlohmann::json* cells_json) {
  const size_t max_cells = static_cast<size_t>(config.robust.max_cells);
  synth::DesignResult out = design;
  out.certificate.clear();
  out.checks.clear();
  out.certificate_message.clear();
  out.summary.Accumulate(spent);
  out.summary.wall_time_s += spent.wall_time_s;
  out.certified = !cells.empty();
  double worst_gamma = 0.0;
  std::string failed;
  *cells_json = nlohmann::json::array();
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
  if (cells.size() == 1 && out.certified) {
    // One cell is the whole box: its certificate is the design's own (the file then has no
    // `cells`, and `check` re-verifies these matrices at the box's corners).
    const synth::DesignResult& rc = cells.front().r;
    out.certificate = rc.certificate;
    out.checks = rc.checks;
    out.order = rc.order;
    out.breakpoints_s = rc.breakpoints_s;
    out.margin = rc.margin;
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

}  // namespace

synth::DesignResult CertifyCells(const Config& config, const std::string& method, const synth::DesignResult& design,
                                 bool min_gamma, double gamma, double tau_bar_s, const synth::DesignOptions& options,
                                 nlohmann::json* cells_json) {
  *cells_json = nlohmann::json::array();
  if (!design.diagnosis.empty() || config.robust.intervals.empty()) return design;
  const synth::Controller& c = design.controller;
  if (!c.IsValid(ToSynthPlant(config.plant), nullptr)) return design;
  const double tol = options.true_norm.gamma_tolerance;
  Ladder l = StartLadder(config, c, tau_bar_s);
  const double floor = l.floor;
  // The design's own certificate over the whole box (one common functional) stands when it is
  // all that was asked: one cell, and at min gamma within the tolerance of the floor.
  if (design.certified && CellCount(config) == 1 &&
      (!min_gamma || (std::isfinite(floor) && design.gamma <= floor * (1.0 + tol))))
    return design;
  const size_t max_cells = static_cast<size_t>(config.robust.max_cells);
  std::vector<Cell>& cells = l.cells;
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
  } else if (!l.Exhausted()) {
    while (!l.Exhausted() && !options.stop.StopRequested()) RunRung(config, method, tau_bar_s, options, "", &l, &spent);
    how = "min gamma above the true worst case " + Fmt(floor);
  }
  return CellsResult(config, design, cells, floor, min_gamma, gamma, how, spent, cells_json);
}

synth::DesignResult DesignMinGammaOverCells(const Config& config, const std::string& method, double tau_bar_s,
                                            const synth::DesignOptions& options, nlohmann::json* cells_json,
                                            nlohmann::json* gain_design) {
  *cells_json = nlohmann::json::array();
  *gain_design = nullptr;
  const synth::Problem problem = ProblemOf(config);
  const synth::PlantSet set = BuildPlantSet(config);
  // The gain search alone (true norm); the certificate comes from the cells below.
  synth::DesignOptions od = options;
  od.true_norm.certify = false;
  std::vector<synth::DesignResult> designs;
  std::vector<double> factors;
  designs.push_back(synth::DesignMinGamma(problem, method, tau_bar_s, od));
  factors.push_back(1.0);
  const synth::Plant nominal = ToSynthPlant(config.plant);
  if (!designs[0].diagnosis.empty() || config.robust.intervals.empty() ||
      !designs[0].controller.IsValid(nominal, nullptr))
    return CertifyCells(config, method, designs[0], true, NAN, tau_bar_s, options, cells_json);
  const double tol = options.true_norm.gamma_tolerance;
  std::vector<Ladder> ladders;
  std::vector<synth::DesignSummary> spent;
  auto add = [&](double factor, const synth::DesignResult& d) {
    designs.push_back(d);
    factors.push_back(factor);
  };
  // The candidates. The gain designed at tau_bar can have its true worst case J at the ends of
  // the set and of [0, tau_bar], where the certificate of a piece is loosest (the plant-set corner
  // and tau = tau_bar); a gain designed on a slightly larger delay range is a little worse on the
  // true norm at tau_bar but has slack there, and may certify a smaller gamma. Which one wins
  // depends on the plant set, so the gains designed at tau_bar x 1.0, 1.1, 1.2 are each
  // certified, and while the largest candidate wins the next 0.1 x tau_bar beyond it is tried, up
  // to 1.5 x tau_bar. Each design runs from its own starts (the first gain is no start for the
  // others: its delay margin at some plant of the set may lie inside their delay range).
  auto design_at = [&](double factor) {
    return synth::DesignMinGamma(problem, method, tau_bar_s * factor, od);
  };
  for (double f : {1.1, 1.2})
    if (!options.stop.StopRequested()) add(f, design_at(f));
  auto start = [&](size_t i) {
    const bool ok = designs[i].diagnosis.empty() && designs[i].controller.IsValid(nominal, nullptr);
    ladders.push_back(ok ? StartLadder(config, designs[i].controller, tau_bar_s) : Ladder{});
    spent.emplace_back();
  };
  for (size_t i = 0; i < designs.size(); ++i) start(i);
  auto label = [&](size_t i) { return " of the gain designed at tau_bar x " + Fmt(factors[i]); };
  auto cells_gamma = [&](const Ladder& l) {
    double g = 0.0;
    for (const Cell& c : l.cells) g = std::max(g, c.r.gamma);
    return g;
  };
  // Best first: the rung with the smallest gamma of any candidate runs next, so the first
  // candidate whose cells are all certified has the smallest gamma this ladder certifies for any
  // of them (every other candidate's next rung is above it); a candidate whose true worst case is
  // above that gamma costs no certificate.
  int winner = -1;
  while (!options.stop.StopRequested()) {
    int pick = -1;
    for (size_t i = 0; i < ladders.size(); ++i)
      if (!ladders[i].Exhausted() &&
          (pick < 0 || ladders[i].NextGamma(tol) < ladders[static_cast<size_t>(pick)].NextGamma(tol)))
        pick = static_cast<int>(i);
    const double best = winner >= 0 ? cells_gamma(ladders[static_cast<size_t>(winner)]) : INFINITY;
    if (pick < 0 || ladders[static_cast<size_t>(pick)].NextGamma(tol) >= best) {
      const double last = factors.back();
      if (winner == static_cast<int>(factors.size()) - 1 && last < 1.5 - 1e-9) {
        add(last + 0.1, design_at(last + 0.1));
        start(designs.size() - 1);
        continue;
      }
      break;
    }
    Ladder& l = ladders[static_cast<size_t>(pick)];
    RunRung(config, method, tau_bar_s, options, label(static_cast<size_t>(pick)), &l, &spent[static_cast<size_t>(pick)]);
    if (l.all && cells_gamma(l) < best) winner = pick;
  }
  const size_t keep = winner >= 0 ? static_cast<size_t>(winner) : 0;
  // The kept controller's figures at tau_bar (a gain designed on a larger tau_bar carries its
  // figures there): its worst case over the set and the true figures of that plant.
  synth::DesignResult d = designs[keep];
  d.tau_bar_s = tau_bar_s;
  if (ladders[keep].c.IsValid(nominal, nullptr)) {
    const synth::WorstCase w = synth::EvaluateWorstCase(set, d.controller, tau_bar_s);
    d.worst_case = w;
    d.true_norm = synth::EvaluateTrueNorm(set.AllPlants()[w.plant], d.controller, d.gamma, tau_bar_s);
  }
  // Every gain search's counts and time, and every certificate's.
  synth::DesignSummary searches, certificates;
  double search_wall = 0.0;
  nlohmann::json candidates = nlohmann::json::array();
  std::string tried;
  for (size_t i = 0; i < designs.size(); ++i) {
    searches.Accumulate(designs[i].summary);
    search_wall += designs[i].summary.wall_time_s;
    certificates.Accumulate(spent[i]);
    certificates.wall_time_s += spent[i].wall_time_s;
    const Ladder& l = ladders[i];
    const double g = l.all ? cells_gamma(l) : NAN;
    candidates.push_back({{"design_tau_bar_s", tau_bar_s * factors[i]},
                          {"true_worst_case_norm", std::isfinite(l.floor) ? nlohmann::json(l.floor) : nlohmann::json(nullptr)},
                          {"certified", l.all},
                          {"gamma", l.all ? nlohmann::json(g) : nlohmann::json(nullptr)},
                          {"cells", static_cast<int>(l.cells.size())},
                          {"message", l.cells.empty() ? designs[i].certificate_message : std::string()}});
    tried += std::string(i ? ", " : "") + "x " + Fmt(factors[i]) + ": true worst case " + Fmt(l.floor) +
             (l.all ? ", certified " + Fmt(g) : ", not certified below the kept gamma");
  }
  d.summary.SetCounts(searches);
  d.summary.wall_time_s = search_wall;
  const std::string how = "min gamma above the true worst case " + Fmt(ladders[keep].floor) +
                          " of the gain designed at tau_bar x " + Fmt(factors[keep]) + " (" + Fmt(tau_bar_s * factors[keep]) +
                          " s); candidates " + tried;
  synth::DesignResult out =
      CellsResult(config, d, ladders[keep].cells, ladders[keep].floor, true, NAN, how, certificates, cells_json);
  *gain_design = {{"design_tau_bar_s", tau_bar_s * factors[keep]},
                  {"rule", "the gain designed on the true norm at tau_bar x 1.0, 1.1, 1.2 (and on by 0.1 to 1.5 while "
                           "the largest certifies the smallest gamma), each certified by cells at tau_bar; the "
                           "smallest certified gamma kept"},
                  {"candidates", candidates}};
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
                   nlohmann::json* d, const nlohmann::json& gain_design) {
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
  if (!gain_design.is_null()) rb["gain_design"] = gain_design;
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
    if (d["robust"].contains("gain_design")) {
      std::snprintf(b, sizeof b, "gain designed on the true norm at tau_bar = %s s (certified at %s s)\n",
                    d["robust"]["gain_design"]["design_tau_bar_s"].dump().c_str(), d["tau_bar_s"].dump().c_str());
      s += b;
    }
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
