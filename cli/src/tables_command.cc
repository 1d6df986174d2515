// tausynth tables: Tables 1-3 of the paper (RMS of acceleration in m/s², suspension and tyre
// deflection in cm; S_g(Ω0) ∈ {16, 64, 256, 1024}·10⁻⁶ m³; τ ∈ {0, 20, 40} ms; open and closed
// loop), side by side with the printed values and the difference.

#include <cmath>
#include <cstdio>

#include "app.h"
#include "tausynth/contract/problem_config.h"
#include "command_support.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/gain_source.h"
#include "tausynth/contract/output.h"
#include "output_paths.h"
#include "tables_support.h"

namespace tausynth::cli {
namespace {

struct TablesOptions {
  CommonOptions common;
  std::string gain, gain_file, method = "exact", printed;
  int runs = 0;
  int threads = -1;
  int64_t seed = -1;
  double tolerance = -1;
  double horizon_s = 0;
};

int RunTables(const TablesOptions& o) {
  const GivenFlags& given = o.common.given;
  const Config config = LoadConfigOrDefault(o.common.config_path);
  RefuseProblemSections(config, "tables");
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path, o.gain_file, o.printed});
  given.RefuseBoth("--gain", "--gain-file", "give one of them (both name the gain)");
  if (config.plant.type != "quarter_car")
    throw UsageError("tables: the paper's tables need a quarter-car plant ([plant] type = \"quarter_car\")");
  if (o.method != "exact" && o.method != "exact_finite" && o.method != "monte_carlo")
    throw UsageError("--method: expected exact, exact_finite or monte_carlo, got '" + o.method + "'");
  given.RefuseUnless(o.method == "exact_finite", {"--horizon"}, "without --method exact_finite");
  given.RefuseUnless(o.method == "monte_carlo", {"--runs", "--seed", "--threads"}, "without --method monte_carlo");
  if (given("--horizon")) CheckPositive(o.horizon_s, "--horizon", "s");
  if (given("--runs")) CheckIntRange(o.runs, 1, 1000000, "--runs");
  if (given("--threads")) CheckIntRange(o.threads, 0, 4096, "--threads");
  if (given("--seed") && o.seed < 0) throw UsageError("--seed: must be an integer >= 0, got " + std::to_string(o.seed));
  if (given("--tolerance")) CheckNonNegative(o.tolerance, "--tolerance", "(table units)");
  const Eigen::MatrixXd K = RequireGain(o.gain, o.gain_file, config);
  TablesRequest req;
  req.method = o.method;
  req.horizon_s = given("--horizon") ? o.horizon_s : 0.0;
  req.runs = given("--runs") ? o.runs : config.simulation.runs;
  req.threads = given("--threads") ? o.threads : config.simulation.threads;
  req.seed = given("--seed") ? static_cast<uint64_t>(o.seed) : config.simulation.seed;
  req.printed_path = o.printed.empty() ? DataDir() + "/paper/tables.csv" : o.printed;
  req.quiet = o.common.quiet;
  nlohmann::json j = Envelope("tables", config, o.method == "monte_carlo" ? std::vector<uint64_t>{req.seed} : std::vector<uint64_t>{});
  j.update(ComputeTablesJson(config, K, req));
  // A cell where the loop is unstable is a negative answer (no RMS exists there): exit 1.
  int code = j.value("unstable_cells", 0) > 0 ? kExitNotCertified : kExitOk;
  if (given("--tolerance")) {
    j["tolerance"] = o.tolerance;
    const double worst = j["max_abs_closed_loop_difference"].is_null() ? INFINITY
                                                                         : j["max_abs_closed_loop_difference"].get<double>();
    j["within_tolerance"] = worst <= o.tolerance && j.value("unstable_cells", 0) == 0;
    if (!j["within_tolerance"].get<bool>()) code = kExitNotCertified;
  }
  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) PrintTables(j);
  return code;
}

}  // namespace

void AddTablesCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<TablesOptions>();
  CLI::App* sub = app.add_subcommand("tables",
      "Tables 1-3 of the paper beside the printed values\n"
      "Tables 1-3 of the paper for a gain: RMS acceleration (m/s^2), suspension and tyre deflection\n"
      "(cm) on the random road, Sg0 in {16, 64, 256, 1024}e-6 m^3, tau in {0, 20, 40} ms, open and\n"
      "closed loop, beside the printed values. With --tolerance, exit 1 if a closed-loop cell\n"
      "differs from print by more. The steady state (exact) lies up to 0.015 above three printed\n"
      "cells; the exact expectation over T = l/v0 = 5 s (the paper's definition under Eq. 35) is\n"
      "within 0.005 of every printed closed-loop cell: --method exact_finite --horizon 5.\n"
      "A cell at a delay where the loop is unstable (exact stability intervals) has no RMS: it is\n"
      "shown as \"unstable\" (JSON: null value, closed_loop_status \"unstable\") and the exit code is 1.\n"
      "Example: tausynth tables -c data/quarter_car.toml --method monte_carlo --json");
  AddCommonOptions(sub, &o->common, false);
  sub->add_option("--gain", o->gain, "gain K, rows separated by ';' (default: [gain] K)");
  sub->add_option("--gain-file", o->gain_file, "read K from a design JSON file");
  sub->add_option("--method", o->method,
                  "exact (steady state at the harmonics of Eq. 32), exact_finite (the exact expectation over a\n"
                  "finite T from rest, --horizon), or monte_carlo (default exact)");
  sub->add_option("--horizon", o->horizon_s,
                  "T for exact_finite, s, > 0 (default [road] T = 100 s; the printed tables match T = l/v0 = 5 s)");
  sub->add_option("--runs", o->runs, "Monte Carlo draws per cell (default: [simulation] runs = 100)");
  sub->add_option("--threads", o->threads, "worker threads, 0 = all cores");
  sub->add_option("--seed", o->seed, "base seed (default: [simulation] seed)");
  sub->add_option("--printed", o->printed, "CSV of the printed tables (default: data/paper/tables.csv)");
  sub->add_option("--tolerance", o->tolerance, "largest allowed |closed loop - print|, >= 0 (table units)");
  sub->callback([run, o]() { *run = [o]() { return RunTables(*o); }; });
}

}  // namespace tausynth::cli
