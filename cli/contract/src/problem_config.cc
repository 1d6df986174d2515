// [plant] C2, [controller] and [robust] (problem_config.h): the config's side of synth's Problem,
// and their JSON form in a design file.

#include "tausynth/contract/problem_config.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/toml_reader.h"
#include "tausynth/contract/value_checks.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::contract {
namespace {

const char* const kParams[] = {"ms", "mu", "ks", "cs", "kt", "ct"};

int LineOf(const toml::node* n) { return n ? static_cast<int>(n->source().begin.line) : 0; }

std::string Shape(long r, long c) { return std::to_string(r) + "x" + std::to_string(c); }

// A 0/1 mask of the given shape.
Eigen::MatrixXd Mask(const TomlReader& r, const std::string& key, long rows, long cols, const std::string& what) {
  const Eigen::MatrixXd M = r.Matrix(key);
  if (M.rows() != rows || M.cols() != cols)
    r.Fail(key, "must be " + what + " = " + Shape(rows, cols) + ", is " + Shape(M.rows(), M.cols()));
  for (long i = 0; i < M.size(); ++i)
    if (M(i) != 0.0 && M(i) != 1.0) r.Fail(key, "a structure mask has entries 0 (held at zero) or 1 (free) only");
  return M;
}

Eigen::MatrixXd Sized(const TomlReader& r, const std::string& key, long rows, long cols, const std::string& what) {
  const Eigen::MatrixXd M = r.Matrix(key);
  if (M.rows() != rows || M.cols() != cols)
    r.Fail(key, "must be " + what + " = " + Shape(rows, cols) + ", is " + Shape(M.rows(), M.cols()));
  return M;
}

void LoadController(const std::string& file, const toml::table& root, Config* c) {
  const toml::node* node = root.get("controller");
  if (!node) return;
  if (!node->is_table()) throw InputError(file, LineOf(node), "controller", "expected a table [controller]");
  const TomlReader r(file, "controller", node->as_table(), LineOf(node));
  ControllerConfig& cc = c->controller;
  cc.present = true;
  cc.line = LineOf(node);
  cc.type_line = r.Has("type") ? r.LineOf("type") : cc.line;
  const std::string type = r.String("type", "state");
  try {
    cc.spec.type = synth::ControllerTypeFromString(type);
  } catch (const std::invalid_argument&) {
    r.Fail("type", "unknown controller type '" + type + "' (expected \"state\", \"static_output\" or \"dynamic_output\")");
  }
  const long n = c->plant.dynamics.n(), m = c->plant.dynamics.m();
  const long py = c->plant.C2.size() ? c->plant.C2.rows() : n;
  const bool dynamic = cc.spec.type == synth::ControllerType::kDynamicOutput;
  const bool state = cc.spec.type == synth::ControllerType::kState;
  if (dynamic) {
    if (!r.Has("order")) r.Fail("order", "a dynamic_output controller needs its order k >= 1");
    cc.spec.order = r.Int("order", 0);
    if (cc.spec.order < 1 || cc.spec.order > 20) r.Fail("order", "must be an integer in [1, 20]");
  } else if (r.Has("order")) {
    r.Fail("order", "is the order of a dynamic_output controller; type \"" + type + "\" has none");
  }
  const long k = cc.spec.order;
  if (r.Has("structure"))
    cc.spec.mask = state ? Mask(r, "structure", m, n, "m x n (the shape of K)")
                         : Mask(r, "structure", m, py, dynamic ? "m x py (the shape of Dc)" : "m x py (the shape of F)");
  for (const char* key : {"structure_Ac", "structure_Bc", "structure_Cc"})
    if (r.Has(key) && !dynamic) r.Fail(key, "masks a dynamic_output controller's matrix; type \"" + type + "\" has none");
  if (dynamic) {
    if (r.Has("structure_Ac")) cc.spec.mask_Ac = Mask(r, "structure_Ac", k, k, "k x k");
    if (r.Has("structure_Bc")) cc.spec.mask_Bc = Mask(r, "structure_Bc", k, py, "k x py");
    if (r.Has("structure_Cc")) cc.spec.mask_Cc = Mask(r, "structure_Cc", m, k, "m x k");
  }
  // A given controller.
  if (r.Has("K")) r.Fail("K", "a state-feedback gain is given in [gain] K");
  if (r.Has("F")) {
    if (cc.spec.type != synth::ControllerType::kStaticOutput)
      r.Fail("F", "is the gain of a static_output controller; type \"" + type + "\" has none");
    cc.given = synth::Controller::StaticOutput(Sized(r, "F", m, py, "m x py"));
    cc.given_line = r.LineOf("F");
  }
  const bool any_dyn = r.Has("Ac") || r.Has("Bc") || r.Has("Cc") || r.Has("Dc");
  if (any_dyn) {
    for (const char* key : {"Ac", "Bc", "Cc", "Dc"}) {
      if (r.Has(key) && !dynamic) r.Fail(key, "is a matrix of a dynamic_output controller; type \"" + type + "\" has none");
      if (!r.Has(key)) r.Fail(key, "a given dynamic_output controller needs all of Ac, Bc, Cc and Dc");
    }
    cc.given = synth::Controller::DynamicOutput(Sized(r, "Ac", k, k, "k x k"), Sized(r, "Bc", k, py, "k x py"),
                                                Sized(r, "Cc", m, k, "m x k"), Sized(r, "Dc", m, py, "m x py"));
    cc.given_line = r.LineOf("Ac");
  }
  if (cc.given) {
    std::string why;
    const synth::Plant plant = ToSynthPlant(c->plant);
    if (!cc.given->IsValid(plant, &why, &cc.spec))
      throw InputError(file, cc.given_line, "controller", "the given controller: " + why);
  }
  r.RejectUnknown({"type", "order", "structure", "structure_Ac", "structure_Bc", "structure_Cc", "F", "Ac", "Bc",
                   "Cc", "Dc"});
  // The measured output is an output feedback's; [gain] K a state feedback's.
  if (!state && c->gain)
    throw InputError(file, c->gain_line, "gain.K",
                     "[gain] K is a state-feedback gain; a " + type + " controller is given in [controller]");
}

void LoadRobust(const std::string& file, const toml::table& root, Config* c) {
  const toml::node* node = root.get("robust");
  if (!node) return;
  if (!node->is_table()) throw InputError(file, LineOf(node), "robust", "expected a table [robust]");
  const toml::table& t = *node->as_table();
  const TomlReader r(file, "robust", &t, LineOf(node));
  RobustConfig& rc = c->robust;
  rc.present = true;
  rc.line = LineOf(node);
  std::set<std::string> known(std::begin(kParams), std::end(kParams));
  known.insert({"plant", "grid", "cells", "max_cells"});
  r.RejectUnknown(known);
  const toml::table* plant_table = root.get("plant") ? root.get("plant")->as_table() : nullptr;
  for (const char* key : kParams) {
    const toml::node* v = t.get(key);
    if (!v) continue;
    if (c->plant.type != "quarter_car")
      r.Fail(key, "parameter intervals need [plant] type = \"quarter_car\" (give a matrix plant's set as [[robust.plant]])");
    if (!v->is_table()) r.Fail(key, "expected an interval { min = ..., max = ... } (SI units)");
    const TomlReader iv(file, std::string("robust.") + key, v->as_table(), LineOf(v));
    RobustInterval in;
    in.key = key;
    in.line = LineOf(v);
    in.min = iv.Double("min");
    in.max = iv.Double("max");
    iv.RejectUnknown({"min", "max"});
    if (!(in.min < in.max)) r.Fail(key, "needs min < max (a single value belongs in [plant])");
    for (double x : {in.min, in.max}) {
      sim::QuarterCarParams q = c->plant.quarter_car;
      SetQuarterCarParam(key, x, &q);
      std::string why;
      if (!q.IsValid(&why)) r.Fail(key, why.substr(why.find(' ') + 1) + " (SI units: kg, N/m, N s/m)");
    }
    if (plant_table && plant_table->get(key))
      r.Fail(key, "is also given in [plant]: a parameter is either fixed ([plant]) or an interval ([robust])");
    rc.intervals.push_back(in);
  }
  if (const toml::node* pl = t.get("plant")) {
    if (!rc.intervals.empty())
      r.Fail("plant", "give either parameter intervals or explicit [[robust.plant]] vertices, not both");
    if (!pl->is_array_of_tables()) r.Fail("plant", "expected [[robust.plant]] tables of matrices");
    const synth::Plant nominal = ToSynthPlant(c->plant);
    int i = 0;
    for (const toml::node& e : *pl->as_array()) {
      ++i;
      const std::string name = "robust.plant[" + std::to_string(i) + "]";
      const TomlReader v(file, name, e.as_table(), LineOf(&e));
      synth::Plant p = nominal;
      int given = 0;
      auto take = [&](const char* key, Eigen::MatrixXd* M) {
        if (!v.Has(key)) return;
        ++given;
        const Eigen::MatrixXd X = v.Matrix(key);
        if (M->size() && (X.rows() != M->rows() || X.cols() != M->cols()))
          v.Fail(key, "must have the shape of [plant]'s " + std::string(key) + " (" + Shape(M->rows(), M->cols()) +
                          "), is " + Shape(X.rows(), X.cols()));
        *M = X;
      };
      take("A", &p.A);
      take("B1", &p.B1);
      take("B2", &p.B2);
      take("C1", &p.C1);
      take("D12", &p.D12);
      if (v.Has("C2")) {
        if (!c->plant.C2.size()) v.Fail("C2", "a vertex's C2 needs [plant] C2 (the measured output)");
        take("C2", &p.C2);
      }
      for (const char* key : {"D21", "D22"})
        if (v.Has(key)) v.Fail(key, "a direct feedthrough to the measured output y is not certified by any method");
      v.RejectUnknown({"A", "B1", "B2", "C1", "D12", "C2"});
      if (given == 0) v.Fail("", "a vertex gives at least one matrix (the others are [plant]'s)");
      std::string why;
      if (!p.IsValid(&why)) v.Fail("", why);
      rc.vertex_plants.push_back(p);
    }
  }
  if (rc.intervals.empty() && rc.vertex_plants.empty())
    throw InputError(file, rc.line, "robust", "lists no plant: give parameter intervals (ms = { min = ..., max = ... }) or [[robust.plant]] vertices");
  const int k = static_cast<int>(rc.intervals.size());
  for (const char* key : {"grid", "cells", "max_cells"})
    if (r.Has(key) && k == 0) r.Fail(key, "applies to parameter intervals only");
  rc.grid = r.Int("grid", rc.grid);
  rc.cells = r.Int("cells", rc.cells);
  if (rc.grid < 2 || std::pow(rc.grid, k) > 400) r.Fail("grid", "must be >= 2, with grid^intervals <= 400 points");
  if (rc.cells < 1 || std::pow(rc.cells, k) > 64) r.Fail("cells", "must be >= 1, with cells^intervals <= 64 cells");
  const double uniform = std::pow(rc.cells, k);
  if (r.Has("max_cells")) {
    rc.max_cells = r.Int("max_cells", rc.max_cells);
    rc.max_cells_line = r.LineOf("max_cells");
    if (rc.max_cells < uniform || rc.max_cells > 256)
      r.Fail("max_cells", "must be in [cells^intervals, 256] (cells^intervals = " + std::to_string(static_cast<int>(uniform)) + ")");
  } else {
    rc.max_cells = std::max(rc.max_cells, static_cast<int>(uniform));
  }
}

// The coordinate the quarter-car loop is affine in (BuildPlantSet): 1/m for a mass, the
// parameter itself otherwise.
double Affine(const std::string& key, double x) { return key == "ms" || key == "mu" ? 1.0 / x : x; }
double FromAffine(const std::string& key, double t) { return key == "ms" || key == "mu" ? 1.0 / t : t; }

synth::Plant QuarterCarAt(const Config& c, const std::vector<RobustInterval>& iv, const std::vector<double>& x) {
  std::vector<std::string> keys;
  for (const RobustInterval& in : iv) keys.push_back(in.key);
  return QuarterCarPlantAt(c.plant, keys, x);
}

std::string Label(const std::vector<RobustInterval>& iv, const std::vector<double>& x) {
  std::string s;
  char b[64];
  for (size_t i = 0; i < iv.size(); ++i) {
    std::snprintf(b, sizeof b, "%s%s=%.6g", i ? "," : "", iv[i].key.c_str(), x[i]);
    s += b;
  }
  return s;
}

}  // namespace

