#include "tausynth/contract/sweep_plan.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/ipopt_turn.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/sha256.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_report.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/synth/search.h"

namespace tausynth::contract {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The JSON of a search's summary without its wall-clock fields (those go to "timing").
nlohmann::json SearchJson(const synth::SearchSummary& s) {
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& p : s.probes)
    probes.push_back({{"value", p.value}, {"certified", p.certified}, {"margin", NumberOrNull(p.margin)},
                      {"solves", p.solves}, {"newton_steps", p.newton_steps}, {"kind", p.kind}});
  return {{"quantity", synth::ToString(s.quantity)},
          {"condition", s.condition},
          {"best_certified", s.has_certified ? nlohmann::json(s.best_certified) : nlohmann::json(nullptr)},
          {"not_found_beyond", s.has_bound ? nlohmann::json(s.not_found_beyond) : nlohmann::json(nullptr)},
          {"bracket_width", NumberOrNull(s.Width())},
          {"termination", synth::ToString(s.termination)},
          {"message", s.message},
          {"algorithm", synth::ToString(s.algorithm)},
          {"nlopt_result", s.nlopt_result},
          {"solves", s.solves},
          {"probe_count", s.probe_count()},
          {"newton_steps", s.newton_steps},
          {"probes", probes}};
}

// Moves the design's solver wall time into *timing (it is the one field that varies between runs).
void MoveSolverTime(nlohmann::json* d, nlohmann::json* timing) {
  if (d->contains("solver") && (*d)["solver"].contains("wall_s")) {
    (*timing)["solver_wall_s"] = (*d)["solver"]["wall_s"];
    (*d)["solver"].erase("wall_s");
  }
}

// [controller] / [robust] in a sweep: what the points cannot take is refused at its key.
void CheckSweepProblem(const Config& c, const std::string& method) {
  const bool ctl = c.controller.present;
  const std::string section = ctl ? "controller" : "robust";
  const int line = ctl ? c.controller.line : c.robust.line;
  if (c.controller.given)
    throw InputError(c.path, c.controller.given_line, "controller",
                     "a given controller is analysed by `analyze` and re-verified by `check`; a sweep designs one "
                     "per point (remove F, or Ac, Bc, Cc, Dc)");
  if (c.sweep.fixed_gain)
    throw InputError(c.path, c.sweep.line, "sweep.fixed_gain",
                     "a fixed-gain sweep certifies [gain] K, state feedback on one plant; with [" + section + "] (line " +
                         std::to_string(line) + ") each point designs the problem's controller");
  if (!c.robust.vertex_plants.empty() &&
      (!c.sweep.plant.empty() || !c.sweep.alpha.empty() || !c.sweep.beta.empty()))
    throw InputError(c.path, c.robust.line, "robust.plant",
                     "explicit [[robust.plant]] vertices are fixed matrices: a sweep of plant parameters, alpha or "
                     "beta would not change them (sweep gamma or tau_bar, or give quarter-car intervals)");
  for (const RobustInterval& in : c.robust.intervals)
    for (const auto& [key, values] : c.sweep.plant)
      if (key == in.key)
        throw InputError(c.path, in.line, "robust." + in.key,
                         in.key + " is both swept ([sweep] " + key + ") and an interval of [robust]: give it in one of them");
  CheckProblemMethod(c, method, false);
}

// What of [controller] / [robust] changes every point's result: the controller's type, order and
// masks, and the plant set (intervals, grid, cells; explicit vertices).
nlohmann::json ProblemIdentity(const Config& c) {
  nlohmann::json j;
  const synth::ControllerSpec& s = c.controller.spec;
  auto mask = [](const Eigen::MatrixXd& M) { return M.size() ? MatrixToJson(M) : nlohmann::json(nullptr); };
  if (c.controller.present)
    j["controller"] = {{"type", synth::ToString(s.type)}, {"order", s.order}, {"structure", mask(s.mask)},
                       {"structure_Ac", mask(s.mask_Ac)}, {"structure_Bc", mask(s.mask_Bc)},
                       {"structure_Cc", mask(s.mask_Cc)}};
  if (c.robust.present) {
    nlohmann::json iv = nlohmann::json::array();
    for (const RobustInterval& in : c.robust.intervals) iv.push_back({in.key, in.min, in.max});
    j["robust"] = {{"intervals", iv}, {"grid", c.robust.grid}, {"cells", c.robust.cells},
                   {"max_cells", c.robust.max_cells}};
    if (!c.robust.vertex_plants.empty()) j["robust"]["vertices"] = PlantSetToJson(BuildPlantSet(c), "")["vertices"];
  }
  return j;
}

}  // namespace

