// tausynth search: outer searches over the certified designs, driven by NLopt (bracket_search.h).
//   --max-tau-bar --gamma G   the largest tau_bar Theorem 1 certifies (to --tol s, default 0.1 ms)
//   --min-gamma --tau-bar T   the smallest certified gamma (to --rel-tol, default 0.1 %)
//   --frontier                gamma_min as a function of tau_bar on [0, --tau-bar-max]
// With --fixed-gain (K from --gain, --gain-file or [gain]) the condition is Theorem 1 with K fixed
// (Eqs. 27, 19: an LMI), so the bracket is a true one for that gain. Theorem 1 with K free is
// non-convex and Ipopt is local: the far end of a bracket is "not found", never "infeasible".
// With [controller] (output feedback, structure masks) or [robust] (a plant set) the max-tau_bar
// and min-gamma searches probe designs of that problem (bessel_legendre: the controller found on
// the true worst-case norm, then certified by the hierarchy from its matrices).

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "app.h"
#include "tausynth/contract/problem_config.h"
#include "progress_reporter.h"
#include "command_support.h"
#include "design_flags.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/gain_source.h"
#include "tausynth/contract/output.h"
#include "output_paths.h"
#include "search_print.h"
#include "tausynth/contract/method_rules.h"
#include "tausynth/contract/search_json.h"

