#include "tausynth/contract/config.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>
#include <sstream>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/method_rules.h"
#include "tausynth/contract/value_checks.h"
#include "tausynth/contract/sha256.h"
#include "tausynth/roads/psd_fit.h"
#include "tausynth/synth/design.h"
#include "tausynth/contract/toml_reader.h"

namespace tausynth::contract {
namespace {

int LineOfTable(const toml::table& root, const char* name) {
  const toml::node* n = root.get(name);
  return n ? static_cast<int>(n->source().begin.line) : 0;
}

TomlReader Section(const std::string& file, const toml::table& root, const char* name) {
  const toml::node* n = root.get(name);
  if (n && !n->is_table())
    throw InputError(file, static_cast<int>(n->source().begin.line), name,
                     "expected a table [" + std::string(name) + "]");
  return TomlReader(file, name, n ? n->as_table() : nullptr, LineOfTable(root, name));
}

std::string ShapeOf(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

// [plant] C2 (y = C2 x, n columns) of an output-feedback controller; a direct feedthrough to y
// (D21 from w, D22 from u) is not part of any certificate here, so it is refused.
void LoadMeasuredOutput(const TomlReader& plant, int n, PlantConfig* out) {
  for (const char* key : {"D21", "D22"})
    if (plant.Has(key))
      plant.Fail(key, "a direct feedthrough to the measured output y is not certified by any method; "
                      "give y = C2 x only (C2 without D21, D22)");
  if (!plant.Has("C2")) return;
  out->C2_line = plant.LineOf("C2");
  out->C2 = plant.Matrix("C2");
  if (out->C2.cols() != n)
    plant.Fail("C2", "must have n = " + std::to_string(n) + " columns (py x n, y = C2 x), is " +
                         std::to_string(out->C2.rows()) + "x" + std::to_string(out->C2.cols()));
  if (out->C2.rows() < 1) plant.Fail("C2", "needs at least one row (one measured output)");
}

void LoadQuarterCar(const TomlReader& plant, const TomlReader& weights, PlantConfig* out) {
  sim::QuarterCarParams& q = out->quarter_car;
  q.ms_kg = plant.Double("ms", q.ms_kg);
  q.mu_kg = plant.Double("mu", q.mu_kg);
  q.ks_N_per_m = plant.Double("ks", q.ks_N_per_m);
  q.cs_Ns_per_m = plant.Double("cs", q.cs_Ns_per_m);
  q.kt_N_per_m = plant.Double("kt", q.kt_N_per_m);
  q.ct_Ns_per_m = plant.Double("ct", q.ct_Ns_per_m);
  LoadMeasuredOutput(plant, 4, out);
  plant.RejectUnknown({"type", "ms", "mu", "ks", "cs", "kt", "ct", "C2"});
  std::string why;
  if (!q.IsValid(&why)) {
    const std::string key = why.substr(0, why.find(' '));
    plant.Fail(key, why.substr(why.find(' ') + 1) + " (SI units: kg, N/m, N s/m)");
  }
  out->alpha = weights.Double("alpha", out->alpha);
  out->beta = weights.Double("beta", out->beta);
  if (!(out->alpha > 0)) weights.Fail("alpha", "must be > 0 (Eq. 5)");
  if (!(out->beta > 0)) weights.Fail("beta", "must be > 0 (Eq. 5)");
  weights.RejectUnknown({"alpha", "beta"});
  out->dynamics = sim::QuarterCarPlant(q);
  out->physical = sim::QuarterCarOutputs(q);
  out->performance = sim::QuarterCarPerformance(q, out->alpha, out->beta);
}

void LoadMatrices(const TomlReader& plant, const TomlReader& weights, PlantConfig* out) {
  if (weights.present())
    weights.Fail("", "[weights] applies to type = \"quarter_car\" only; for type = \"matrices\" "
                     "put the weights into C1 and D12");
  sim::DelayedPlant& g = out->dynamics;
  g.A = plant.Matrix("A");
  const int n = static_cast<int>(g.A.rows());
  if (g.A.rows() != g.A.cols()) plant.Fail("A", "must be square (n x n), is " + ShapeOf(g.A));
  // Every matrix is used as written: a shape that does not fit is refused with the shape it needs
  // (a column is written [[b1], [b2], ...]; a 1 x n row is not read as n x 1).
  auto column_hint = [](const Eigen::MatrixXd& M, int n) {
    return M.rows() == 1 && M.cols() == n && n > 1 ? std::string(" (a column is written [[b1], [b2], ...])") : std::string();
  };
  g.B2 = plant.Matrix("B2");
  if (g.B2.rows() != n)
    plant.Fail("B2", "must have n = " + std::to_string(n) + " rows (n x m), is " + ShapeOf(g.B2) + column_hint(g.B2, n));
  const int m = static_cast<int>(g.B2.cols());
  // The H-infinity channel w -> z needs all of B1, C1 and D12, each given (zeros written out where
  // meant: D12 = 0 is cheap control, not a default). Without C1 the plant is a pure stability
  // problem, and B1 (optional then) is only where a road enters in simulate.
  const bool hinf = plant.Has("C1");
  if (hinf)
    for (const char* k : {"B1", "D12"})
      if (!plant.Has(k))
        plant.Fail(k, std::string("missing: C1 is given, so the H-infinity channel needs ") + k +
                          " too (write its zeros if it has none: B1 n x p, D12 q x m)");
  if (plant.Has("B1")) {
    g.B1 = plant.Matrix("B1");
    if (g.B1.rows() != n)
      plant.Fail("B1", "must have n = " + std::to_string(n) + " rows (n x p), is " + ShapeOf(g.B1) + column_hint(g.B1, n));
  } else {
    g.B1 = Eigen::MatrixXd::Zero(n, 1);  // pure stability (no C1): no disturbance
  }
  Eigen::MatrixXd C1, D12;
  if (hinf) {
    C1 = plant.Matrix("C1");
    if (C1.cols() != n) plant.Fail("C1", "must have n = " + std::to_string(n) + " columns (q x n), is " + ShapeOf(C1));
    D12 = plant.Matrix("D12");
    if (D12.rows() != C1.rows() || D12.cols() != m)
      plant.Fail("D12", "must be q x m = " + std::to_string(C1.rows()) + "x" + std::to_string(m) + ", is " + ShapeOf(D12));
  } else {
    if (plant.Has("D12")) plant.Fail("D12", "given without C1");
    C1.resize(0, n);
    D12.resize(0, m);
  }
  LoadMeasuredOutput(plant, n, out);
  plant.RejectUnknown({"type", "A", "B1", "B2", "C1", "D12", "C2"});
  out->performance.C = C1;
  out->performance.D = D12;
  CompleteMatrixPlantOutputs(out);
}

}  // namespace

void SetQuarterCarParam(const std::string& key, double value, sim::QuarterCarParams* q) {
  if (key == "ms") q->ms_kg = value;
  else if (key == "mu") q->mu_kg = value;
  else if (key == "ks") q->ks_N_per_m = value;
  else if (key == "cs") q->cs_Ns_per_m = value;
  else if (key == "kt") q->kt_N_per_m = value;
  else if (key == "ct") q->ct_Ns_per_m = value;
  else throw std::invalid_argument("unknown quarter-car parameter '" + key + "'");
}

void CompleteMatrixPlantOutputs(PlantConfig* out) {
  const sim::DelayedPlant& g = out->dynamics;
  const int n = static_cast<int>(g.A.rows()), m = static_cast<int>(g.B2.cols()), p = static_cast<int>(g.B1.cols());
  const Eigen::MatrixXd C1 = out->performance.C, D12 = out->performance.D;
  sim::PlantOutputs& z = out->performance;
  z.names.clear();
  z.units.clear();
  sim::PlantOutputs& y = out->physical;
  y.names.clear();
  y.units.clear();
  z.E = Eigen::MatrixXd::Zero(C1.rows(), p);
  for (int i = 0; i < C1.rows(); ++i) {
    z.names.push_back("z" + std::to_string(i + 1));
    z.units.push_back("-");
  }
  // Physical outputs of a general plant: the performance outputs, then the states, then the inputs.
  y.C.resize(C1.rows() + n, n);
  y.C << C1, Eigen::MatrixXd::Identity(n, n);
  y.D.resize(C1.rows() + n, m);
  y.D << D12, Eigen::MatrixXd::Zero(n, m);
  y.E = Eigen::MatrixXd::Zero(C1.rows() + n, p);
  y.names = z.names;
  y.units = z.units;
  for (int i = 0; i < n; ++i) {
    y.names.push_back("x" + std::to_string(i + 1));
    y.units.push_back("-");
  }
  Eigen::MatrixXd Cu = Eigen::MatrixXd::Zero(m, n), Du = Eigen::MatrixXd::Identity(m, m);
  Eigen::MatrixXd C(y.C.rows() + m, n), D(y.D.rows() + m, m);
  C << y.C, Cu;
  D << y.D, Du;
  y.C = C;
  y.D = D;
  y.E = Eigen::MatrixXd::Zero(y.C.rows(), p);
  for (int i = 0; i < m; ++i) {
    y.names.push_back("u" + std::to_string(i + 1));
    y.units.push_back("-");
  }
}

namespace {

void LoadRoad(const std::string& file, const toml::table& root, RoadConfig* road) {
  const TomlReader r = Section(file, root, "road");
  road->line = LineOfTable(root, "road");
  road->type = r.String("type", road->type);
  if (road->type == "bump") {
    road->bump_height_m = r.Double("a", road->bump_height_m);
    road->bump_length_m = r.Double("l", road->bump_length_m);
    road->bump_speed_m_s = r.Double("v0", road->bump_speed_m_s);
    if (!(road->bump_length_m > 0)) r.Fail("l", "the bump length must be > 0 (m)");
    if (!(road->bump_speed_m_s > 0)) r.Fail("v0", "the speed must be > 0 (m/s)");
    r.RejectUnknown({"type", "a", "l", "v0"});
  } else if (road->type == "random") {
    road->psd.Sg0_m3 = r.Double("Sg0", road->psd.Sg0_m3);
    road->psd.n1 = r.Double("n1", road->psd.n1);
    road->psd.n2 = r.Double("n2", road->psd.n2);
    road->psd.Omega0_rad_per_m = r.Double("Omega0", road->psd.Omega0_rad_per_m);
    road->speed_m_s = r.Double("v0", road->speed_m_s);
    road->segment_length_m = r.Double("l", road->segment_length_m);
    road->harmonics = r.Int("Nf", road->harmonics);
    road->duration_s = r.Double("T", road->duration_s);
    std::string why;
    if (!road->psd.IsValid(&why)) r.Fail(why.substr(0, why.find(' ')), why.substr(why.find(' ') + 1));
    if (!(road->speed_m_s > 0)) r.Fail("v0", "the speed must be > 0 (m/s)");
    if (!(road->segment_length_m > 0)) r.Fail("l", "the road segment length must be > 0 (m)");
    if (road->harmonics < 1) r.Fail("Nf", "needs at least one harmonic");
    if (!(road->duration_s > 0)) r.Fail("T", "the duration must be > 0 (s)");
    r.RejectUnknown({"type", "Sg0", "n1", "n2", "Omega0", "v0", "l", "Nf", "T"});
  } else if (road->type == "fitted") {
    // A road model fitted by `tausynth road fit --json -o fit.json`: Sg0, n1, n2, Omega0 from the
    // file, the rest of Eq. (32) from this section.
    std::string fit = r.String("file");
    if (!fit.empty() && fit[0] != '/') {
      const auto slash = file.find_last_of('/');
      if (slash != std::string::npos) fit = file.substr(0, slash + 1) + fit;
    }
    std::ifstream in(fit);
    if (!in) r.Fail("file", "cannot open the fitted road model '" + fit + "'");
    nlohmann::json j;
    try {
      in >> j;
      road->psd.Sg0_m3 = j.at("Sg0").get<double>();
      road->psd.n1 = j.at("n1").get<double>();
      road->psd.n2 = j.at("n2").get<double>();
      road->psd.Omega0_rad_per_m = j.at("Omega0").get<double>();
    } catch (const std::exception& e) {
      r.Fail("file", "'" + fit + "' is not a road fit (needs Sg0, n1, n2, Omega0): " + e.what());
    }
    // Only a fit that converged is a road model: the parameters of a fit that could not run
    // (insufficient_data) or failed are its starting values, i.e. some default road.
    const std::string termination = j.contains("termination") && j["termination"].is_string()
                                        ? j["termination"].get<std::string>()
                                        : std::string();
    if (termination != roads::ToString(roads::PsdFitTermination::kConverged))
      r.Fail("file", "'" + fit + "': the road fit did not succeed (termination '" +
                         (termination.empty() ? std::string("missing") : termination) + "'" +
                         (j.contains("message") && j["message"].is_string() ? ": " + j["message"].get<std::string>() : "") +
                         "); only a fit that converged can be a [road] type = \"fitted\" model");
    road->model_path = fit;
    road->speed_m_s = r.Double("v0", road->speed_m_s);
    road->segment_length_m = r.Double("l", road->segment_length_m);
    road->harmonics = r.Int("Nf", road->harmonics);
    road->duration_s = r.Double("T", road->duration_s);
    std::string why;
    if (!road->psd.IsValid(&why)) r.Fail("file", "fitted model: " + why);
    if (!(road->speed_m_s > 0)) r.Fail("v0", "the speed must be > 0 (m/s)");
    if (!(road->segment_length_m > 0)) r.Fail("l", "the road segment length must be > 0 (m)");
    if (road->harmonics < 1) r.Fail("Nf", "needs at least one harmonic");
    if (!(road->duration_s > 0)) r.Fail("T", "the duration must be > 0 (s)");
    r.RejectUnknown({"type", "file", "v0", "l", "Nf", "T"});
    road->type = "random";  // drives the plant as Eq. (32) with the fitted S_g
  } else if (road->type == "profile") {
    road->profile_path = r.String("file");
    road->speed_m_s = r.Double("v0", road->speed_m_s);
    if (!(road->speed_m_s > 0)) r.Fail("v0", "the speed must be > 0 (m/s)");
    // A relative path is relative to the config file.
    if (!road->profile_path.empty() && road->profile_path[0] != '/') {
      const auto slash = file.find_last_of('/');
      if (slash != std::string::npos) road->profile_path = file.substr(0, slash + 1) + road->profile_path;
    }
    r.RejectUnknown({"type", "file", "v0"});
  } else {
    r.Fail("type", "unknown road type '" + road->type + "' (expected \"bump\", \"random\", \"fitted\" or \"profile\")");
  }
}

}  // namespace

Config DefaultConfig() {
  Config c;
  c.path = "(defaults)";
  c.plant.dynamics = sim::QuarterCarPlant(c.plant.quarter_car);
  c.plant.physical = sim::QuarterCarOutputs(c.plant.quarter_car);
  c.plant.performance = sim::QuarterCarPerformance(c.plant.quarter_car, c.plant.alpha, c.plant.beta);
  c.sha256 = "";
  return c;
}

Config LoadConfig(const std::string& path) {
  const toml::table root = ParseTomlFile(path);
  Config c;
  c.path = path;
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    c.sha256 = Sha256Hex(buf.str());
  }
  for (auto&& [k, v] : root) {
    static const std::set<std::string> kSections = {"plant", "weights", "gain", "design", "simulation",
                                                   "road", "sweep", "controller", "robust"};
    const std::string key(k.str());
    if (!kSections.count(key))
      throw InputError(path, static_cast<int>(k.source().begin.line), key,
                       "unknown section (expected plant, weights, gain, design, simulation, road, sweep, controller, robust)");
  }