Shard ParseShard(const std::string& s, const std::string& option) {
  Shard sh;
  char slash = 0;
  std::istringstream in(s);
  if (!(in >> sh.index >> slash >> sh.count) || slash != '/' || sh.count < 1 || sh.index < 0 || sh.index >= sh.count ||
      !in.eof())
    throw UsageError(option + ": expected I/N with 0 <= I < N, e.g. 3/16; got '" + s + "'");
  return sh;
}

SweepGrid::SweepGrid(const Config& config) : config_(config) {
  const SweepConfig& sw = config.sweep;
  mode_ = sw.mode;
  const std::string method = sw.method.empty() ? config.design.method : sw.method;
  // A fixed-gain sweep analyses [gain] K: by Theorem 1 with K fixed ("fixed_gain"), or by the
  // Bessel–Legendre hierarchy ("bessel_legendre" with fixed_gain_).
  fixed_gain_ = sw.fixed_gain;
  design_method_ = method;
  method_ = method;
  if (sw.fixed_gain) {
    // The method's certificate for a given gain (theorem1: fixed_gain, bessel_legendre: itself).
    const std::string& given = synth::GetMethodInfo(method).given_gain_method;
    if (given.empty())
      throw InputError(config.path, 0, "sweep.fixed_gain",
                       "method " + method + " has no certificate for a given gain (use theorem1 or bessel_legendre)");
    method_ = given;
  }
  const bool qc = config.plant.type == "quarter_car";
  for (const auto& [key, values] : sw.plant) axes_.push_back({key, values});
  if (qc) {
    axes_.push_back({"alpha", sw.alpha.empty() ? std::vector<double>{config.plant.alpha} : sw.alpha});
    axes_.push_back({"beta", sw.beta.empty() ? std::vector<double>{config.plant.beta} : sw.beta});
  }
  if (mode_ != "min_gamma")
    axes_.push_back({"gamma", sw.gamma.empty() ? std::vector<double>{config.design.gamma} : sw.gamma});
  if (mode_ != "max_tau_bar")
    axes_.push_back({"tau_bar_s", sw.tau_bar_s.empty() ? std::vector<double>{config.design.tau_bar_s} : sw.tau_bar_s});
  for (const SweepAxis& a : axes_) size_ *= static_cast<long>(a.values.size());

  // The identity: the grid, and the config's settings that change a result. Swept plant
  // parameters and weights are in the axes, not in the plant, so that editing a value that a
  // list overrides does not make a different sweep.
  nlohmann::json axes = nlohmann::json::array();
  for (const SweepAxis& a : axes_) axes.push_back({a.name, a.values});
  nlohmann::json plant;
  if (qc) {
    plant = PlantToJson(config.plant);
    for (const char* m : {"A", "B1", "B2", "C1", "D12"}) plant.erase(m);  // functions of the parameters below
    for (const auto& [key, values] : sw.plant) plant["quarter_car"].erase(key);
    if (!sw.alpha.empty()) plant["weights"].erase("alpha");
    if (!sw.beta.empty()) plant["weights"].erase("beta");
  } else {
    plant = PlantToJson(config.plant);
  }
  identity_ = {{"schema", "tausynth.sweep/2"}, {"mode", mode_}, {"method", method_}, {"axes", axes}, {"plant", plant},
               {"gain", config.gain ? MatrixToJson(*config.gain) : nlohmann::json(nullptr)}};
  if (fixed_gain_ && method_ == "bessel_legendre") identity_["fixed_gain"] = true;
  if (mode_ == "max_tau_bar") identity_["tau_bar_tol_s"] = sw.tau_bar_tol_s;
  if (mode_ == "min_gamma") identity_["gamma_rel_tol"] = sw.gamma_rel_tol;
  if (HasProblemSections(config)) {
    CheckSweepProblem(config, design_method_);
    identity_["problem"] = ProblemIdentity(config);
  }
  grid_hash_ = JsonHash(identity_);
}

double SweepGrid::Value(long index, const std::string& axis) const {
  long rest = index;
  double v = NAN;
  for (auto a = axes_.rbegin(); a != axes_.rend(); ++a) {
    const long n = static_cast<long>(a->values.size());
    if (a->name == axis) v = a->values[rest % n];
    rest /= n;
  }
  return v;
}

nlohmann::json SweepGrid::Point(long index) const {
  nlohmann::json p;
  p["index"] = index;
  for (const SweepAxis& a : axes_) p[a.name] = Value(index, a.name);
  return p;
}

std::string SweepGrid::Describe(long index) const {
  std::string s;
  for (const SweepAxis& a : axes_) s += (s.empty() ? "" : " ") + a.name + "=" + nlohmann::json(Value(index, a.name)).dump();
  return s;
}