namespace tausynth::cli {
namespace {

struct SearchCommandOptions {
  CommonOptions common;
  bool max_tau_bar = false, min_gamma = false, frontier = false, fixed_gain = false;
  std::string gain, gain_file, algorithm = "nlopt", csv_path, method;
  double gamma = -1, tau_bar_s = -1, tau_bar_max_s = -1;
  double tol_s = 1e-4, rel_tol = 1e-3;
  int points = 20;
  SolverSettings solver;
  bool no_paper_seeds = false;
};

int RunSearch(SearchCommandOptions o) {
  const GivenFlags& given = o.common.given;
  const int modes = int(o.max_tau_bar) + int(o.min_gamma) + int(o.frontier);
  if (modes != 1) throw UsageError("search: give exactly one of --max-tau-bar, --min-gamma, --frontier");
  const char* mode = o.max_tau_bar ? "--max-tau-bar" : o.min_gamma ? "--min-gamma" : "--frontier";
  const Config config = LoadConfigOrDefault(o.common.config_path);
  RefuseDesignOnlyKeys(config, "search");
  // [controller] and [robust] (problem_config.h): --max-tau-bar and --min-gamma search designs of
  // the problem, each probe certified by the hierarchy from its matrices; --frontier and
  // --fixed-gain are state feedback on one plant.
  const bool problem_mode = HasProblemSections(config);
  if (problem_mode) {
    const bool ctl = config.controller.present;
    const std::string section = ctl ? "controller" : "robust";
    const int line = ctl ? config.controller.line : config.robust.line;
    if (o.frontier)
      throw InputError(config.path, line, section,
                       "search --frontier takes state feedback on one plant; a [" + section +
                           "] problem is searched by --max-tau-bar and --min-gamma (or `sweep` over tau_bar)");
    if (o.fixed_gain)
      throw InputError(config.path, line, section,
                       "--fixed-gain certifies a state-feedback K on one plant; a [" + section +
                           "] problem's given controller is analysed by `analyze` (search designs one)");
    if (config.controller.given)
      throw InputError(config.path, config.controller.given_line, "controller",
                       "a given controller is analysed by `analyze` and re-verified by `check`; search finds one "
                       "(remove F, or Ac, Bc, Cc, Dc)");
  }
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path, o.gain_file});
  CheckOutputPath(o.csv_path, "--csv", {o.common.config_path, o.gain_file});
  CheckDistinctOutputs(o.common.output_path, "-o", o.csv_path, "--csv");
  // Every flag must do something in the chosen mode.
  given.RefuseUnless(o.fixed_gain, {"--gain", "--gain-file"}, "without --fixed-gain (the search designs K otherwise)");
  given.RefuseBoth("--gain", "--gain-file", "give one of them (both name the gain)");
  given.RefuseUnless(o.max_tau_bar, {"--gamma", "--tol"}, std::string("with ") + mode + " (they belong to --max-tau-bar)");
  given.RefuseUnless(o.min_gamma, {"--tau-bar"}, std::string("with ") + mode + " (it belongs to --min-gamma)");
  given.RefuseUnless(o.min_gamma, {"--rel-tol"}, std::string("with ") + mode + " (it belongs to --min-gamma)");
  given.RefuseUnless(o.frontier, {"--tau-bar-max", "--points", "--csv"}, std::string("with ") + mode + " (they belong to --frontier)");
  given.RefuseUnless(!o.frontier, {"--algorithm"}, "with --frontier (each point is one min-gamma design, no bracket)");
  SearchRequest req;
  if (!synth::FromString(o.algorithm, &req.algorithm)) throw UsageError("--algorithm: expected nlopt or bisection, got '" + o.algorithm + "'");
  if (given("--tol")) CheckInRange(o.tol_s, 0.0, 1.0, "--tol", "s");
  if (given("--rel-tol")) CheckInRange(o.rel_tol, 0.0, 1.0, "--rel-tol");
  if (given("--points")) CheckIntRange(o.points, 2, 1000, "--points");
  if (given("--method") && !MethodHasRole(o.method, MethodRole::kSearch))
    throw UsageError("--method: expected " + MethodList(MethodRole::kSearch) + ", got '" + o.method + "'");
  o.solver.paper_seeds = !o.no_paper_seeds;
  req.solver = o.solver;
  req.tol_s = o.tol_s;
  req.rel_tol = o.rel_tol;
  req.gamma = given("--gamma") ? CheckGamma(o.gamma, "--gamma") : config.design.gamma;
  req.tau_bar_s = given("--tau-bar") ? CheckDelay(o.tau_bar_s, "--tau-bar", true) : config.design.tau_bar_s;
  const bool delay_free = o.min_gamma && req.tau_bar_s == 0.0;
  if (delay_free && problem_mode) {
    const std::string why = "the delay-free optimum (tau_bar = 0) is the BRL's, state feedback on one plant; a [" +
                            std::string(config.controller.present ? "controller" : "robust") +
                            "] problem needs tau_bar > 0 s";
    if (given("--tau-bar")) throw UsageError("--tau-bar: " + why);
    throw InputError(config.path, config.design.tau_bar_line, "design.tau_bar", why + "; give --tau-bar");
  }
  given.RefuseUnless(!delay_free, {"--rel-tol", "--algorithm"},
                     "at tau_bar = 0 (the delay-free optimum is one convex solve, no bracket)");
  // The condition: --method, else [design] method. A brl config has no tau_bar to search; at
  // tau_bar = 0 the min-gamma search is the BRL's own question.
  std::string method = o.method;
  if (!given("--method")) {
    method = config.design.method;
    if (!MethodHasRole(method, MethodRole::kSearch) && !delay_free)
      throw InputError(config.path, config.design.method_line, "design.method",
                       std::string("search ") + mode + " searches with " + MethodList(MethodRole::kSearch) + "; " +
                           method + " is delay-free" + (o.min_gamma ? " (it answers --tau-bar 0 only)" : "") +
                           ": give --method");
  }
  if (o.min_gamma && !given("--tau-bar") && !(req.tau_bar_s >= 0))
    throw InputError(config.path, config.design.tau_bar_line, "design.tau_bar", "must be >= 0 s; give --tau-bar");
  CheckSolverFlags(o.solver, given, method);
  if (problem_mode) CheckProblemMethod(config, method, given("--method"));
  req.method = method;
  if (!o.common.quiet) {
    req.on_probe = [tau = o.max_tau_bar](const synth::SearchProbe& p) {
      if (tau)
        std::fprintf(stderr, "  tau_bar = %s: %s (solver margin %.3g, %s, %d solves)\n", Ms(p.value, 3).c_str(),
                     p.certified ? "certified" : "not certified", p.margin, p.kind.c_str(), p.solves);
      else
        std::fprintf(stderr, "  gamma = %.6g: %s (solver margin %.3g, %s, %d solves)\n", p.value,
                     p.certified ? "certified" : "not certified", p.margin, p.kind.c_str(), p.solves);
    };
  }
  if (o.fixed_gain) req.K = RequireGain(o.gain, o.gain_file, config);
  MakeDesignOptions(config, req.solver);  // the remaining solver options, before any work

  nlohmann::json j = Envelope("search", config, {o.solver.seed});
  int code = kExitOk;
  // Progress at least every 5 s (what runs, counts, the best so far); the probes' own lines above.
  ProgressReporter progress("search", o.common.quiet);
  req.progress = progress.Sink();
  if (o.max_tau_bar || o.min_gamma) {
    const nlohmann::json r = o.max_tau_bar ? SearchMaxTauBar(config, req) : SearchMinGamma(config, req);
    j.update(r);
    // A search stopped before its bracket closed (--time-limit, Ctrl-C) is incomplete: the
    // bracket so far is written, exit 4; with nothing certified, exit 1.
    const std::string t = r.value("termination", std::string());
    code = r["best_certified"].is_null() ? kExitNotCertified
           : (t == "time_limit" || t == "cancelled") ? kExitIncomplete
                                                     : kExitOk;
  } else {
    req.points = o.points;
    // The frontier needs a range: [0, tau_bar_max] with tau_bar_max > 0 (an empty range would
    // compute the same delay-free point --points times).
    if (given("--tau-bar-max")) {
      req.tau_bar_max_s = CheckDelay(o.tau_bar_max_s, "--tau-bar-max", false);
    } else {
      req.tau_bar_max_s = 2.0 * config.design.tau_bar_s;
      if (!(req.tau_bar_max_s > 0.0))
        throw InputError(config.path, config.design.tau_bar_line, "design.tau_bar",
                         "--frontier: the range [0, 2 x tau_bar] is empty (tau_bar = " + Fmt(config.design.tau_bar_s) +
                             " s); give --tau-bar-max");
    }
    const nlohmann::json r = Frontier(config, req);
    j.update(r);
    if (!o.csv_path.empty()) WriteFileAtomic(o.csv_path, FrontierCsv(r));
    code = r["certified_points"].get<int>() == static_cast<int>(r["points"].size()) ? kExitOk : kExitNotCertified;
  }
  progress.Finish();
  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) PrintSearch(j);
  return code;
}

}  // namespace

void AddSearchCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<SearchCommandOptions>();
  CLI::App* sub = app.add_subcommand("search",
      "Largest certified tau_bar, smallest gamma, gamma-tau_bar frontier\n"
      "Outer searches driven by NLopt (COBYLA on the certificate's margin, finished by Brent's\n"
      "method), each probe warm-started from the nearest certified design:\n"
      "  --max-tau-bar --gamma G   largest tau_bar certified by Theorem 1 (to --tol, default 0.1 ms;\n"
      "                            searched up to 10 s: termination all_certified beyond that)\n"
      "  --min-gamma --tau-bar T   smallest certified gamma (to --rel-tol, default 0.1 %)\n"
      "  --frontier                gamma_min(tau_bar) at --points points on [0, --tau-bar-max]\n"
      "The result is a bracket: best_certified (a design that passed the independent certificate)\n"
      "and not_found_beyond (probed, not certified). With K free, Theorem 1 is non-convex and the\n"
      "solver local, so that end is 'not found', not 'infeasible'; multi-start (BRL gain, published\n"
      "gains, seeded random starts) pushes the good end. --fixed-gain analyses a given K instead\n"
      "(an LMI: a true bracket for that gain). Every certified design is validated in sim (exact\n"
      "delay margin, true H-inf norm over [0, tau_bar]) with the conservatism ratios.\n"
      "--algorithm bisection is the baseline: bisection with independent probes (full multi-start,\n"
      "no warm start). 'solves' counts NLP solves (one per start), 'probe_count' the probes.\n"
      "With [controller] (static or dynamic output feedback, structure masks) or [robust] (a plant\n"
      "set), --max-tau-bar and --min-gamma search designs of that problem by bessel_legendre; the\n"
      "result carries the controller and the true worst case, and `check` re-verifies its design.\n"
      "Example: tausynth search -c data/quarter_car.toml --max-tau-bar --gamma 11 --json");
  AddCommonOptions(sub, &o->common, false);
  sub->add_flag("--max-tau-bar", o->max_tau_bar, "search the largest certified tau_bar at --gamma");
  sub->add_flag("--min-gamma", o->min_gamma, "search the smallest certified gamma at --tau-bar");
  sub->add_flag("--frontier", o->frontier, "gamma_min as a function of tau_bar (CSV with --csv)");
  sub->add_flag("--fixed-gain", o->fixed_gain, "analyse a fixed K (Theorem 1 with K fixed) instead of designing");
  sub->add_option("--gain", o->gain, "K for --fixed-gain, rows separated by ';' (default: [gain] K)");
  sub->add_option("--gain-file", o->gain_file, "K for --fixed-gain from a design JSON file");
  sub->add_option("--gamma", o->gamma, "H-inf level for --max-tau-bar, > 0 (default: [design] gamma)");
  sub->add_option("--tau-bar", o->tau_bar_s, "delay bound for --min-gamma, s, in [0, 10]; 0 = the delay-free optimum (BRL) (default: [design] tau_bar)");
  sub->add_option("--tau-bar-max", o->tau_bar_max_s, "right end of the frontier, s, in (0, 10] (default 2 x [design] tau_bar)");
  sub->add_option("--points", o->points, "frontier points including tau_bar = 0, in [2, 1000] (default 20)");
  sub->add_option("--tol", o->tol_s, "--max-tau-bar: bracket width for tau_bar, s, in (0, 1] (default 1e-4)");
  sub->add_option("--rel-tol", o->rel_tol, "--min-gamma: relative bracket width for gamma, in (0, 1] (default 1e-3)");
  sub->add_option("--algorithm", o->algorithm, "nlopt (default) or bisection (the baseline: independent probes)");
  sub->add_option("--method", o->method,
                  "the method (default: [design] method); with --fixed-gain its certificate for that K:\n" +
                      MethodHelp(MethodRole::kSearch));
  sub->add_option("--csv", o->csv_path, "frontier: also write CSV here");
  AddSolverFlags(sub, &o->solver, &o->no_paper_seeds);
  sub->callback([run, o]() { *run = [o]() { return RunSearch(*o); }; });
}

}  // namespace tausynth::cli