synth::Plant QuarterCarPlantAt(const PlantConfig& plant, const std::vector<std::string>& keys,
                               const std::vector<double>& values) {
  PlantConfig p = plant;
  for (size_t i = 0; i < keys.size(); ++i) SetQuarterCarParam(keys[i], values.at(i), &p.quarter_car);
  p.dynamics = sim::QuarterCarPlant(p.quarter_car);
  p.performance = sim::QuarterCarPerformance(p.quarter_car, p.alpha, p.beta);
  return ToSynthPlant(p);
}

void LoadProblemSections(const std::string& file, const toml::table& root, Config* c) {
  LoadController(file, root, c);
  LoadRobust(file, root, c);
  const bool output = c->controller.present && c->controller.spec.type != synth::ControllerType::kState;
  if (c->plant.C2.size() && !output)
    throw InputError(file, c->plant.C2_line, "plant.C2",
                     "is the measured output of an output-feedback controller; give [controller] type = "
                     "\"static_output\" or \"dynamic_output\" (state feedback measures every state)");
}

bool HasProblemSections(const Config& c) { return c.controller.present || c.robust.present; }

int CellCount(const Config& c) {
  if (c.robust.intervals.empty()) return 1;
  return static_cast<int>(std::lround(std::pow(c.robust.cells, c.robust.intervals.size())));
}

