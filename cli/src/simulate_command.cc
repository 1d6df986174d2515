// tausynth simulate: the time response x' = A x + B1 w + B2 u(t − τ), u = K x, zero history, on
// the bump (Eq. 30), a random road (Eq. 32) or a measured profile, written as CSV:
// t_s, zr_m, w_m_per_s, then the physical outputs (quarter car: accel, susp_defl, tyre_defl, force).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "app.h"
#include "tausynth/contract/problem_config.h"
#include "command_support.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/gain_source.h"
#include "tausynth/contract/output.h"
#include "output_paths.h"
#include "tausynth/contract/road_input.h"
#include "tausynth/contract/simulation_verdict.h"
#include "tausynth/sim/loop_stability.h"
#include "tausynth/sim/response_growth.h"

namespace tausynth::cli {
namespace {

struct SimulateOptions {
  CommonOptions common;
  std::string gain, gain_file, road;
  bool open_loop = false;
  double tau_s = 0.0;
  double dt_s = 0.0;
  double t_end_s = 0.0;
  int stride = 1;
  int64_t seed = -1;
};

// The memory a run needs, bytes: the disturbance at half steps (p rows), the stored outputs and
// the CSV text. Estimated before anything is allocated so that a tiny --dt is refused with the
// figure instead of ending in std::bad_alloc.
double EstimateBytes(const Config& config, double dt, double duration_s, int stride) {
  const double half_steps = 2.0 * duration_s / dt + 2.0;
  const double rows = duration_s / dt / stride + 1.0;
  const double outputs = static_cast<double>(config.plant.physical.C.rows());
  return 8.0 * half_steps * (config.plant.dynamics.p() + 1) + rows * (8.0 * (outputs + 2) + 18.0 * (outputs + 3));
}

double MemoryLimitBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double half = pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * static_cast<double>(page) : 4e9;
  return std::min(4.0 * 1024 * 1024 * 1024, half);
}

int RunSimulate(const SimulateOptions& o) {
  const GivenFlags& given = o.common.given;
  const Config config = LoadConfigOrDefault(o.common.config_path);
  RefuseProblemSections(config, "simulate");
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path, o.gain_file, config.road.profile_path});
  given.RefuseBoth("--gain", "--gain-file", "give one of them (both name the gain)");
  given.RefuseUnless(!o.open_loop, {"--gain", "--gain-file"}, "with --open-loop (u = 0)");
  const std::string road_type = given("--road") ? o.road : config.road.type;
  if (road_type != "bump" && road_type != "random" && road_type != "profile")
    throw UsageError("--road: unknown road type '" + road_type + "' (expected bump, random or profile)");
  given.RefuseUnless(road_type == "random", {"--seed"}, "on a " + road_type + " road (only the random road is seeded)");
  const sim::DelayedPlant& g = config.plant.dynamics;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(g.m(), g.n());
  if (!o.open_loop) K = RequireGain(o.gain, o.gain_file, config);
  CheckDelay(o.tau_s, "--tau", true);
  const double dt = given("--dt") ? CheckInRange(o.dt_s, 0.0, 0.1, "--dt", "s") : config.simulation.dt_s;
  CheckIntRange(o.stride, 1, 1000000000, "--stride");
  if (given("--t-end")) CheckPositive(o.t_end_s, "--t-end", "s");
  if (given("--seed")) CheckIntRange(static_cast<long>(std::min<int64_t>(o.seed, 1L << 62)), 0, 1L << 62, "--seed");
  const uint64_t seed = given("--seed") ? static_cast<uint64_t>(o.seed) : config.simulation.seed;
  const double t_end = given("--t-end") ? o.t_end_s : config.simulation.t_end_s;
  // The run's length is known before the road is built except for a profile (its length / v0).
  const double known_T = t_end > 0 ? t_end : road_type == "bump" ? 3.0 : road_type == "random" ? config.road.duration_s : 0.0;
  if (known_T > 0) {
    const double bytes = EstimateBytes(config, dt, known_T, o.stride), limit = MemoryLimitBytes();
    if (bytes > limit)
      throw UsageError("--dt " + Fmt(dt) + " s over " + Fmt(known_T) + " s needs about " + Fmt(bytes / 1e9) +
                       " GB (more than the " + Fmt(limit / 1e9) + " GB allowed); give a larger --dt or a shorter --t-end");
  }
  const RoadInput road = MakeRoadInput(config, road_type, dt, t_end, seed, o.stride);

  sim::SimulatorOptions so;
  so.dt_s = dt;
  so.duration_s = t_end > 0 ? t_end : road.default_duration_s;
  so.output_stride = o.stride;
  so.store_outputs = true;
  const sim::SimulationResult r = sim::Simulate(g, config.plant.physical, K, o.tau_s, road.w, so);
  const SimulationVerdict verdict = JudgeSimulation(g, K, o.tau_s, r, r.y);
  const std::string& termination = verdict.termination;

  // CSV: built in memory, written atomically.
  std::ostringstream csv;
  csv << std::setprecision(10);
  csv << "t_s,zr_m,w_m_per_s";
  for (const auto& n : config.plant.physical.names) csv << "," << n;
  csv << "\n";
  const double h = 0.5 * dt;
  for (long k = 0; k < r.t_s.size(); ++k) {
    const double t = r.t_s[k];
    double w[64] = {0};
    if (g.p() <= 64) road.w.Eval(std::min(t, so.duration_s), w);
    csv << t << "," << (k < road.zr_m.size() ? road.zr_m[k] : NAN) << "," << w[0];
    for (int i = 0; i < r.y.rows(); ++i) csv << "," << r.y(i, k);
    csv << "\n";
  }
  (void)h;

  nlohmann::json j = Envelope("simulate", config, road.type == "random" ? std::vector<uint64_t>{seed} : std::vector<uint64_t>{});
  j["road"] = road.type;
  j["tau_s"] = o.tau_s;
  j["dt_s"] = dt;
  j["duration_s"] = so.duration_s;
  j["K"] = MatrixToJson(K);
  AddSimulationVerdict(verdict, r, &j);
  nlohmann::json metrics = nlohmann::json::object();
  for (int i = 0; i < r.metrics.q(); ++i)
    metrics[config.plant.physical.names[i]] = {{"rms", NumberOrNull(r.metrics.rms[i])},
                                               {"peak_abs", NumberOrNull(r.metrics.peak_abs[i])}};
  j["metrics"] = metrics;
  j["csv"] = o.common.output_path;
  j["road_note"] = road.note.empty() ? nlohmann::json(nullptr) : nlohmann::json(road.note);

  if (!o.common.output_path.empty()) WriteFileAtomic(o.common.output_path, csv.str());
  if (o.common.json) {
    EmitJson(j, "", true);
  } else {
    if (o.common.output_path.empty()) std::fputs(csv.str().c_str(), stdout);
    std::fprintf(stderr, "simulate: %s road, tau = %s, %s; %ld %s steps of %s (fastest rate of the loop %s 1/s)\n",
                 road.type.c_str(), Ms(o.tau_s).c_str(), termination.c_str(), r.steps,
                 sim::ToString(r.integrator).c_str(), Ms(dt).c_str(), FormatNumber(r.fastest_rate_per_s).c_str());
    if (!road.note.empty()) std::fprintf(stderr, "  note: %s\n", road.note.c_str());
    if (!verdict.diverging.empty()) std::fprintf(stderr, "  DIVERGING: %s\n", verdict.diverging.c_str());
    else if (r.termination == sim::SimulationTermination::kUnresolved)
      std::fprintf(stderr, "  UNRESOLVED: %s\n", r.message.c_str());
    else if (!r.IsUsable()) std::fprintf(stderr, "  DIVERGED: %s\n", r.message.c_str());
    for (int i = 0; i < r.metrics.q(); ++i)
      std::fprintf(stderr, "  %-12s rms %.6g  peak %.6g %s\n", config.plant.physical.names[i].c_str(), r.metrics.rms[i],
                   r.metrics.peak_abs[i], config.plant.physical.units.empty() ? "" : config.plant.physical.units[i].c_str());
  }
  return verdict.exit_code;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate",
      "Time response on a bump, random road or profile, as CSV\n"
      "Time response with u(t) = K x(t - tau) (zero history, fixed step RK4 with exact handling of a\n"
      "fractional delay) on a road, as CSV: t_s, zr_m, w_m_per_s, then the plant's outputs. A loop\n"
      "faster than RK4 resolves at --dt (dt x fastest rate > 1) is stepped exactly without delay\n"
      "(matrix exponential; JSON \"integrator\": \"exponential\"); with a delay it is \"unresolved\".\n"
      "The run's termination (JSON \"termination\", and the summary on stderr) is \"completed\",\n"
      "\"diverged\" (a value overflowed: results up to then) or \"diverging\" (it reached the end, but the\n"
      "closed loop is unstable at this delay - a characteristic root in the right half-plane - or the\n"
      "response grows exponentially), or \"unresolved\" (the step does not resolve the loop: give a\n"
      "smaller --dt). Exit 0 if completed, 1 if diverged or diverging, 4 if unresolved.\n"
      "Example: tausynth simulate -c data/quarter_car.toml --road bump --tau 0.024 -o bump.csv");
  CommonFlagsSpec spec;
  spec.output_help = "write the CSV time series to this file (atomically; default: stdout)";
  AddCommonOptions(sub, &o->common, spec);
  sub->add_option("--gain", o->gain, "gain K, rows separated by ';' (default: [gain] K)");
  sub->add_option("--gain-file", o->gain_file, "read K from a design JSON file");
  sub->add_flag("--open-loop", o->open_loop, "u = 0 (passive suspension)");
  sub->add_option("--road", o->road, "bump (Eq. 30), random (Eq. 32) or profile (default: [road] type)");
  sub->add_option("--tau", o->tau_s, "actuator delay, s, in [0, 10] (default 0)");
  sub->add_option("--dt", o->dt_s, "fixed step, s, in (0, 0.1] (default: [simulation] dt = 1 ms)");
  sub->add_option("--t-end", o->t_end_s, "duration, s, > 0 (default: [simulation] t_end, else bump 3 s, random T, profile its length / v0)");
  sub->add_option("--stride", o->stride, "write every k-th step, >= 1 (default 1)");
  sub->add_option("--seed", o->seed, "seed of the random road, >= 0 (default: [simulation] seed; random road only)");
  sub->callback([run, o]() { *run = [o]() { return RunSimulate(*o); }; });
}

}  // namespace tausynth::cli