std::string SweepGrid::Key(const nlohmann::json& point) {
  nlohmann::json p = point;
  if (p.is_object()) p.erase("index");
  return p.dump();
}

Config SweepGrid::PointConfig(long index) const {
  Config c = config_;
  if (c.plant.type == "quarter_car") {
    for (const SweepAxis& a : axes_) {
      if (a.name == "alpha") c.plant.alpha = Value(index, a.name);
      else if (a.name == "beta") c.plant.beta = Value(index, a.name);
      else if (a.name != "gamma" && a.name != "tau_bar_s") SetQuarterCarParam(a.name, Value(index, a.name), &c.plant.quarter_car);
    }
    c.plant.dynamics = sim::QuarterCarPlant(c.plant.quarter_car);
    c.plant.physical = sim::QuarterCarOutputs(c.plant.quarter_car);
    c.plant.performance = sim::QuarterCarPerformance(c.plant.quarter_car, c.plant.alpha, c.plant.beta);
  }
  const double gamma = Value(index, "gamma"), tau = Value(index, "tau_bar_s");
  if (std::isfinite(gamma)) c.design.gamma = gamma;
  if (std::isfinite(tau)) c.design.tau_bar_s = tau;
  return c;
}

nlohmann::json OptionsJson(const SweepRunOptions& o) {
  return {{"solver", o.solver.solver},           {"max_iterations", o.solver.max_iterations},
          {"random_starts", o.solver.random_starts}, {"seed", o.solver.seed},
          {"brl_seed", o.solver.brl_seed},       {"paper_seeds", o.solver.paper_seeds},
          {"validate", o.validate}};
}

std::string JsonHash(const nlohmann::json& j) { return "sha256:" + Sha256Hex(j.dump()); }

nlohmann::json SweepLineHeader(const SweepGrid& grid, const SweepRunOptions& o) {
  nlohmann::json h = Envelope("sweep", grid.config(), {o.solver.seed});
  h["schema"] = "tausynth.sweep/2";
  h["grid_hash"] = grid.grid_hash();
  h["options"] = OptionsJson(o);
  if (synth::GetMethodInfo(grid.method()).has_order_and_pieces) {
    // The hierarchy's order and pieces change every result: the effective values, from the
    // flags or the config.
    const synth::DesignOptions d = MakeDesignOptions(grid.config(), o.solver);
    h["options"]["order"] = d.order;
    h["options"]["pieces"] = d.pieces;
  }
  h["options_hash"] = JsonHash(h["options"]);
  h["mode"] = grid.mode();
  return h;
}