synth::PlantSet BuildPlantSet(const Config& c, int cell) {
  synth::PlantSet s;
  const synth::Plant nominal = ToSynthPlant(c.plant);
  const RobustConfig& rc = c.robust;
  if (!rc.present) {
    s.vertices = {nominal};
    s.vertex_labels = {"nominal"};
    s.description = "one plant";
    return s;
  }
  if (!rc.vertex_plants.empty()) {
    s.vertices = {nominal};
    s.vertex_labels = {"plant"};
    bool same_c2 = true;
    for (size_t i = 0; i < rc.vertex_plants.size(); ++i) {
      s.vertices.push_back(rc.vertex_plants[i]);
      s.vertex_labels.push_back("robust.plant[" + std::to_string(i + 1) + "]");
      same_c2 = same_c2 && rc.vertex_plants[i].MeasuredOutput() == nominal.MeasuredOutput();
    }
    // One C2: the loop is affine in (A, B1, B2, C1, D12) for a fixed controller, so the common
    // functional at the vertices proves their convex hull (plant_set.h); the centroid is then a
    // plant of the set, and the design also looks at it. Different C2: B2 F C2 is bilinear in the
    // data, and only the vertices are claimed.
    s.claim = same_c2 ? synth::PlantSet::Claim::kHull : synth::PlantSet::Claim::kVertices;
    if (same_c2) {
      synth::Plant g = nominal;
      const double w = 1.0 / static_cast<double>(s.vertices.size());
      g.A.setZero(); g.B1.setZero(); g.B2.setZero(); g.C1.setZero(); g.D12.setZero();
      for (const synth::Plant& v : s.vertices) {
        g.A += w * v.A; g.B1 += w * v.B1; g.B2 += w * v.B2; g.C1 += w * v.C1; g.D12 += w * v.D12;
      }
      s.interior = {g};
      s.interior_labels = {"centroid"};
    }
    s.description = std::to_string(s.vertices.size()) + " vertex plants ([plant] and [[robust.plant]]), " +
                    (same_c2 ? "their convex hull" : "the vertices only (their C2 differ)");
    return s;
  }
  // Parameter box (or one cell of it).
  if (cell < 0) {
    CellBox whole;
    for (const RobustInterval& in : rc.intervals) {
      whole.lo.push_back(in.min);
      whole.hi.push_back(in.max);
    }
    return BuildPlantSetBox(c, whole);
  }
  return BuildPlantSetBox(c, UniformCells(c).at(cell));
}

