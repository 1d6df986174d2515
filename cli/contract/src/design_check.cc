// The re-verification of stored designs from their matrices alone (design_check.h), for `check`
// and Python's check. For every design in the file (a design.json, or the JSON Lines of a
// sweep) the certificate of its method is rebuilt by synth (stored_design.h: the eigenvalues of
// every LMI, no solver, with the method's claim rules) on the plant the file embeds, and the
// worst margin is compared with the minimum. With a config the file must belong to it: a
// design's plant must be the config's, and a sweep must hold every point of the config's grid
// once, each of this sweep. A baseline gates on regressions.

#include "tausynth/contract/design_check.h"
#include "tausynth/contract/problem_config.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/value_checks.h"
#include "tausynth/contract/sweep_io.h"
#include "tausynth/contract/sweep_plan.h"
#include "tausynth/contract/validation.h"
#include "tausynth/sim/gain_validation.h"
#include "tausynth/synth/stored_design.h"

namespace tausynth::contract {
namespace {

// The designs of a file: one design.json, or the lines of a sweep.
struct DesignFile {
  bool sweep = false;
  std::vector<JsonlLine> docs;
  bool dropped_partial_line = false;
  int partial_line = 0;
};

DesignFile LoadDesignFile(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw InputError(path, 0, "", "is a directory, not a design file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the design file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  DesignFile f;
  try {
    nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) throw InputError(path, 0, "", "expected a JSON object (a design) or JSON Lines (a sweep)");
    const std::string schema = j.contains("schema") && j["schema"].is_string() ? j["schema"].get<std::string>() : "";
    f.sweep = j.contains("point") || schema.rfind("tausynth.sweep/", 0) == 0;
    // A `search --max-tau-bar` or `--min-gamma` result: its best design (under "design", with its
    // plant) is re-verified as a design file is; a search that certified nothing has none.
    const bool bracket = j.contains("quantity") && (j["quantity"] == "tau_bar" || j["quantity"] == "gamma");
    if (!f.sweep && schema.rfind("tausynth.search/", 0) == 0 && bracket) {
      nlohmann::json d = j.contains("design") && j["design"].is_object()
                             ? j["design"]
                             : nlohmann::json{{"certified", false}, {"method", j.value("condition", nlohmann::json(""))}};
      if (!d.contains("plant") && j.contains("plant")) d["plant"] = j["plant"];
      f.docs.push_back({std::move(d), path, 0});
      return f;
    }
    // Another command's result is not a design: say what the file is and what check takes.
    if (!f.sweep && schema.rfind("tausynth.", 0) == 0 && schema.rfind("tausynth.design/", 0) != 0) {
      const std::string what = schema.substr(9, schema.find('/') - 9);
      std::string hint;
      if (what == "search") hint = " (a frontier: each point's design is under \"points\"; write one with `tausynth design` to check it)";
      throw InputError(path, 0, "schema",
                       "is a `tausynth " + what + "` result (" + schema + "), not a design: check takes a design file "
                       "(tausynth design -o design.json) or a sweep's JSON Lines" + hint);
    }
    f.docs.push_back({std::move(j), path, f.sweep ? 1 : 0});
    return f;
  } catch (const nlohmann::json::exception& e) {
    // One JSON document with an error (a syntax error, a number beyond a double) is a broken
    // design file; JSON Lines start with a whole JSON object on their first line.
    const size_t b = text.find_first_not_of(" \t\r\n");
    const size_t nl = b == std::string::npos ? std::string::npos : text.find('\n', b);
    const std::string first = b == std::string::npos ? "" : text.substr(b, nl == std::string::npos ? std::string::npos : nl - b);
    bool first_is_object = false;
    try {
      first_is_object = nlohmann::json::parse(first).is_object();
    } catch (const nlohmann::json::exception&) {
    }
    if (!first_is_object) throw InputError(path, 0, "", std::string("not valid JSON (a design file): ") + e.what());
  }
  JsonlFile lines = ReadJsonl(path);  // a sweep
  f.sweep = true;
  f.docs = std::move(lines.lines);
  f.dropped_partial_line = lines.dropped_partial_line;
  f.partial_line = lines.partial_line;
  if (f.docs.empty()) throw InputError(path, 0, "", "no design in the file");
  return f;
}

// The plants the designs are checked on: the one a file embeds, else -c CONFIG's, else (older
// files) the config the file names.
class PlantSource {
 public:
  explicit PlantSource(const Config* config) : config_(config) {}
  PlantConfig Get(const nlohmann::json& d, const std::string& where) {
    if (d.contains("plant") && d["plant"].is_object()) return PlantFromJson(d["plant"], where);
    if (config_) return config_->plant;
    if (d.contains("config") && d["config"].is_string()) {
      const std::string path = d["config"].get<std::string>();
      auto it = loaded_.find(path);
      if (it == loaded_.end()) it = loaded_.emplace(path, LoadConfig(path)).first;
      return it->second.plant;
    }
    throw InputError(where, 0, "plant", "the design embeds no plant (an older file) and names no config: give -c CONFIG");
  }