  const TomlReader plant = Section(path, root, "plant");
  const TomlReader weights = Section(path, root, "weights");
  if (!plant.present()) throw InputError(path, 0, "plant", "missing section [plant]");
  c.plant.type = plant.String("type");
  if (c.plant.type == "quarter_car") {
    LoadQuarterCar(plant, weights, &c.plant);
  } else if (c.plant.type == "matrices") {
    LoadMatrices(plant, weights, &c.plant);
  } else {
    plant.Fail("type", "unknown plant type '" + c.plant.type + "' (expected \"quarter_car\" or \"matrices\")");
  }
  std::string why;
  if (!c.plant.dynamics.IsValid(&why)) plant.Fail("", why);

  const TomlReader gain = Section(path, root, "gain");
  if (gain.present()) {
    Eigen::MatrixXd K = gain.Matrix("K");
    const auto& g = c.plant.dynamics;
    if (K.rows() != g.m() || K.cols() != g.n())
      gain.Fail("K", "must be m x n = " + std::to_string(g.m()) + "x" + std::to_string(g.n()) +
                         " (one row per input), is " + ShapeOf(K));
    gain.RejectUnknown({"K"});
    c.gain = K;
    c.gain_line = LineOfTable(root, "gain");
  }

  const TomlReader design = Section(path, root, "design");
  if (design.present()) {
    c.design.present = true;
    c.design.line = LineOfTable(root, "design");
    c.design.method_line = design.LineOf("method");
    c.design.gamma_line = design.LineOf("gamma");
    c.design.tau_bar_line = design.LineOf("tau_bar");
    c.design.method = design.String("method", c.design.method);
    if (!MethodHasRole(c.design.method, MethodRole::kDesign))
      design.Fail("method", "unknown method '" + c.design.method + "' (expected " + MethodList(MethodRole::kDesign, true) + ")");
    c.design.order = design.Int("order", c.design.order);
    c.design.pieces = design.Int("pieces", c.design.pieces);
    if (c.design.order < 0 || c.design.order > 12) design.Fail("order", "must be in [0, 12]");
    if (c.design.pieces < 0 || c.design.pieces > 64) design.Fail("pieces", "must be in [0, 64] (0 = automatic)");
    c.design.gamma = design.Double("gamma", c.design.gamma);
    c.design.tau_bar_s = design.Double("tau_bar", c.design.tau_bar_s);
    if (!(c.design.gamma > 0) || !(c.design.gamma <= synth::kMaxGamma))
      design.Fail("gamma", GammaRange() + ", got " + Fmt(c.design.gamma));
    if (!(c.design.tau_bar_s >= 0)) design.Fail("tau_bar", "must be >= 0 (seconds)");
    if (c.design.tau_bar_s > 10) design.Fail("tau_bar", "is in seconds, at most 10; " + Fmt(c.design.tau_bar_s) + " s looks like milliseconds");
    if (design.Has("min_margin")) {
      c.design.min_margin_line = design.LineOf("min_margin");
      c.design.min_margin = design.Double("min_margin", 0.0);
      if (!(c.design.min_margin >= 0.0) || !std::isfinite(c.design.min_margin))
        design.Fail("min_margin", "must be a certificate margin >= 0 (0 = certified is enough)");
    }
    design.RejectUnknown({"method", "gamma", "tau_bar", "order", "pieces", "min_margin"});
  }