std::vector<CellBox> UniformCells(const Config& c) {
  const RobustConfig& rc = c.robust;
  const int k = static_cast<int>(rc.intervals.size());
  std::vector<CellBox> out;
  for (int cell = 0; cell < CellCount(c); ++cell) {
    CellBox b;
    b.lo.resize(k);
    b.hi.resize(k);
    int rest = cell;
    for (int i = 0; i < k; ++i) {
      const RobustInterval& in = rc.intervals[i];
      const int j = rest % rc.cells;
      rest /= rc.cells;
      const double h = (in.max - in.min) / rc.cells;
      b.lo[i] = in.min + j * h;
      b.hi[i] = j + 1 == rc.cells ? in.max : in.min + (j + 1) * h;
    }
    out.push_back(b);
  }
  return out;
}

std::pair<CellBox, CellBox> SplitCell(const Config& c, const CellBox& box) {
  const std::vector<RobustInterval>& iv = c.robust.intervals;
  size_t widest = 0;
  double width = -1.0;
  for (size_t i = 0; i < iv.size(); ++i) {
    const std::string& key = iv[i].key;
    const double w = std::abs(Affine(key, box.hi[i]) - Affine(key, box.lo[i])) /
                     std::abs(Affine(key, iv[i].max) - Affine(key, iv[i].min));
    if (w > width) {
      width = w;
      widest = i;
    }
  }
  const std::string& key = iv[widest].key;
  const double mid = FromAffine(key, 0.5 * (Affine(key, box.lo[widest]) + Affine(key, box.hi[widest])));
  std::pair<CellBox, CellBox> out{box, box};
  out.first.hi[widest] = mid;
  out.second.lo[widest] = mid;
  return out;
}

