// What a given gain does (analyze, simulate, rms) and the roads (generate, fit), through the
// file contract and the sim and roads libraries as the command line runs them.

#include <cmath>

#include "call.h"
#include "request.h"
#include "tausynth/contract/common.h"
#include "tausynth/contract/controller_analysis.h"
#include "tausynth/contract/gain_analysis.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/simulation_verdict.h"
#include "tausynth/contract/value_checks.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/road_fit_json.h"
#include "tausynth/contract/road_input.h"
#include "tausynth/roads/iso8608.h"
#include "tausynth/roads/psd_fit.h"
#include "tausynth/roads/road_profile.h"
#include "tausynth/sim/exact_rms.h"
#include "tausynth/sim/loop_stability.h"
#include "tausynth/sim/monte_carlo.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::python {
namespace {

using nlohmann::json;
using contract::MatrixToJson;
using contract::NumberOrNull;

json AnalyzeCommand(const json& req, const CallContext&) {
  const contract::Config config = ConfigOf(req);
  contract::GainAnalysisRequest a;
  a.tau_s = DoublesOf(req, "taus");
  a.tau_max_s = req.value("tau_max", 0.0);
  a.points = req.value("points", a.points);
  json j = contract::Envelope("analyze", config);
  j.update(contract::AnalyzeControllerJson(config, ControllerOf(config, req), a,
                                           req.value("tau_bar", config.design.tau_bar_s)));
  return j;
}

// A road profile of the request: {"z_m", "dx_m", "x0_m"}, checked as a profile file's samples.
roads::RoadProfile ProfileOf(const json& road) {
  roads::RoadProfile p;
  p.x0_m = road.value("x0_m", 0.0);
  p.dx_m = road.at("dx_m");
  p.z_m = DoublesOf(road, "z_m");
  std::string why;
  if (!p.IsValid(&why)) throw std::invalid_argument("road: " + why);
  return p;
}

json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// As `tausynth simulate`: the physical outputs, and also the states, z = C1 x + D12 u(t − τ) and
// the delayed input, on the road of the request ([road] of a config, or the bump / random road).
json SimulateCommand(const json& req, const CallContext&) {
  contract::Config config = ConfigOf(req);
  contract::RefuseProblemSections(config, "simulate");
  const json& road = req.at("road");
  const std::string type = road.at("type");
  if (type == "bump") {
    config.road.type = "bump";
    config.road.bump_height_m = road.value("height", config.road.bump_height_m);
    config.road.bump_length_m = road.value("length", config.road.bump_length_m);
    config.road.bump_speed_m_s = road.value("speed", config.road.bump_speed_m_s);
  } else if (type == "random") {
    config.road.type = "random";
  } else if (type != "profile") {
    throw std::invalid_argument("road: expected a tausynth.Bump(), tausynth.RandomRoad() or tausynth.ProfileRoad(), got type '" +
                                type + "'");
  }
  const sim::DelayedPlant& g = config.plant.dynamics;
  const Eigen::MatrixXd K = MatrixOf(req, "K");
  const double tau = req.at("tau"), dt = req.at("dt"), t_end = req.value("t_end", 0.0);
  const uint64_t seed = req.value("seed", config.simulation.seed);
  const contract::RoadInput input = type == "profile"
                                        ? contract::ProfileRoadInput(ProfileOf(road), road.at("speed"), g.p(), dt, t_end, 1)
                                        : contract::MakeRoadInput(config, type, dt, t_end, seed, 1);
  // One run, three blocks of outputs: the physical ones, z, and the delayed input u(t − τ).
  const sim::PlantOutputs& phys = config.plant.physical;
  const sim::PlantOutputs& perf = config.plant.performance;
  const int m = g.m(), p = g.p(), ny = phys.q(), nz = perf.q();
  sim::PlantOutputs all;
  all.C.resize(ny + nz + m, g.n());
  all.D.resize(ny + nz + m, m);
  all.E = Eigen::MatrixXd::Zero(ny + nz + m, p);
  all.C << phys.C, perf.C, Eigen::MatrixXd::Zero(m, g.n());
  all.D << phys.D, perf.D, Eigen::MatrixXd::Identity(m, m);
  all.E.topRows(ny) = phys.E;
  if (nz > 0 && perf.E.rows() == nz) all.E.middleRows(ny, nz) = perf.E;
  all.names = phys.names;
  all.units = phys.units;
  for (int i = 0; i < nz + m; ++i) {
    all.names.push_back(i < nz ? "z" + std::to_string(i + 1) : "u" + std::to_string(i - nz + 1));
    all.units.push_back("-");
  }
  sim::SimulatorOptions so;
  so.dt_s = dt;
  so.duration_s = t_end > 0 ? t_end : input.default_duration_s;
  so.store_outputs = true;
  so.store_states = true;
  const sim::SimulationResult r = sim::Simulate(g, all, K, tau, input.w, so);
  // The verdict of `tausynth simulate`, on the growth of the physical outputs as it judges them.
  const contract::SimulationVerdict verdict =
      contract::JudgeSimulation(g, K, tau, r, r.y.rows() ? Eigen::MatrixXd(r.y.topRows(ny)) : r.y);
  json j = contract::Envelope("simulate", config, type == "random" ? std::vector<uint64_t>{seed} : std::vector<uint64_t>{});
  j["road"] = type;
  j["tau_s"] = tau;
  j["dt_s"] = dt;
  j["duration_s"] = so.duration_s;
  j["K"] = MatrixToJson(K);
  contract::AddSimulationVerdict(verdict, r, &j);
  j["exit_code"] = verdict.exit_code;
  if (type == "profile") j["v0_m_s"] = road.at("speed");
  j["t"] = VectorJson(r.t_s);
  j["x"] = r.x.size() ? MatrixToJson(r.x) : json::array();
  j["y"] = r.y.rows() ? MatrixToJson(r.y.topRows(ny)) : json::array();
  j["z"] = nz && r.y.rows() ? MatrixToJson(r.y.middleRows(ny, nz)) : json::array();
  j["u"] = r.y.rows() ? MatrixToJson(r.y.bottomRows(m)) : json::array();
  j["y_names"] = phys.names;
  j["zr"] = VectorJson(input.zr_m);
  json metrics = json::object();
  for (int i = 0; i < ny; ++i)
    metrics[phys.names[i]] = {{"rms", NumberOrNull(r.metrics.rms[i])}, {"peak_abs", NumberOrNull(r.metrics.peak_abs[i])}};
  j["metrics"] = metrics;
  return j;
}

// As `tausynth rms`: the RMS of the physical outputs on the random road of Eq. (32) ([road] of a
// config, or the paper's), exact (the steady state) or by Monte Carlo.
json RmsCommand(const json& req, const CallContext&) {
  const contract::Config config = ConfigOf(req);
  contract::RefuseProblemSections(config, "rms");
  const sim::DelayedPlant& g = config.plant.dynamics;
  const sim::PlantOutputs& out = config.plant.physical;
  const Eigen::MatrixXd K = MatrixOf(req, "K");
  const roads::HarmonicRoadParams road = contract::HarmonicRoadFromConfig(config.road);
  const std::string method = req.at("method");
  sim::MonteCarloOptions mc;
  mc.runs = req.value("runs", config.simulation.runs);
  mc.duration_s = config.road.duration_s;
  mc.simulator.dt_s = config.simulation.dt_s;
  mc.base_seed = req.value("seed", config.simulation.seed);
  mc.threads = 1;
  // The open loop (u = 0), as `tausynth rms` gives it: null values for an unstable plant.
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(g.m(), g.n());
  const sim::LoopStability open_st = sim::DelayedLoopStability(g, K0, 0.0);
  json open = json::object();
  Eigen::VectorXd open_rms = Eigen::VectorXd::Constant(out.q(), NAN);
  if (open_st.stable)
    open_rms = method == "exact" ? sim::ExactSteadyStateRmsOpenLoop(g, out, road).rms
                                 : sim::RunMonteCarlo(g, out, K0, 0.0, road, mc).rms;
  for (int i = 0; i < out.q(); ++i) open[out.names[i]] = NumberOrNull(open_rms[i]);
  json rows = json::array();
  for (double tau : DoublesOf(req, "taus")) {
    json row = {{"tau_s", tau}};
    const sim::LoopStability st = sim::DelayedLoopStability(g, K, tau);
    row["spectral_abscissa"] = NumberOrNull(st.spectral_abscissa);
    row["delay_margin_s"] = NumberOrNull(st.delay_margin_s);
    json rms = json::object();
    if (method == "exact") {
      const sim::ExactRmsResult r = sim::ExactSteadyStateRms(g, out, K, tau, road);
      row["stable"] = r.stable;
      for (size_t i = 0; i < r.names.size(); ++i) rms[r.names[i]] = NumberOrNull(r.rms[i]);
    } else {
      const sim::MonteCarloSummary r = sim::RunMonteCarlo(g, out, K, tau, road, mc);
      row["stable"] = r.IsUsable();
      for (size_t i = 0; i < out.names.size(); ++i) rms[out.names[i]] = NumberOrNull(r.rms[i]);
    }
    row["rms"] = rms;
    rows.push_back(row);
  }
  json j = contract::Envelope("rms", config);
  j["method"] = method;
  j["K"] = MatrixToJson(K);
  j["open_loop_stable"] = open_st.stable;
  j["open_loop"] = open;
  j["points"] = rows;
  return j;
}

// As `tausynth road generate`: a profile of the PSD of Eq. (31) or of an ISO 8608 class.
json RoadGenerateCommand(const json& req, const CallContext&) {
  roads::TwoSlopePsd psd;  // the paper's road (Section 5.2)
  if (req.contains("iso") && req["iso"].is_string()) {
    psd = roads::Iso8608Psd(roads::Iso8608ClassFromString(req["iso"].get<std::string>()));
  } else {
    psd.Sg0_m3 = req.value("Sg0", psd.Sg0_m3);
    psd.n1 = req.value("n1", psd.n1);
    psd.n2 = req.value("n2", psd.n2);
    psd.Omega0_rad_per_m = req.value("Omega0", psd.Omega0_rad_per_m);
  }
  roads::ProfileGenerationOptions o;
  o.length_m = req.at("length");
  o.dx_m = req.at("dx");
  o.seed = req.at("seed");
  const roads::RoadProfile p = roads::GenerateRoadProfile(psd, o);
  return {{"x0_m", p.x0_m}, {"dx_m", p.dx_m}, {"z_m", p.z_m},
          {"psd", {{"Sg0", psd.Sg0_m3}, {"n1", psd.n1}, {"n2", psd.n2}, {"Omega0", psd.Omega0_rad_per_m}}},
          {"iso8608_class", roads::ToString(roads::ClassifyIso8608(psd))}};
}

// As `tausynth road fit`: the Welch PSD of a profile and the Ceres fit of (S_g(Ω0), n1, n2), with
// the command's options (Omega0, band, loss, segment, despike) and its minimum length.
json RoadFitCommand(const json& req, const CallContext&) {
  const roads::RoadProfile p = ProfileOf(req);
  roads::PsdFitOptions f;
  f.Omega0_rad_per_m = req.value("Omega0", f.Omega0_rad_per_m);
  const std::vector<double> band = DoublesOf(req, "band");
  if (band.size() == 2) {
    f.Omega_min_rad_per_m = band[0];
    f.Omega_max_rad_per_m = band[1];
  }
  f.loss = roads::RobustLossFromString(req.value("loss", std::string("huber")));
  f.despike = req.value("despike", true) && f.loss != roads::RobustLoss::kNone;
  f.welch.segment_length_m = req.value("segment", 0.0);
  std::string why;
  if (!f.IsValid(&why)) throw std::invalid_argument("road.fit: " + why);
  const double min_length = roads::MinimumProfileLength_m(f, p.dx_m);
  if (!std::isfinite(min_length))
    throw std::invalid_argument(band.size() == 2 ? "band: must reach below and above Omega0 with at least " +
                                                       std::to_string(f.min_bins_per_slope) + " bins on each side"
                                                 : "segment: too short to resolve n1 (a Welch segment needs at least " +
                                                       std::to_string(f.min_bins_per_slope) + " bins below Omega0)");
  if (band.empty() && p.length_m() < min_length)
    throw std::invalid_argument("road: too short for the fit: the profile spans " + contract::Fmt(p.length_m()) +
                                " m, it needs at least " + contract::Fmt(min_length) + " m (" +
                                roads::MinimumProfileLengthReason(f, p.dx_m) + ")");
  return contract::RoadFitJson(p, f, roads::FitRoadPsd(p, f));
}

}  // namespace

void RegisterGainCommands() {
  Register("analyze", AnalyzeCommand);
  Register("simulate", SimulateCommand);
  Register("rms", RmsCommand);
  Register("road_generate", RoadGenerateCommand);
  Register("road_fit", RoadFitCommand);
}

}  // namespace tausynth::python