nlohmann::json SolveSweepPoint(const SweepGrid& grid, long index, const SweepRunOptions& o,
                               const nlohmann::json& header) {
  const auto t0 = Clock::now();
  const Config c = grid.PointConfig(index);
  const std::string& mode = grid.mode();
  const std::string& method = grid.method();
  const double gamma = c.design.gamma, tau = c.design.tau_bar_s;
  nlohmann::json line = header;
  line["point"] = grid.Point(index);
  line["plant"] = PlantToJson(c.plant);
  nlohmann::json timing = nlohmann::json::object();
  const bool problem = HasProblemSections(c);
  try {
    const synth::Plant plant = ToSynthPlant(c.plant);
    synth::DesignOptions opts = MakeDesignOptions(c, o.solver);
    // The point's limit counts from here; its validation gets what is left of it.
    opts.stop = o.stop.WithTimeLimit(opts.time_limit_s);  // 0: no limit, the token as it is
    opts.progress = o.progress;
    std::unique_lock<std::mutex> ipopt_turn(IpoptMutex(), std::defer_lock);
    if (opts.backend == synth::Backend::kIpopt) ipopt_turn.lock();
    if (problem && mode == "design") {
      // [controller] / [robust]: the problem's design, as `design` makes it (quarter-car intervals
      // certified cell by cell where one common functional does not suffice, CertifyCells).
      synth::DesignResult r = synth::Design(ProblemOf(c), grid.design_method(), gamma, tau, opts);
      nlohmann::json cells = nlohmann::json::array();
      if (!c.robust.intervals.empty()) r = CertifyCells(c, grid.design_method(), r, false, gamma, tau, opts, &cells);
      if (ipopt_turn.owns_lock()) ipopt_turn.unlock();
      nlohmann::json d = DesignToJson(r);
      MoveSolverTime(&d, &timing);
      AttachDesignFields(c, r, cells, o.validate, &d, nullptr, opts.stop);
      line.update(d);
      line["gamma"] = gamma;
      line["tau_bar_s"] = r.tau_bar_s;
    } else if (mode == "design") {
      // A fixed-gain sweep certifies [gain] K by the method's certificate for a given gain.
      const synth::DesignResult r = grid.fixed_gain()
                                        ? synth::Certify(plant, grid.design_method(), *c.gain, gamma, tau, opts)
                                        : synth::Design(plant, grid.design_method(), gamma, tau, opts);
      if (ipopt_turn.owns_lock()) ipopt_turn.unlock();
      nlohmann::json d = DesignToJson(r);
      MoveSolverTime(&d, &timing);
      if (o.validate) AttachValidation(c, r, &d, nullptr, opts.stop);
      if (o.validate && r.certified) d["conservatism"] = TrueNormJson(c, r);
      line.update(d);
      line["gamma"] = gamma;
      line["tau_bar_s"] = r.tau_bar_s;
    } else {
      synth::SearchOptions so;
      so.design = opts;
      // The search's limit is the point's (--time-limit: of each point).
      so.time_limit_s = opts.time_limit_s;
      so.stop = opts.stop;
      so.design.time_limit_s = 0.0;
      if (grid.fixed_gain()) so.fixed_gain = *c.gain;
      so.method = grid.design_method();
      so.tau_tolerance_s = c.sweep.tau_bar_tol_s;
      so.gamma_relative_tolerance = c.sweep.gamma_rel_tol;
      // [controller] / [robust]: the searches of the problem (each probe a design of it).
      const synth::SearchSummary s =
          problem ? (mode == "max_tau_bar" ? synth::SearchMaxTauBar(ProblemOf(c), gamma, so)
                                           : synth::SearchMinGamma(ProblemOf(c), tau, so))
                  : (mode == "max_tau_bar" ? synth::SearchMaxTauBar(plant, gamma, so)
                                           : synth::SearchMinGamma(plant, tau, so));
      if (ipopt_turn.owns_lock()) ipopt_turn.unlock();
      if (s.design && problem) {
        nlohmann::json d = DesignToJson(*s.design);
        MoveSolverTime(&d, &timing);
        AttachDesignFields(c, *s.design, nlohmann::json::array(), o.validate, &d, nullptr, opts.stop);
        line.update(d);
      } else if (s.design) {
        nlohmann::json d = DesignToJson(*s.design);
        MoveSolverTime(&d, &timing);
        if (o.validate) AttachValidation(c, *s.design, &d, nullptr, opts.stop);
        if (o.validate && s.design->certified) d["conservatism"] = TrueNormJson(c, *s.design);
        line.update(d);
      } else {
        // Nothing certified: the design fields say so, with the searched value open.
        line.update({{"certified", false}, {"method", s.condition},
                     {"gamma", mode == "max_tau_bar" ? nlohmann::json(gamma) : nlohmann::json(nullptr)},
                     {"tau_bar_s", mode == "min_gamma" ? nlohmann::json(tau) : nlohmann::json(nullptr)},
                     {"K", nullptr}, {"margin", nullptr}, {"certificate", nullptr}, {"validation", nullptr}});
      }
      line["search"] = SearchJson(s);
      timing["search_wall_s"] = s.wall_s;
      nlohmann::json pw = nlohmann::json::array();
      for (const auto& p : s.probes) pw.push_back(p.wall_s);
      timing["probe_wall_s"] = pw;
    }
  } catch (const synth::MemoryLimitError&) {
    throw;  // the grid's problem is too large for the limit: the sweep stops with exit 2
  } catch (const std::invalid_argument& e) {
    line["certified"] = false;
    line["method"] = method;
    line["gamma"] = mode == "min_gamma" ? nlohmann::json(nullptr) : nlohmann::json(gamma);
    line["tau_bar_s"] = mode == "max_tau_bar" ? nlohmann::json(nullptr) : nlohmann::json(tau);
    line["error"] = e.what();
  }
  timing["wall_s"] = Seconds(t0);
  line["timing"] = timing;
  return line;
}

void SolveSweepPoints(const SweepGrid& grid, const std::vector<long>& indices, const SweepRunOptions& o,
                      const nlohmann::json& header, int jobs,
                      const std::function<void(long, const nlohmann::json&)>& on_line) {
  std::mutex mu;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  auto worker = [&]() {
    try {
      while (!stop.load() && !o.stop.StopRequested()) {
        const size_t k = next.fetch_add(1);
        if (k >= indices.size()) return;
        const nlohmann::json line = SolveSweepPoint(grid, indices[k], o, header);
        std::lock_guard<std::mutex> lock(mu);
        if (stop.load() || o.stop.StopRequested()) return;  // a stopped point is not finished
        on_line(indices[k], line);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace tausynth::contract