nlohmann::json CellBoxToJson(const Config& c, const CellBox& box) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < c.robust.intervals.size(); ++i) j[c.robust.intervals[i].key] = {box.lo[i], box.hi[i]};
  return j;
}

synth::PlantSet BuildPlantSetBox(const Config& c, const CellBox& box) {
  // Corners as vertices, the grid inside as interior points.
  synth::PlantSet s;
  const RobustConfig& rc = c.robust;
  const int k = static_cast<int>(rc.intervals.size());
  const std::vector<double>& lo = box.lo;
  const std::vector<double>& hi = box.hi;
  for (int corner = 0; corner < (1 << k); ++corner) {
    std::vector<double> x(k);
    for (int i = 0; i < k; ++i) x[i] = (corner >> i) & 1 ? hi[i] : lo[i];
    s.vertices.push_back(QuarterCarAt(c, rc.intervals, x));
    s.vertex_labels.push_back(Label(rc.intervals, x));
  }
  const int g = rc.grid;
  int points = 1;
  for (int i = 0; i < k; ++i) points *= g;
  for (int p = 0; p < points; ++p) {
    std::vector<double> x(k);
    bool corner = true;
    int q = p;
    for (int i = 0; i < k; ++i) {
      const int j = q % g;
      q /= g;
      x[i] = lo[i] + (hi[i] - lo[i]) * j / (g - 1);
      corner = corner && (j == 0 || j == g - 1);
    }
    if (corner) continue;
    s.interior.push_back(QuarterCarAt(c, rc.intervals, x));
    s.interior_labels.push_back(Label(rc.intervals, x));
  }
  s.claim = synth::PlantSet::Claim::kHull;
  char b[128];
  for (int i = 0; i < k; ++i) {
    std::snprintf(b, sizeof b, "%s%s in [%.6g, %.6g]", i ? " x " : "", rc.intervals[i].key.c_str(), lo[i], hi[i]);
    s.description += b;
  }
  s.description += " (SI; the box in (1/ms, 1/mu, ks, cs, kt, ct), where the loop is multi-affine)";
  return s;
}

