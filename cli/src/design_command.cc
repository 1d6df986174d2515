// tausynth design: synthesise a gain by Theorem 1 (Eqs. 7, 8) or the BRL, certify it from the
// returned matrices alone, validate it in the simulator, and write design.json. Exit 0 only when
// the design is certified (and validation agrees).

#include <cmath>
#include <cstdio>
#include <iostream>

#include "app.h"
#include "progress_reporter.h"
#include "command_support.h"
#include "design_flags.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_report.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/contract/design_warnings.h"
#include "tausynth/contract/errors.h"
#include "flag_checks.h"
#include "tausynth/contract/method_rules.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "output_paths.h"

namespace tausynth::cli {
namespace {

struct DesignCommandOptions {
  CommonOptions common;
  std::string method;
  double gamma = -1;
  double tau_bar_s = -1;
  bool min_gamma = false;
  double min_margin = -1;
  SolverSettings solver;
  bool no_paper_seeds = false;
  bool no_validate = false;
};

int RunDesign(DesignCommandOptions o) {
  const GivenFlags& given = o.common.given;
  const Config config = LoadConfigOrDefault(o.common.config_path);
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path});
  if (given("--method") && !MethodHasRole(o.method, MethodRole::kDesign))
    throw UsageError("--method: expected " + MethodList(MethodRole::kDesign) + ", got '" + o.method + "'");
  const std::string method = given("--method") ? o.method : config.design.method;
  const bool delay_free = !synth::GetMethodInfo(method).delay_dependent;
  given.RefuseUnless(!o.min_gamma, {"--gamma"}, "with --min-gamma (gamma is what it minimises)");
  const double gamma = given("--gamma") ? CheckGamma(o.gamma, "--gamma") : config.design.gamma;
  double tau_bar = config.design.tau_bar_s;
  if (given("--tau-bar")) {
    // Zero passes the range check so that a delay-free request gets the message that says what to
    // use instead (below), not only "must be > 0".
    tau_bar = CheckDelay(o.tau_bar_s, "--tau-bar", delay_free || o.tau_bar_s == 0.0);
    if (delay_free && tau_bar > 0)
      throw UsageError("--tau-bar: method " + method + " is delay-free (it certifies tau_bar = 0 only); for a delay bound use "
                       "--method " + MethodList(MethodRole::kSearch));
    if (!delay_free && !(tau_bar > 0))
      throw UsageError("--tau-bar: " + method + " needs tau_bar > 0 s; use --method brl for no delay");
  } else if (!delay_free && !(tau_bar > 0)) {
    throw InputError(config.path, config.design.tau_bar_line, "design.tau_bar",
                     method + " needs tau_bar > 0 s (got " + Fmt(tau_bar) + "); give --tau-bar, or method brl for no delay");
  } else if (delay_free && tau_bar > 0 && !o.common.quiet) {
    // The config serves every method; a delay-free one does not use its tau_bar, and says so.
    std::fprintf(stderr, "tausynth: note: %s is delay-free: [design] tau_bar = %s s (%s:%d) is not used; the design "
                 "claims tau_bar = 0\n", method.c_str(), Fmt(tau_bar).c_str(), config.path.c_str(), config.design.tau_bar_line);
  }
  CheckSolverFlags(o.solver, given, method);
  // [controller] and [robust]: output feedback, structure, plant sets (problem_config.h).
  const bool problem_mode = HasProblemSections(config);
  if (problem_mode) CheckProblemMethod(config, method, given("--method"));
  if (config.controller.given)
    throw InputError(config.path, config.controller.given_line, "controller",
                     "a given controller is analysed by `analyze` and re-verified by `check`; design finds one "
                     "(remove F, or Ac, Bc, Cc, Dc)");
  o.solver.paper_seeds = !o.no_paper_seeds;
  const synth::Plant plant = ToSynthPlant(config.plant);
  synth::DesignOptions opts = MakeDesignOptions(config, o.solver);
  if (given("--min-margin"))
    opts.min_certificate_margin = CheckNonNegative(o.min_margin, "--min-margin", "(the certificate margin, see --help)");
  const double min_margin = opts.min_certificate_margin;
  if (!o.common.quiet) {
    // The first starts, one line each; after that the heartbeat below says what runs.
    // The heading comes with the first start's line, so that a call refused before any solve
    // (the memory limit) prints its error alone.
    auto count = std::make_shared<int>(0);
    const std::string heading = "design: " + method + ", " +
                                (o.min_gamma ? std::string("minimising gamma") : "gamma = " + std::to_string(gamma)) +
                                " at " + (delay_free ? std::string("no delay") : "tau_bar = " + Ms(tau_bar, 3)) + " ...";
    opts.on_start = [count, heading](const std::string& start, const synth::DesignResult& r) {
      if (*count == 0) std::fprintf(stderr, "%s\n", heading.c_str());
      if (++*count > 12) return;
      std::fprintf(stderr, "  start %s: %s (solver margin %.3g, %s, %.2f s)\n", start.c_str(),
                   r.certified ? "certified" : "not certified", r.margin.relative,
                   synth::ToString(r.summary.termination).c_str(), r.summary.wall_time_s);
    };
  }
  // Progress at least every 5 s, its solve count the summary's.
  ProgressReporter progress("design", o.common.quiet);
  opts.progress = progress.Sink();
  // --time-limit counts from here, for the design, its cells and the validation's bump run.
  opts.stop = opts.stop.WithTimeLimit(opts.time_limit_s);  // 0: no limit, the token as it is
  synth::DesignResult r;
  nlohmann::json cells, gain_design;
  if (problem_mode) {
    const synth::Problem problem = ProblemOf(config);
    if (o.min_gamma && !config.robust.intervals.empty()) {
      // Quarter-car intervals at min gamma: the gain searches alone (at tau_bar and slightly
      // beyond), each certified cell by cell; the smallest certified gamma kept
      // (DesignMinGammaOverCells; one common functional over the whole box is rarely the smallest).
      r = DesignMinGammaOverCells(config, method, tau_bar, opts, &cells, &gain_design);
    } else {
      r = o.min_gamma ? synth::DesignMinGamma(problem, method, tau_bar, opts)
                      : synth::Design(problem, method, gamma, tau_bar, opts);
      // Quarter-car intervals: the certificate cell by cell, cells split where it fails
      // (CertifyCells; the design's own certificate over the whole box stands when it suffices).
      if (!config.robust.intervals.empty())
        r = CertifyCells(config, method, r, o.min_gamma, gamma, tau_bar, opts, &cells);
    }
  } else {
    r = o.min_gamma ? synth::DesignMinGamma(plant, method, tau_bar, opts)
                    : synth::Design(plant, method, gamma, tau_bar, opts);
  }
  // The validation and the true figures can take seconds on a lightly damped loop: the
  // heartbeat says so, and its last line gives the solving time apart from them.
  if (!o.no_validate)
    progress.Stage("validating the gain in the simulator (delay margin, H-inf norm over [0, tau_bar], bump run) "
                   "and its true figures");
  DesignReportOptions ro;
  ro.seed = o.solver.seed;
  ro.validate = !o.no_validate;
  ro.min_gamma = o.min_gamma;
  ro.min_margin = min_margin;
  ro.cells = cells;
  ro.gain_design = gain_design;
  ro.stop = opts.stop;
  const DesignReport report = MakeDesignReport(config, r, ro);
  progress.Finish();
  const nlohmann::json& j = report.file;
  nlohmann::json d = report.file;  // non-const: a missing "validation" (--no-validate) reads as null
  const bool consistent = report.consistent;
  EmitJson(j, o.common.output_path, o.common.json);
  PrintWarnings(d["warnings"], o.common.quiet);
  if (!o.common.json) {
    std::printf("%s\n", DesignBrief(d).c_str());
    std::printf("solver: %s\n", r.summary.BriefReport().c_str());
    if (!r.certified && !r.certificate_message.empty()) std::printf("not certified: %s\n", r.certificate_message.c_str());
    if (d.contains("conservatism") && !d["conservatism"].is_null()) {
      const auto& c = d["conservatism"];
      std::printf("true figures of the gain: max norm on [0, tau_bar] %s, norm reaches gamma at %s; tau_bar / that %s, "
                  "gamma / true norm %s\n",
                  c["true_max_hinf_norm"].dump().c_str(),
                  TrueLimitText(c).c_str(),
                  c["tau_bar_over_true_limit"].dump().c_str(), c["gamma_over_true_norm"].dump().c_str());
    }
    std::printf("%s", problem_mode ? ProblemText(d).c_str() : WorstCaseText(d).c_str());
    if (d.contains("order")) std::printf("hierarchy: order %s, %s pieces\n", d["order"].dump().c_str(), d["pieces"].dump().c_str());
    if (!d["validation"].is_null()) {
      const auto& v = d["validation"];
      const bool resolved = !v.contains("bump") || v["bump"]["resolved"].get<bool>();
      std::printf("validation: delay margin %s, max H-inf norm over [0, tau_bar] %s, stable on grid %s, bump bounded %s",
                  v["delay_margin_s"].is_null() ? "none (stable for all delays)" : Ms(v["delay_margin_s"].get<double>(), 3).c_str(),
                  v["max_hinf_norm"].is_null() ? "inf (unstable)" : v["max_hinf_norm"].dump().c_str(),
                  v["stable_on_grid"].get<bool>() ? "yes" : "no",
                  v["bump_bounded"].get<bool>() ? "yes"
                  : resolved                    ? "no"
                  : v["bump"]["termination"] == "time_limit" ? "not decided, stopped by the time limit (inconclusive)"
                                                             : "unresolved (inconclusive)");
      if (v.contains("bump") && !v["bump"]["integrator"].get<std::string>().empty())
        std::printf(" (%s steps of %s)", v["bump"]["integrator"].get<std::string>().c_str(),
                    Ms(v["bump"]["dt_s"].get<double>(), 3).c_str());
      std::printf("\n");
    }
  }
  // The margin target (--min-margin, [design] min_margin): a certified design below it fails.
  const bool below_target = report.below_target;
  if (below_target && !o.common.json)
    std::printf("margin target: certificate margin %.6g below --min-margin %g%s\n", synth::CertificateMargin(r),
                min_margin, o.min_gamma ? "" : " (at this gamma; a larger gamma, or --min-gamma --min-margin, reaches more)");
  if (!consistent || below_target) return kExitNotCertified;
  return r.certified ? kExitOk : kExitNotCertified;
}

}  // namespace

void AddDesignCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<DesignCommandOptions>();
  CLI::App* sub = app.add_subcommand("design",
      "Synthesise, certify and validate a gain (Theorem 1, BRL or Bessel-Legendre)\n"
      "Synthesise a state-feedback gain by Theorem 1 (delay-dependent, Eqs. 7-8), the bounded real\n"
      "lemma (delay ignored) or bessel_legendre (the gain minimising the true worst-case H-inf norm\n"
      "over [0, tau_bar], then certified by the Bessel-Legendre hierarchy of --order N over --pieces),\n"
      "certify it from the returned matrices (eigenvalues of every LMI), and validate it in the\n"
      "simulator. Exit 0 only when certified.\n"
      "Example: tausynth design -c data/quarter_car.toml -o design.json");
  AddCommonOptions(sub, &o->common, false);
  sub->add_option("--method", o->method, "the method (default: [design] method):\n" + MethodHelp(MethodRole::kDesign));
  sub->add_option("--gamma", o->gamma, "H-inf level (default: [design] gamma)");
  sub->add_option("--tau-bar", o->tau_bar_s,
                  "delay bound, s, in [0, 10]: > 0 for theorem1 and bessel_legendre, 0 for brl (default: [design] tau_bar)");
  sub->add_flag("--min-gamma", o->min_gamma, "minimise gamma at tau_bar instead of maximising the margin at gamma");
  sub->add_option("--min-margin", o->min_margin,
                  "certificate margin the design must reach, >= 0 (default: [design] min_margin, else 0 = certified\n"
                  "is enough): the margin `check --min-margin` gates on. At a fixed gamma, exit 1 when the design's is\n"
                  "lower; with --min-gamma, the smallest gamma whose design reaches it");
  sub->add_flag("--no-validate", o->no_validate, "skip the simulator validation (faster)");
  AddSolverFlags(sub, &o->solver, &o->no_paper_seeds);
  sub->callback([run, o]() { *run = [o]() { return RunDesign(*o); }; });
}

}  // namespace tausynth::cli