  const TomlReader simulation = Section(path, root, "simulation");
  c.simulation.dt_s = simulation.Double("dt", c.simulation.dt_s);
  c.simulation.t_end_s = simulation.Double("t_end", c.simulation.t_end_s);
  c.simulation.threads = simulation.Int("threads", c.simulation.threads);
  c.simulation.runs = simulation.Int("runs", c.simulation.runs);
  const int seed = simulation.Int("seed", static_cast<int>(c.simulation.seed));
  if (seed < 0) simulation.Fail("seed", "must be >= 0");
  c.simulation.seed = static_cast<uint64_t>(seed);
  if (!(c.simulation.dt_s > 0) || c.simulation.dt_s > 0.1) simulation.Fail("dt", "must be in (0, 0.1] s");
  if (c.simulation.t_end_s < 0) simulation.Fail("t_end", "must be >= 0 s (0 = the road's default)");
  if (c.simulation.threads < 0) simulation.Fail("threads", "must be >= 0 (0 = all cores)");
  if (c.simulation.runs < 1) simulation.Fail("runs", "must be >= 1");
  simulation.RejectUnknown({"dt", "t_end", "threads", "runs", "seed"});

  LoadRoad(path, root, &c.road);

  const TomlReader sweep = Section(path, root, "sweep");
  if (sweep.present()) {
    SweepConfig& s = c.sweep;
    s.present = true;
    s.line = LineOfTable(root, "sweep");
    // A list of numbers, each > 0 (or >= 0), without duplicates (a point is solved once).
    auto list = [&](const char* key, std::vector<double>* out, bool positive) {
      if (!sweep.Has(key)) return;
      *out = sweep.DoubleList(key);
      if (out->empty()) sweep.Fail(key, "empty list");
      for (double v : *out)
        if (positive ? !(v > 0) : !(v >= 0)) sweep.Fail(key, positive ? "every value must be > 0" : "every value must be >= 0");
      for (size_t i = 0; i < out->size(); ++i)
        for (size_t j = 0; j < i; ++j)
          if ((*out)[i] == (*out)[j])
            sweep.Fail(key, "duplicate value " + nlohmann::json((*out)[i]).dump() + " (entries " + std::to_string(j + 1) +
                                " and " + std::to_string(i + 1) + "): every grid point is solved once");
    };
    list("gamma", &s.gamma, true);
    for (double g : s.gamma)
      if (!(g <= synth::kMaxGamma)) sweep.Fail("gamma", "every value " + GammaRange() + ", got " + Fmt(g));
    list("alpha", &s.alpha, true);
    list("beta", &s.beta, true);
    list("tau_bar", &s.tau_bar_s, false);
    for (double t : s.tau_bar_s)
      if (t > 10) sweep.Fail("tau_bar", "is in seconds, at most 10; " + Fmt(t) + " s looks like milliseconds");
    // Quarter-car parameter axes, each value checked as the plant's own key would be.
    for (const char* key : {"ms", "mu", "ks", "cs", "kt", "ct"}) {
      if (!sweep.Has(key)) continue;
      if (c.plant.type != "quarter_car")
        sweep.Fail(key, "plant parameter sweeps need [plant] type = \"quarter_car\"");
      std::vector<double> values;
      list(key, &values, false);
      for (double v : values) {
        sim::QuarterCarParams q = c.plant.quarter_car;
        SetQuarterCarParam(key, v, &q);
        std::string why;
        if (!q.IsValid(&why)) sweep.Fail(key, why.substr(why.find(' ') + 1) + " (SI units: kg, N/m, N s/m)");
      }
      s.plant.emplace_back(key, values);
    }
    s.method = sweep.String("method", "");
    if (!s.method.empty() && !MethodHasRole(s.method, MethodRole::kDesign))
      sweep.Fail("method", "unknown method '" + s.method + "' (expected " + MethodList(MethodRole::kDesign, true) + ")");
    if ((!s.alpha.empty() || !s.beta.empty()) && c.plant.type != "quarter_car")
      sweep.Fail(!s.alpha.empty() ? "alpha" : "beta", "alpha and beta sweeps need [plant] type = \"quarter_car\"");
    s.mode = sweep.String("mode", s.mode);
    if (s.mode != "design" && s.mode != "max_tau_bar" && s.mode != "min_gamma")
      sweep.Fail("mode", "unknown mode '" + s.mode + "' (expected \"design\", \"max_tau_bar\" or \"min_gamma\")");
    const std::string method = s.method.empty() ? c.design.method : s.method;
    if (s.mode != "design" && !MethodHasRole(method, MethodRole::kSearch))
      sweep.Fail(s.method.empty() ? "mode" : "method", "mode = \"" + s.mode + "\" searches with " +
                                                           MethodList(MethodRole::kSearch) + "; " + method + " has no tau_bar");
    if (s.mode == "max_tau_bar" && !s.tau_bar_s.empty())
      sweep.Fail("tau_bar", "mode = \"max_tau_bar\" searches tau_bar at each point: give no tau_bar list");
    if (s.mode == "min_gamma" && !s.gamma.empty())
      sweep.Fail("gamma", "mode = \"min_gamma\" searches gamma at each point: give no gamma list");
    s.fixed_gain = sweep.Bool("fixed_gain", false);
    if (s.fixed_gain && !c.gain) sweep.Fail("fixed_gain", "needs the gain in [gain] K");
    if (s.fixed_gain && !s.method.empty() && !MethodHasRole(s.method, MethodRole::kCertify))
      sweep.Fail("method", "a fixed-gain sweep analyses the gain (" + MethodList(MethodRole::kCertify) +
                               " with K fixed); method " + s.method + " designs one");
    s.tau_bar_tol_s = sweep.Double("tau_bar_tol", s.tau_bar_tol_s);
    s.gamma_rel_tol = sweep.Double("gamma_rel_tol", s.gamma_rel_tol);
    if (!(s.tau_bar_tol_s > 0) || s.tau_bar_tol_s > 1) sweep.Fail("tau_bar_tol", "must be in (0, 1] s");
    if (!(s.gamma_rel_tol > 0) || s.gamma_rel_tol > 1) sweep.Fail("gamma_rel_tol", "must be in (0, 1]");
    sweep.RejectUnknown({"gamma", "alpha", "beta", "tau_bar", "method", "mode", "fixed_gain", "tau_bar_tol",
                         "gamma_rel_tol", "ms", "mu", "ks", "cs", "kt", "ct"});
  }
  LoadProblemSections(path, root, &c);
  // A parameter both swept and robust would be two different things at once.
  for (const auto& [key, values] : c.sweep.plant)
    for (const RobustInterval& iv : c.robust.intervals)
      if (iv.key == key)
        throw InputError(path, iv.line, "robust." + key,
                         "is also swept ([sweep] " + key + "): a parameter is either a sweep axis or a robust interval");
  return c;
}

}  // namespace tausynth::contract