synth::Problem ProblemOf(const Config& c, int cell) {
  synth::Problem p;
  p.set = BuildPlantSet(c, cell);
  p.controller = c.controller.spec;
  return p;
}

void CheckProblemMethod(const Config& c, const std::string& method, bool method_flag) {
  const synth::MethodInfo& m = synth::GetMethodInfo(method);
  const std::string by = method_flag ? "--method " + method : "method " + method;
  const synth::ControllerSpec& s = c.controller.spec;
  if (c.controller.present &&
      std::find(m.controllers.begin(), m.controllers.end(), s.type) == m.controllers.end())
    throw InputError(c.path, c.controller.type_line, "controller.type",
                     by + " designs state feedback only; a " + synth::ToString(s.type) +
                         " controller needs --method bessel_legendre");
  if (c.robust.present && !m.plant_sets)
    throw InputError(c.path, c.robust.line, "robust",
                     by + " takes one plant; a plant set ([robust]) needs --method bessel_legendre");
  const bool masked = s.mask.size() || s.mask_Ac.size() || s.mask_Bc.size() || s.mask_Cc.size();
  if (masked && !m.structure)
    throw InputError(c.path, c.controller.line, "controller.structure",
                     by + " takes no structure mask; use --method bessel_legendre");
}

void RefuseProblemSections(const Config& c, const std::string& command) {
  if (c.controller.present)
    throw InputError(c.path, c.controller.line, "controller",
                     "[controller] is used by design, search (--max-tau-bar, --min-gamma), sweep, check and analyze; " +
                         command + " does not take it");
  if (c.robust.present)
    throw InputError(c.path, c.robust.line, "robust",
                     "[robust] is used by design, search (--max-tau-bar, --min-gamma), sweep, check and analyze; " +
                         command + " does not take it");
}

nlohmann::json ControllerToJson(const synth::Controller& c, const synth::ControllerSpec& spec) {
  nlohmann::json j;
  j["type"] = synth::ToString(c.type);
  j["order"] = c.order();
  nlohmann::json m = nlohmann::json::object();
  if (c.type == synth::ControllerType::kState) m["K"] = MatrixToJson(c.K);
  if (c.type == synth::ControllerType::kStaticOutput) m["F"] = MatrixToJson(c.F);
  if (c.type == synth::ControllerType::kDynamicOutput) {
    m["Ac"] = MatrixToJson(c.Ac);
    m["Bc"] = MatrixToJson(c.Bc);
    m["Cc"] = MatrixToJson(c.Cc);
    m["Dc"] = MatrixToJson(c.Dc);
  }
  j["matrices"] = m;
  auto mask = [](const Eigen::MatrixXd& M) { return M.size() ? MatrixToJson(M) : nlohmann::json(nullptr); };
  nlohmann::json s;
  const char* main = c.type == synth::ControllerType::kState ? "K"
                     : c.type == synth::ControllerType::kStaticOutput ? "F" : "Dc";
  s[main] = mask(spec.mask);
  if (c.type == synth::ControllerType::kDynamicOutput) {
    s["Ac"] = mask(spec.mask_Ac);
    s["Bc"] = mask(spec.mask_Bc);
    s["Cc"] = mask(spec.mask_Cc);
  }
  j["structure"] = s;
  return j;
}