 private:
  const Config* config_;
  std::map<std::string, Config> loaded_;
};

// "gamma=11 tau_bar_s=0.026": a point's coordinates in grid order.
std::string DescribePoint(const nlohmann::json& p) {
  static const char* kOrder[] = {"ms", "mu", "ks", "cs", "kt", "ct", "alpha", "beta", "gamma", "tau_bar_s"};
  std::string s;
  for (const char* k : kOrder)
    if (p.contains(k)) s += (s.empty() ? "" : " ") + std::string(k) + "=" + p[k].dump();
  for (auto it = p.begin(); it != p.end(); ++it)
    if (it.key() != "index" && std::find(std::begin(kOrder), std::end(kOrder), it.key()) == std::end(kOrder))
      s += (s.empty() ? "" : " ") + it.key() + "=" + it.value().dump();
  return s;
}

// Whether the cells' boxes tile the [robust] box of quarter-car intervals (robust.intervals) and
// each cell's vertices are the quarter car at its box's corners: the claim "every plant of the
// box" needs both. The boxes lie inside the whole box, their interiors are disjoint and their
// volumes (in the coordinates the loop is affine in, 1/ms, 1/mu, ks, ...) add up to the whole's.
std::string CellCoverage(const nlohmann::json& d, const PlantConfig& plant, const std::string& where) {
  const nlohmann::json& iv = d["robust"]["intervals"];
  if (!iv.is_object() || iv.empty()) throw InputError(where, 0, "robust.intervals", "expected {key: [min, max]}");
  std::vector<std::string> keys;
  std::vector<double> lo, hi;
  auto affine = [](const std::string& k, double x) { return k == "ms" || k == "mu" ? 1.0 / x : x; };
  for (auto it = iv.begin(); it != iv.end(); ++it) {
    keys.push_back(it.key());
    lo.push_back(it.value().at(0).get<double>());
    hi.push_back(it.value().at(1).get<double>());
  }
  const size_t k = keys.size();
  std::vector<std::vector<double>> blo, bhi;
  double whole = 1.0, sum = 0.0;
  for (size_t i = 0; i < k; ++i) whole *= std::abs(affine(keys[i], hi[i]) - affine(keys[i], lo[i]));
  const nlohmann::json& cells = d["cells"];
  for (size_t c = 0; c < cells.size(); ++c) {
    const std::string key = "cells[" + std::to_string(c) + "]";
    if (!cells[c].contains("box") || !cells[c]["box"].is_object())
      throw InputError(where, 0, key + ".box", "a cell of quarter-car intervals needs its box {key: [lo, hi]}");
    std::vector<double> a(k), b(k);
    double vol = 1.0;
    for (size_t i = 0; i < k; ++i) {
      const nlohmann::json& e = cells[c]["box"].value(keys[i], nlohmann::json());
      if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
        throw InputError(where, 0, key + ".box." + keys[i], "expected [lo, hi]");
      a[i] = e[0].get<double>();
      b[i] = e[1].get<double>();
      const double slack = 1e-12 * std::abs(hi[i]);
      if (!(a[i] < b[i]) || a[i] < lo[i] - slack || b[i] > hi[i] + slack) return key + " lies outside the box";
      vol *= std::abs(affine(keys[i], b[i]) - affine(keys[i], a[i]));
    }
    sum += vol;
    for (size_t o = 0; o < blo.size(); ++o) {
      bool apart = false;
      for (size_t i = 0; i < k && !apart; ++i)
        apart = std::min(b[i], bhi[o][i]) - std::max(a[i], blo[o][i]) <= 1e-12 * std::abs(hi[i]);
      if (!apart) return key + " overlaps cells[" + std::to_string(o) + "]";
    }
    // Its vertices: the quarter car at the corners (BuildPlantSetBox's order, bit i: key i at hi).
    const std::vector<synth::Plant> v = VerticesFromJson(cells[c]["robust"]["vertices"], where);
    if (v.size() != (size_t{1} << k)) return key + " does not have one vertex per corner of its box";
    for (size_t corner = 0; corner < v.size(); ++corner) {
      std::vector<double> x(k);
      for (size_t i = 0; i < k; ++i) x[i] = (corner >> i) & 1 ? b[i] : a[i];
      const synth::Plant q = QuarterCarPlantAt(plant, keys, x);
      auto same = [](const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
        return X.rows() == Y.rows() && X.cols() == Y.cols() && (X - Y).norm() <= 1e-9 * std::max(1.0, Y.norm());
      };
      if (!same(v[corner].A, q.A) || !same(v[corner].B1, q.B1) || !same(v[corner].B2, q.B2) ||
          !same(v[corner].C1, q.C1) || !same(v[corner].D12, q.D12))
        return key + ": vertex " + std::to_string(corner) + " is not the quarter car at its box's corner";
    }
    blo.push_back(a);
    bhi.push_back(b);
  }
  if (std::abs(sum - whole) > 1e-9 * whole) return "the cells do not cover the box (their volumes add up to " +
                                                     Fmt(sum / whole) + " of it)";
  return "";
}

// The cells of a plant set's certificate (problem_results.h), each re-verified from its own
// vertices, gamma, order, breakpoints and matrices; the design's gamma must bound every cell's.
synth::CertificateReport CheckCells(const nlohmann::json& d, const synth::StoredDesign& stored,
                                    const synth::CertificateOptions& co, const std::string& where,
                                    const PlantConfig& plant) {
  const nlohmann::json& cells = d["cells"];
  if (!cells.is_array() || cells.empty()) throw InputError(where, 0, "cells", "expected a non-empty array of cells");
  synth::CertificateReport all;
  all.certified = true;
  if (d.contains("robust") && d["robust"].is_object() && d["robust"].contains("intervals")) {
    const std::string gap = CellCoverage(d, plant, where);
    if (!gap.empty()) {
      all.certified = false;
      all.message = gap;
    }
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    const nlohmann::json& c = cells[i];
    const std::string key = "cells[" + std::to_string(i) + "]";
    if (!c.is_object() || !c.contains("robust") || !c["robust"].is_object() || !c.contains("gamma") ||
        !c["gamma"].is_number() || !c.contains("certificate") || !c["certificate"].is_object())
      throw InputError(where, 0, key, "expected {gamma, order, breakpoints_s, certificate, robust {vertices}}");
    synth::StoredDesign s = stored;
    s.gamma = c["gamma"].get<double>();
    if (!(s.gamma > 0.0) || !(s.gamma <= stored.gamma * (1.0 + 1e-12)))
      throw InputError(where, 0, key + ".gamma", "must be > 0 and at most the design's gamma " + Fmt(stored.gamma));
    s.order = c.value("order", -1);
    s.breakpoints_s = c.value("breakpoints_s", std::vector<double>());
    s.matrices.clear();
    for (auto it = c["certificate"].begin(); it != c["certificate"].end(); ++it) {
      try {
        s.matrices[it.key()] = MatrixFromJson(it.value(), key + ".certificate." + it.key());
      } catch (const std::invalid_argument& e) {
        throw InputError(where, 0, key + ".certificate." + it.key(), e.what());
      }
    }
    s.vertices = VerticesFromJson(c["robust"]["vertices"], where);
    s.set_claim = "hull";
    const synth::CertificateReport r = synth::CheckStoredDesign(s, co);
    for (synth::CertificateCheck k : r.checks) {
      k.name = key + "." + k.name;
      all.checks.push_back(k);
    }
    if (!r.certified) {
      all.certified = false;
      all.message += (all.message.empty() ? "" : "; ") + key + ": " + r.message;
    }
  }
  return all;
}

CheckedDesign CheckDesign(PlantSource* plants, const JsonlLine& doc, const CheckRequest& o, bool sweep) {
  CheckedDesign out;
  const nlohmann::json& d = doc.value;
  out.doc = &d;
  const std::string where = sweep ? doc.where() : doc.file;
  nlohmann::json& r = out.result;
  r["where"] = where;
  const std::string method = StringOr(d, "method");
  if (sweep && d.contains("point") && d["point"].is_object()) {
    out.name = "point " + (d["point"].contains("index") ? d["point"]["index"] : nlohmann::json(-1)).dump() + ": " + DescribePoint(d["point"]);
    out.key = StringOr(d, "mode", "design") + " " + SweepGrid::Key(d["point"]);
    r["point"] = d["point"];
  } else if (sweep && d.contains("index")) {
    out.name = "line " + std::to_string(doc.line) + ": index " + d["index"].dump();
    out.key = "index " + d["index"].dump();
    r["index"] = d["index"];
  } else {
    out.name = "design " + method + " gamma=" + d.value("gamma", nlohmann::json()).dump() + " tau_bar_s=" +
               d.value("tau_bar_s", nlohmann::json()).dump();
    out.key = "design";
  }
  r["name"] = out.name;
  r["method"] = method;
  r["gamma"] = d.value("gamma", nlohmann::json());
  r["tau_bar_s"] = d.value("tau_bar_s", nlohmann::json());
  r["min_margin"] = o.min_margin;
  // A dynamic controller has no K (its loop is not a gain): its matrices are the controller's.
  const bool dynamic = d.contains("controller") && d["controller"].is_object() &&
                       StringOr(d["controller"], "type") == "dynamic_output";
  // A design without a controller (no start was stable): "controller.matrices" null, or an empty K.
  const bool no_controller = (d.contains("controller") && d["controller"].is_object() &&
                              d["controller"].contains("matrices") && d["controller"]["matrices"].is_null()) ||
                             (!dynamic && d.contains("K") && d["K"].is_array() && d["K"].empty());
  const bool has_matrices = !no_controller && ((d.contains("K") && d["K"].is_array()) || dynamic) &&
                            d.contains("certificate") && d["certificate"].is_object();
  // A design stopped before any solve: the plant allows no certificate (its "diagnosis").
  const bool diagnosed = d.contains("diagnosis") && d["diagnosis"].is_string();
  // An uncertified design over a plant set claims no set (robust.claim ""): nothing to re-verify.
  const bool unclaimed = d.contains("robust") && d["robust"].is_object() && StringOr(d["robust"], "claim").empty() &&
                         !BoolOr(d, "certified");
  if (!has_matrices || diagnosed || unclaimed) {
    // A point without a design (a search that certified nothing, a rejected point): nothing to
    // re-verify. A design that claims a certificate must carry its matrices.
    if (BoolOr(d, "certified")) throw InputError(where, 0, "certificate", "certified, but K or the certificate is missing");
    if (method.empty() || !d.contains("certified")) throw InputError(where, 0, "method", "missing in the design");
    r["certified"] = false;
    r["certificate_margin"] = nullptr;
    r["checks"] = nlohmann::json::array();
    r["message"] = d.contains("error")  ? d["error"].get<std::string>()
                   : diagnosed           ? "no solve run: " + d["diagnosis"].get<std::string>()
                   : unclaimed           ? std::string("the design claims no plant of its set")
                   : no_controller       ? std::string("no controller was designed")
                                         : "no design to re-verify (nothing was certified)";
    out.Fail("uncertified", "not certified: " + r["message"].get<std::string>());
    return out;
  }
  if (method.empty()) throw InputError(where, 0, "method", "missing in the design");
  const PlantConfig plant_config = plants->Get(d, where);
  const synth::StoredDesign stored = StoredDesignFromJson(d, plant_config, where);
  synth::CertificateOptions co;
  co.eps_scaled = o.eps;
  synth::CertificateReport rep;
  try {
    if (d.contains("cells")) {
      // A plant set proved cell by cell (problem_results.h): each cell's common functional at
      // its own corners and its own gamma (<= the design's), re-verified one by one.
      rep = CheckCells(d, stored, co, where, plant_config);
    } else {
      rep = synth::CheckStoredDesign(stored, co);
    }
  } catch (const synth::StoredDesignError& e) {
    // The method's certificate cannot be made from these fields: bad input naming the field.
    throw InputError(where, 0, e.field(), e.what());
  }
  const Eigen::MatrixXd& K = stored.K;
  const double gamma = stored.gamma;
  const double tau_bar = stored.tau_bar_s.value_or(0.0);
  double worst = INFINITY;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : rep.checks) {
    if (c.required) worst = std::min(worst, -c.max_eig_scaled);
    checks.push_back({{"name", c.name}, {"max_eig_scaled", NumberOrNull(c.max_eig_scaled)},
                      {"max_eig_relative", NumberOrNull(c.max_eig_relative)},
                      {"rounding_bound", NumberOrNull(c.rounding_bound)}, {"proven", c.proven},
                      {"required", c.required}, {"coordinates", c.coordinates}, {"passed", c.passed}});
  }
  out.certified = rep.certified;
  out.margin = worst;
  if (stored.order && stored.breakpoints_s) {
    r["order"] = *stored.order;
    r["pieces"] = stored.breakpoints_s->size() - 1;
  }
  r["certified"] = rep.certified;
  r["certificate_margin"] = NumberOrNull(worst);
  r["checks"] = checks;
  r["message"] = rep.message;
  char margin[64];
  std::snprintf(margin, sizeof margin, "certificate margin %.6g", worst);
  if (!rep.certified) {
    // A positive margin that still fails: say which test each failed inequality missed (the
    // margin above --eps, or the floating-point proof that the exact matrix is negative definite).
    std::string why = rep.message;
    for (const auto& c : rep.checks) {
      if (c.passed || !(c.max_eig_scaled < -co.eps_scaled) || c.proven) continue;
      char b[320];
      std::snprintf(b, sizeof b,
                    "; %s has margin %.3g above --eps but its floating-point proof failed (rounding bound %.3g: at "
                    "the round-off level of its entries the sign cannot be trusted)",
                    c.name.c_str(), -c.max_eig_scaled, c.rounding_bound);
      why += b;
    }
    for (const auto& c : rep.checks) {
      if (c.passed || c.max_eig_scaled < -co.eps_scaled || !(c.max_eig_scaled < 0)) continue;
      char b[200];
      std::snprintf(b, sizeof b, "; %s has margin %.3g, not above --eps %g", c.name.c_str(), -c.max_eig_scaled, co.eps_scaled);
      why += b;
    }
    out.Fail("uncertified", "not certified (" + std::string(margin) + "): " + why);
  }
  else if (!(worst >= o.min_margin)) {
    char b[160];
    std::snprintf(b, sizeof b, "%s below --min-margin %g", margin, o.min_margin);
    out.Fail("margin", b);
  }
  if (o.validate && stored.controller && stored.controller->type == synth::ControllerType::kDynamicOutput) {
    // The simulator validates gains u = K x(t - tau); a dynamic controller's loop is not one.
    r["validation"] = nullptr;
  } else if (o.validate) {
    const PlantConfig& p = plant_config;
    const sim::GainValidation v = sim::ValidateGain(p.dynamics, p.performance, p.physical, K, tau_bar, gamma);
    r["validation"] = ValidationToJson(v);
    if (!v.passed()) out.Fail("validation", "validation failed in the simulator (" + std::string(margin) + ")");
  }
  return out;
}

// CheckDesign, with a field of an unexpected JSON type reported as bad input at its line.
CheckedDesign CheckOne(PlantSource* plants, const JsonlLine& doc, const CheckRequest& o, bool sweep) {
  try {
    return CheckDesign(plants, doc, o, sweep);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(sweep ? doc.where() : doc.file, 0, "", std::string("malformed design: ") + e.what());
  }
}

// The searched value of a search-mode line (tau_bar or gamma), NaN otherwise.
double SearchedValue(const nlohmann::json& d) {
  if (!d.contains("search") || !d["search"].is_object()) return NAN;
  const nlohmann::json& b = d["search"]["best_certified"];
  return b.is_number() ? b.get<double>() : NAN;
}

}  // namespace

