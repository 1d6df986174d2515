// tausynth rms: the RMS values of Eqs. (33)-(35) on the random road of Eq. (32), open and closed
// loop, at each delay: exactly (the steady-state expectation at the road's harmonics, ../shared/paper/NOTES.md
// item 6) or by seeded Monte Carlo over N road draws (parallel; independent of the thread count).

#include <cmath>
#include <cstdio>

#include "app.h"
#include "tausynth/contract/problem_config.h"
#include "command_support.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/gain_source.h"
#include "tausynth/contract/output.h"
#include "output_paths.h"
#include "tausynth/contract/road_input.h"
#include "tausynth/sim/exact_rms.h"
#include "tausynth/sim/loop_stability.h"
#include "tausynth/sim/monte_carlo.h"
#include "tausynth/sim/paper_tables.h"

namespace tausynth::cli {
namespace {

struct RmsOptions {
  CommonOptions common;
  std::string gain, gain_file, method = "exact";
  std::vector<double> tau_s;
  int runs = 0;
  int threads = -1;
  int64_t seed = -1;
  double dt_s = 0;
};

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The stability verdict of a row: "stable", "spectral_abscissa" (1/s), "delay_margin_s".
void AddStability(const sim::LoopStability& st, nlohmann::json* row) {
  (*row)["stable"] = st.stable;
  (*row)["spectral_abscissa"] = NumberOrNull(st.spectral_abscissa);
  (*row)["delay_margin_s"] = NumberOrNull(st.delay_margin_s);
}

nlohmann::json PerOutput(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = NumberOrNull(v[i]);
  return j;
}

// A measured profile ([road] type = "profile"): one deterministic run over the whole profile at
// speed v0 per delay (and open loop); the RMS over the run.
int RunProfileRms(const RmsOptions& o, const Config& config, const Eigen::MatrixXd& K, const std::vector<double>& taus) {
  const auto& g = config.plant.dynamics;
  const auto& out = config.plant.physical;
  const double dt = o.common.given("--dt") ? o.dt_s : config.simulation.dt_s;
  const RoadInput road = MakeRoadInput(config, "profile", dt, 0.0, 0, 1);
  sim::SimulatorOptions so;
  so.dt_s = dt;
  so.duration_s = road.default_duration_s;
  so.store_outputs = false;
  nlohmann::json j = Envelope("rms", config);
  j["method"] = "profile";
  j["profile"] = config.road.profile_path;
  j["v0_m_s"] = config.road.speed_m_s;
  j["duration_s"] = so.duration_s;
  j["K"] = MatrixToJson(K);
  const auto ol = sim::Simulate(g, out, Eigen::MatrixXd::Zero(g.m(), g.n()), 0.0, road.w, so);
  j["open_loop"] = PerOutput(out.names, ol.metrics.rms);
  nlohmann::json results = nlohmann::json::array();
  int code = kExitOk;
  for (double tau : taus) {
    const auto r = sim::Simulate(g, out, K, tau, road.w, so);
    nlohmann::json row = {{"tau_s", tau}, {"termination", sim::ToString(r.termination)}};
    const sim::LoopStability st = sim::DelayedLoopStability(g, K, tau);
    AddStability(st, &row);
    row["closed_loop"] = r.IsUsable() && st.stable ? PerOutput(out.names, r.metrics.rms) : nlohmann::json(nullptr);
    if (!r.IsUsable() || !st.stable) code = kExitNotCertified;
    results.push_back(row);
  }
  j["results"] = results;
  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) {
    std::printf("RMS over the profile %s at %g m/s (%g s)\n", config.road.profile_path.c_str(), config.road.speed_m_s, so.duration_s);
    for (size_t i = 0; i < out.names.size(); ++i) std::printf("  open loop %-12s %.6g\n", out.names[i].c_str(), ol.metrics.rms[i]);
    for (const auto& row : results) {
      std::printf("  tau = %s:", Ms(row["tau_s"].get<double>(), 1).c_str());
      if (!row["stable"].get<bool>()) std::printf(" unstable loop: no RMS");
      else if (row["closed_loop"].is_null()) std::printf(" %s", row["termination"].get<std::string>().c_str());
      else for (const auto& n : out.names) std::printf(" %s %.6g", n.c_str(), row["closed_loop"][n].get<double>());
      std::printf("\n");
    }
  }
  return code;
}

int RunRms(const RmsOptions& o) {
  const GivenFlags& given = o.common.given;
  const Config config = LoadConfigOrDefault(o.common.config_path);
  RefuseProblemSections(config, "rms");
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path, o.gain_file, config.road.profile_path});
  given.RefuseBoth("--gain", "--gain-file", "give one of them (both name the gain)");
  // The library's names of the methods (sim::TableMethod).
  const bool exact = o.method == sim::ToString(sim::TableMethod::kExact);
  const bool monte_carlo = o.method == sim::ToString(sim::TableMethod::kMonteCarlo);
  if (!exact && !monte_carlo) throw UsageError("--method: expected exact or monte_carlo, got '" + o.method + "'");
  const bool profile = config.road.type == "profile";
  given.RefuseUnless(!profile, {"--method", "--runs", "--seed", "--threads"},
                     "on a measured profile ([road] type = \"profile\" in " + config.path +
                         "): one deterministic run over the profile per delay");
  given.RefuseUnless(profile || monte_carlo, {"--runs", "--seed", "--threads", "--dt"},
                     "with --method exact (the steady state at the road's harmonics: no draws, no time steps)");
  if (given("--runs")) CheckIntRange(o.runs, 1, 1000000, "--runs");
  if (given("--threads")) CheckIntRange(o.threads, 0, 4096, "--threads");
  if (given("--seed") && o.seed < 0) throw UsageError("--seed: must be an integer >= 0, got " + std::to_string(o.seed));
  if (given("--dt")) CheckInRange(o.dt_s, 0.0, 0.1, "--dt", "s");
  const Eigen::MatrixXd K = RequireGain(o.gain, o.gain_file, config);
  std::vector<double> taus = o.tau_s.empty() ? std::vector<double>{0.0} : o.tau_s;
  CheckDelays(taus, "--tau");
  if (profile) return RunProfileRms(o, config, K, taus);
  const roads::HarmonicRoadParams road = HarmonicRoadFromConfig(config.road);
  std::string why;
  if (!road.IsValid(&why)) throw InputError(config.path, config.road.line, "road", why);
  const auto& g = config.plant.dynamics;
  const auto& out = config.plant.physical;
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(g.m(), g.n());

  sim::MonteCarloOptions mc;
  mc.runs = given("--runs") ? o.runs : config.simulation.runs;
  mc.duration_s = config.road.duration_s;
  mc.base_seed = given("--seed") ? static_cast<uint64_t>(o.seed) : config.simulation.seed;
  mc.threads = given("--threads") ? o.threads : config.simulation.threads;
  mc.simulator.dt_s = given("--dt") ? o.dt_s : config.simulation.dt_s;
  if (!mc.IsValid(&why)) throw UsageError(why);

  nlohmann::json j = Envelope("rms", config, monte_carlo ? std::vector<uint64_t>{mc.base_seed} : std::vector<uint64_t>{});
  j["method"] = o.method;
  j["K"] = MatrixToJson(K);
  j["road"] = {{"Sg0", road.psd.Sg0_m3}, {"n1", road.psd.n1}, {"n2", road.psd.n2}, {"Omega0", road.psd.Omega0_rad_per_m},
               {"v0_m_s", road.v0_m_per_s}, {"l_m", road.length_m}, {"Nf", road.harmonics}, {"T_s", mc.duration_s}};
  if (monte_carlo) j["runs"] = mc.runs;
  nlohmann::json results = nlohmann::json::array();
  nlohmann::json open;
  // The open loop of an unstable plant has no RMS either: null values and "open_loop_stable":
  // false (the plant's property, not a failure of the gain: the exit code is the closed loop's).
  const sim::LoopStability open_st = sim::DelayedLoopStability(g, K0, 0.0);
  j["open_loop_stable"] = open_st.stable;
  if (!open_st.stable) {
    open = PerOutput(out.names, Eigen::VectorXd::Constant(out.q(), NAN));
  } else if (exact) {
    const auto ol = sim::ExactSteadyStateRmsOpenLoop(g, out, road);
    open = PerOutput(out.names, ol.rms);
  } else {
    mc.progress = ProgressPrinter("rms open loop", o.common.quiet);
    const auto ol = sim::RunMonteCarlo(g, out, K0, 0.0, road, mc);
    open = PerOutput(out.names, ol.rms);
  }
  j["open_loop"] = open;
  int code = kExitOk;
  for (double tau : taus) {
    nlohmann::json row = {{"tau_s", tau}};
    // Stability at this τ from the exact stability intervals (cross-checked with the rightmost
    // roots): an unstable loop has no RMS, so its values are null and the exit code is 1.
    const sim::LoopStability st = sim::DelayedLoopStability(g, K, tau);
    AddStability(st, &row);
    if (!st.stable) code = kExitNotCertified;
    if (exact) {
      const auto r = sim::ExactSteadyStateRms(g, out, K, tau, road);
      row["closed_loop"] = PerOutput(out.names, r.rms);
      row["finite"] = r.finite;
    } else {
      mc.progress = ProgressPrinter("rms tau=" + Ms(tau, 1), o.common.quiet);
      const auto r = sim::RunMonteCarlo(g, out, K, tau, road, mc);
      const Eigen::VectorXd nan = Eigen::VectorXd::Constant(out.q(), NAN);
      row["closed_loop"] = PerOutput(out.names, st.stable ? r.rms : nan);
      row["closed_loop_rms_std"] = PerOutput(out.names, st.stable ? r.rms_std : nan);
      row["termination"] = sim::ToString(r.termination);
      row["diverged"] = r.diverged;
      row["wall_s"] = r.wall_s;
      if (!r.IsUsable()) code = kExitNotCertified;
    }
    results.push_back(row);
  }
  j["results"] = results;
  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) {
    std::printf("RMS on the random road (Sg0 = %g m^3, %s)\n", road.psd.Sg0_m3, o.method.c_str());
    std::printf("%-10s", "tau");
    for (const auto& n : out.names) std::printf(" %14s", n.c_str());
    std::printf("\n%-10s", "open loop");
    if (!open_st.stable) {
      std::printf(" unstable (rightmost root %s 1/s): no RMS\n", Fmt("%+.4g", open_st.spectral_abscissa).c_str());
    } else {
      for (const auto& n : out.names) std::printf(" %14.6g", open[n].is_null() ? NAN : open[n].get<double>());
      std::printf("\n");
    }
    for (const auto& row : results) {
      std::printf("%-10s", Ms(row["tau_s"].get<double>(), 1).c_str());
      if (!row["stable"].get<bool>()) {
        std::printf(" unstable (rightmost root %s 1/s, delay margin %s): no RMS\n",
                    row["spectral_abscissa"].is_null() ? "?" : Fmt("%+.4g", row["spectral_abscissa"].get<double>()).c_str(),
                    row["delay_margin_s"].is_null() ? "none" : Ms(row["delay_margin_s"].get<double>(), 3).c_str());
        continue;
      }
      for (const auto& n : out.names) {
        const auto& v = row["closed_loop"][n];
        std::printf(" %14.6g", v.is_null() ? NAN : v.get<double>());
      }
      std::printf("\n");
    }
  }
  return code;
}

}  // namespace

void AddRmsCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<RmsOptions>();
  CLI::App* sub = app.add_subcommand("rms",
      "RMS values of Eqs. (33)-(35), exact or Monte Carlo\n"
      "RMS of every output on the random road of Eq. (32) (Eqs. 33-35), open and closed loop, at each\n"
      "delay. --method exact: the steady-state expectation at the road's harmonics (exact over the\n"
      "whole periods of Eq. 32); --method monte_carlo: mean over --runs seeded road draws, simulated\n"
      "from zero state over T. At a delay where the closed loop is unstable (decided from its exact\n"
      "stability intervals and rightmost characteristic roots) there is no RMS: the row has\n"
      "\"stable\": false, null values, and the exit code is 1.\n"
      "Example: tausynth rms -c data/quarter_car.toml --tau 0,0.02,0.04 --method monte_carlo --runs 100");
  AddCommonOptions(sub, &o->common, false);
  sub->add_option("--gain", o->gain, "gain K, rows separated by ';' (default: [gain] K)");
  sub->add_option("--gain-file", o->gain_file, "read K from a design JSON file");
  sub->add_option("--tau", o->tau_s, "delays, s, comma-separated (default 0)")->delimiter(',');
  sub->add_option("--method", o->method, "exact or monte_carlo (default exact)");
  sub->add_option("--runs", o->runs, "Monte Carlo draws, >= 1 (default: [simulation] runs = 100; monte_carlo only)");
  sub->add_option("--threads", o->threads, "worker threads, 0 = all cores (default: [simulation] threads; monte_carlo only)");
  sub->add_option("--seed", o->seed, "base seed of the road draws, >= 0 (default: [simulation] seed; monte_carlo only)");
  sub->add_option("--dt", o->dt_s, "fixed step, s, in (0, 0.1] (default: [simulation] dt; monte_carlo or a profile road)");
  sub->callback([run, o]() { *run = [o]() { return RunRms(*o); }; });
}

}  // namespace tausynth::cli