synth::Controller ControllerFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where, 0, "controller", "expected an object {type, matrices, structure}");
  if (!j.contains("type") || !j["type"].is_string()) throw InputError(where, 0, "controller.type", "missing (a string)");
  synth::Controller c;
  try {
    c.type = synth::ControllerTypeFromString(j["type"].get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw InputError(where, 0, "controller.type", e.what());
  }
  if (!j.contains("matrices") || !j["matrices"].is_object())
    throw InputError(where, 0, "controller.matrices", "missing (an object of matrices)");
  const nlohmann::json& m = j["matrices"];
  auto matrix = [&](const char* key) {
    const std::string full = std::string("controller.matrices.") + key;
    if (!m.contains(key)) throw InputError(where, 0, full, "missing for a " + synth::ToString(c.type) + " controller");
    try {
      Eigen::MatrixXd M = MatrixFromJson(m[key], full);
      if (!M.allFinite()) throw std::invalid_argument(full + ": a non-finite entry");
      return M;
    } catch (const std::invalid_argument& e) {
      throw InputError(where, 0, full, e.what());
    }
  };
  if (c.type == synth::ControllerType::kState) c.K = matrix("K");
  if (c.type == synth::ControllerType::kStaticOutput) c.F = matrix("F");
  if (c.type == synth::ControllerType::kDynamicOutput) {
    c.Ac = matrix("Ac");
    c.Bc = matrix("Bc");
    c.Cc = matrix("Cc");
    c.Dc = matrix("Dc");
  }
  return c;
}

nlohmann::json PlantSetToJson(const synth::PlantSet& set, const std::string& claim) {
  nlohmann::json v = nlohmann::json::array();
  for (size_t i = 0; i < set.vertices.size(); ++i) {
    const synth::Plant& p = set.vertices[i];
    nlohmann::json e = {{"label", set.vertex_labels[i]}, {"A", MatrixToJson(p.A)},   {"B1", MatrixToJson(p.B1)},
                        {"B2", MatrixToJson(p.B2)},      {"C1", MatrixToJson(p.C1)}, {"D12", MatrixToJson(p.D12)}};
    if (p.C2.size()) e["C2"] = MatrixToJson(p.C2);
    v.push_back(e);
  }
  return {{"claim", claim}, {"description", set.description}, {"vertices", v}};
}

std::vector<synth::Plant> VerticesFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.empty()) throw InputError(where, 0, "robust.vertices", "expected a non-empty array of plants");
  std::vector<synth::Plant> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string key = "robust.vertices[" + std::to_string(i) + "]";
    if (!j[i].is_object()) throw InputError(where, 0, key, "expected an object of matrices");
    synth::Plant p;
    auto matrix = [&](const char* name, bool required) {
      if (!j[i].contains(name)) {
        if (required) throw InputError(where, 0, key + "." + name, "missing");
        return Eigen::MatrixXd();
      }
      try {
        Eigen::MatrixXd M = MatrixFromJson(j[i][name], name);
        if (!M.allFinite()) throw std::invalid_argument("a non-finite entry");
        return M;
      } catch (const std::invalid_argument& e) {
        throw InputError(where, 0, key + "." + name, e.what());
      }
    };
    p.A = matrix("A", true);
    p.B1 = matrix("B1", true);
    p.B2 = matrix("B2", true);
    p.C1 = matrix("C1", true);
    p.D12 = matrix("D12", true);
    p.C2 = matrix("C2", false);
    std::string why;
    if (!p.IsValid(&why)) throw InputError(where, 0, key, why);
    out.push_back(p);
  }
  return out;
}

nlohmann::json WorstCaseToJson(const synth::WorstCase& w) {
  return {{"plant", w.label}, {"plant_index", w.plant}, {"tau_s", NumberOrNull(w.tau_s)}, {"norm", NumberOrNull(w.norm)}};
}

}  // namespace tausynth::contract