void CheckedDesign::Fail(const std::string& t, const std::string& why) {
  if (!failed) type = t, reason = why;
  failed = true;
}

CheckOutcome RunChecks(const CheckRequest& o) {
  std::unique_ptr<Config> config;
  if (!o.config_path.empty()) config = std::make_unique<Config>(LoadConfig(o.config_path));
  const DesignFile file = LoadDesignFile(o.design_path);
  PlantSource plants(config.get());

  std::vector<CheckedDesign> checked;
  const auto start = std::chrono::steady_clock::now();
  for (const JsonlLine& doc : file.docs) {
    if (o.stop.StopRequested()) break;
    const auto t0 = std::chrono::steady_clock::now();
    checked.push_back(CheckOne(&plants, doc, o, file.sweep));
    const auto t1 = std::chrono::steady_clock::now();
    checked.back().time_s = std::chrono::duration<double>(t1 - t0).count();
    if (o.progress) {
      synth::ProgressEvent e;
      e.kind = "design";
      e.detail = doc.where();
      e.done = static_cast<int>(checked.size());
      e.total = static_cast<int>(file.docs.size());
      e.certified = checked.back().certified;
      e.elapsed_s = std::chrono::duration<double>(t1 - start).count();
      o.progress(e);
    }
  }
  if (o.stop.StopRequested()) return CheckOutcome{};  // interrupted: no report

  // Does the file belong to the config, and is the sweep complete?
  nlohmann::json missing = nlohmann::json::array(), duplicated = nlohmann::json::array(), foreign = nlohmann::json::array();
  std::unique_ptr<SweepGrid> grid;
  std::vector<CheckedDesign> absent;  // missing points, as results of their own
  if (file.sweep && config) {
    grid = std::make_unique<SweepGrid>(*config);
    const SweepAudit audit = AuditSweep(*grid, file.docs);
    std::map<std::string, size_t> at;
    for (size_t i = 0; i < file.docs.size(); ++i) at[file.docs[i].where()] = i;
    for (const auto& f : audit.foreign) {
      checked[at[f.where]].Fail("foreign", "foreign point: " + f.reason);
      foreign.push_back({{"where", f.where}, {"reason", f.reason}});
    }
    for (const auto& dup : audit.duplicated) {
      for (size_t k = 1; k < dup.where.size(); ++k)
        checked[at[dup.where[k]]].Fail("duplicated", "duplicated point " + std::to_string(dup.index) + " (also at " + dup.where[0] + ")");
      duplicated.push_back({{"index", dup.index}, {"where", dup.where}});
    }
    for (long i : audit.missing) {
      CheckedDesign c;
      c.name = "point " + std::to_string(i) + ": " + grid->Describe(i);
      c.key = grid->mode() + " " + SweepGrid::Key(grid->Point(i));
      c.Fail("missing", "missing: point " + std::to_string(i) + " of the grid of " + o.config_path + " has no line");
      c.result = {{"where", nullptr}, {"name", c.name}, {"point", grid->Point(i)}, {"certified", false}};
      absent.push_back(c);
      missing.push_back({{"index", i}, {"point", grid->Point(i)}});
    }
  } else if (file.sweep) {
    // Without the config the grid is unknown; lines can still disagree with each other.
    std::map<std::string, std::string> first;  // key -> where
    std::string hash;
    for (size_t i = 0; i < file.docs.size(); ++i) {
      const nlohmann::json& d = file.docs[i].value;
      const std::string h = StringOr(d, "grid_hash");
      if (i == 0) hash = h;
      if (h != hash) {
        const std::string why = "from another sweep than line " + std::to_string(file.docs[0].line) + " (grid_hash differs)";
        checked[i].Fail("foreign", "foreign point: " + why);
        foreign.push_back({{"where", file.docs[i].where()}, {"reason", why}});
        continue;
      }
      auto [it, fresh] = first.emplace(checked[i].key, file.docs[i].where());
      if (!fresh) {
        checked[i].Fail("duplicated", "duplicated point (also at " + it->second + ")");
        duplicated.push_back({{"where", {it->second, file.docs[i].where()}}});
      }
    }
  } else if (config) {
    // A design: its plant must be the config's.
    const nlohmann::json& d = file.docs[0].value;
    if (d.contains("plant") && d["plant"].is_object()) {
      const double dist = PlantDistance(ToSynthPlant(PlantFromJson(d["plant"], o.design_path)), ToSynthPlant(config->plant));
      if (!(dist <= 1e-9)) {
        char b[200];
        if (std::isinf(dist))
          std::snprintf(b, sizeof b, "its plant is not the plant of %s (other sizes)", o.config_path.c_str());
        else
          std::snprintf(b, sizeof b, "its plant is not the plant of %s (largest relative difference %.3g)",
                        o.config_path.c_str(), dist);
        checked[0].Fail("foreign", std::string("foreign design: ") + b);
        foreign.push_back({{"where", o.design_path}, {"reason", b}});
      }
    }
  }

  // The regression gate.
  nlohmann::json baseline_json = nullptr;
  int lost = 0, shrunk = 0, allowed = 0;
  if (!o.baseline_path.empty()) {
    const DesignFile base = LoadDesignFile(o.baseline_path);
    if (base.sweep != file.sweep)
      throw InputError(o.baseline_path, 0, "", std::string("the baseline is ") + (base.sweep ? "a sweep" : "a design") +
                                                   ", the file checked is " + (file.sweep ? "a sweep" : "a design"));
    CheckRequest bo = o;
    bo.validate = false;
    bo.min_margin = -INFINITY;
    std::map<std::string, std::pair<CheckedDesign, const JsonlLine*>> before;
    for (const JsonlLine& doc : base.docs) {
      CheckedDesign b = CheckOne(&plants, doc, bo, base.sweep);
      const std::string key = b.key;
      before.emplace(key, std::make_pair(std::move(b), &doc));
    }
    std::vector<CheckedDesign> gone;  // certified in the baseline, not in the file
    std::map<std::string, CheckedDesign*> now;
    for (CheckedDesign& c : checked) now.emplace(c.key, &c);
    for (CheckedDesign& c : absent) now.emplace(c.key, &c);
    for (auto& [key, entry] : before) {
      const CheckedDesign& b = entry.first;
      const nlohmann::json& bd = entry.second->value;
      auto it = now.find(key);
      char bm[64];
      std::snprintf(bm, sizeof bm, "%.6g", b.margin);
      if (it == now.end()) {
        if (!b.certified) continue;  // not there, and not certified before: nothing lost
        CheckedDesign c;
        c.name = b.name;
        c.key = key;
        c.Fail("regression", "certified in the baseline (" + b.result["where"].get<std::string>() +
                                 ", certificate margin " + bm + ") but missing now");
        c.result = {{"where", nullptr}, {"name", c.name}, {"certified", false}};
        if (b.result.contains("point")) c.result["point"] = b.result["point"];
        gone.push_back(c);
        ++lost;
        continue;
      }
      CheckedDesign& c = *it->second;
      c.result["baseline"] = {{"where", b.result["where"]}, {"certified", b.certified},
                              {"certificate_margin", NumberOrNull(b.margin)}};
      if (!b.certified) {
        if (!c.certified && (c.type == "uncertified" || !c.failed)) {
          c.failed = false;
          c.allowed = true;
          c.type.clear();
          c.reason = "uncertified, as in the baseline (" + b.result["where"].get<std::string>() + ")";
          ++allowed;
        }
        continue;
      }
      if (!c.certified) {
        // Lost: the regression is the reason to report, whatever else failed.
        c.reason = (c.type == "missing" ? "certified in the baseline (certificate margin " + std::string(bm) + ") but " + c.reason
                                        : "lost its certificate: certified in the baseline (certificate margin " +
                                              std::string(bm) + "), now " + c.reason);
        c.type = "regression";
        c.failed = true;
        ++lost;
        continue;
      }
      const nlohmann::json& cd = *c.doc;
      const std::string mode = StringOr(cd, "mode", "design");
      double drop = NAN;
      std::string what;
      if (mode == "max_tau_bar" || mode == "min_gamma") {
        const double vb = SearchedValue(bd), vc = SearchedValue(cd);
        drop = mode == "max_tau_bar" ? (vb - vc) / vb : (vc - vb) / vb;
        char b2[200];
        std::snprintf(b2, sizeof b2, "%s %s from %.6g to %.6g", mode == "max_tau_bar" ? "the largest certified tau_bar" : "the smallest certified gamma",
                      mode == "max_tau_bar" ? "fell" : "rose", vb, vc);
        what = b2;
      } else {
        drop = (b.margin - c.margin) / b.margin;
        char b2[200];
        std::snprintf(b2, sizeof b2, "the certificate margin fell from %.6g to %.6g", b.margin, c.margin);
        what = b2;
      }
      c.result["baseline"]["relative_drop"] = NumberOrNull(drop);
      if (std::isfinite(drop) && drop > o.max_margin_drop) {
        char b3[300];
        std::snprintf(b3, sizeof b3, "regression: %s (%.1f %%, more than --max-margin-drop %.1f %%)", what.c_str(),
                      100 * drop, 100 * o.max_margin_drop);
        c.Fail("regression", b3);
        ++shrunk;
      }
    }
    for (CheckedDesign& c : gone) absent.push_back(std::move(c));
    baseline_json = {{"file", o.baseline_path}, {"points", base.docs.size()}, {"lost", lost},
                     {"margin_dropped", shrunk}, {"allowed_uncertified", allowed}, {"max_margin_drop", o.max_margin_drop}};
  }

  // Results: the file's designs, then missing points.
  CheckOutcome out;
  for (CheckedDesign& c : checked) out.designs.push_back(std::move(c));
  for (CheckedDesign& c : absent) out.designs.push_back(std::move(c));
  int passed = 0, failed = 0;
  nlohmann::json results = nlohmann::json::array();
  for (CheckedDesign& c : out.designs) {
    nlohmann::json& r = c.result;
    r["passed"] = !c.failed;
    r["status"] = c.failed ? "failed" : (c.allowed ? "allowed" : "passed");
    r["reason"] = c.failed || c.allowed ? nlohmann::json(c.reason) : nlohmann::json(nullptr);
    if (c.failed) r["failure"] = c.type;
    results.push_back(r);
    (c.failed ? failed : passed)++;
  }
  nlohmann::json j = config ? Envelope("check", *config) : Envelope("check", DefaultConfig());
  if (!config) j["config"] = nullptr;
  j["file"] = o.design_path;
  j["kind"] = file.sweep ? "sweep" : "design";
  j["designs"] = results;
  j["passed"] = passed;
  j["failed"] = failed;
  j["allowed"] = allowed;
  j["complete"] = file.sweep && grid ? nlohmann::json(missing.empty() && duplicated.empty() && foreign.empty()) : nlohmann::json(nullptr);
  if (grid) {
    j["grid_hash"] = grid->grid_hash();
    j["grid_points"] = grid->size();
  }
  j["missing"] = missing;
  j["duplicated"] = duplicated;
  j["foreign"] = foreign;
  j["baseline"] = baseline_json;
  j["dropped_partial_line"] = file.dropped_partial_line ? nlohmann::json(file.partial_line) : nlohmann::json(nullptr);
  out.report = j;
  out.sweep = file.sweep;
  out.passed = passed;
  out.failed = failed;
  out.allowed = allowed;
  out.has_grid = grid != nullptr;
  out.missing = missing.size();
  out.duplicated = duplicated.size();
  out.foreign = foreign.size();
  if (grid) {
    out.grid_points = grid->size();
    out.grid_hash = grid->grid_hash();
  }
  out.dropped_partial_line = file.dropped_partial_line;
  out.partial_line = file.partial_line;
  return out;
}

}  // namespace tausynth::contract
