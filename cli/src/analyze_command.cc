// tausynth analyze: what a given gain does under delay. The exact delay margin and the stability
// intervals (crossing analysis, cross-checked with the rightmost characteristic roots), the true
// H∞ norm of the delayed loop at each τ, and the closed-loop poles at τ = 0. With --certify, which
// (τ̄, γ) Theorem 1 certifies for the gain (Eqs. 27 and 19 with K fixed).

#include <cmath>
#include <cstdio>
#include <iostream>

#include "app.h"
#include "command_support.h"
#include "design_flags.h"
#include "output_paths.h"
#include "tausynth/contract/controller_analysis.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/gain_analysis.h"
#include "tausynth/contract/gain_source.h"
#include "tausynth/contract/method_rules.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::cli {
namespace {

struct AnalyzeOptions {
  CommonOptions common;
  std::string gain, gain_file;
  std::vector<double> tau_s;
  double tau_max_s = 0;
  int points = 11;
  bool certify = false;
  double tau_bar_s = 0;
  double gamma = 0;
  std::string method;  ///< empty: [design] method if bessel_legendre, else theorem1
  SolverSettings solver;
};

int RunAnalyze(const AnalyzeOptions& o) {
  const GivenFlags& given = o.common.given;
  const Config config = LoadConfigOrDefault(o.common.config_path);
  RefuseDesignOnlyKeys(config, "analyze");
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path, o.gain_file});
  given.RefuseBoth("--gain", "--gain-file", "give one of them (both name the gain)");
  given.RefuseUnless(o.certify, {"--gamma", "--tau-bar", "--method", "--order", "--pieces"}, "without --certify");
  given.RefuseUnless(o.tau_s.empty(), {"--points"}, "with --tau (the delays are listed)");
  // [controller] (output feedback) and [robust]: the loop of the given controller, as a gain K on
  // its augmented plant (controller.h, ClosedLoop), and its worst case over the set.
  const bool problem_mode = HasProblemSections(config);
  const synth::ControllerType type = config.controller.spec.type;
  synth::Controller controller;
  if (type == synth::ControllerType::kState) {
    controller = synth::Controller::State(RequireGain(o.gain, o.gain_file, config));
  } else {
    given.RefuseUnless(false, {"--gain-file"}, "for a " + synth::ToString(type) + " controller (give it in [controller])");
    if (given("--gain")) {
      if (type != synth::ControllerType::kStaticOutput)
        throw UsageError("--gain: is the gain F of a static_output controller; a dynamic_output one is given in [controller]");
      if (config.controller.given)
        throw UsageError("--gain: [controller] F gives the controller already (give one of them)");
      controller = synth::Controller::StaticOutput(ParseGainString(o.gain, "--gain"));
    } else if (config.controller.given) {
      controller = *config.controller.given;
    } else {
      throw UsageError("analyze needs the controller: [controller] F (or Ac, Bc, Cc, Dc), or --gain for F");
    }
    std::string why;
    if (!controller.IsValid(ToSynthPlant(config.plant), &why, &config.controller.spec))
      throw UsageError("--gain: " + why);
  }
  CheckDelays(o.tau_s, "--tau");
  if (given("--tau-max")) CheckDelay(o.tau_max_s, "--tau-max", false);
  if (given("--points")) CheckIntRange(o.points, 1, 10000, "--points");
  // --method, else [design] method where it certifies a given gain, else Theorem 1 (the paper's).
  const std::string method = given("--method")                                              ? o.method
                             : MethodHasRole(config.design.method, MethodRole::kCertify) ? config.design.method
                                                                                         : "theorem1";
  double tau_bar = config.design.tau_bar_s, gamma = config.design.gamma;
  if (o.certify) {
    if (!MethodHasRole(method, MethodRole::kCertify))
      throw UsageError("--method: expected " + MethodList(MethodRole::kCertify) + " for --certify, got '" + method + "'");
    if (given("--tau-bar")) tau_bar = CheckDelay(o.tau_bar_s, "--tau-bar", false);
    else if (!(tau_bar > 0))
      throw InputError(config.path, config.design.tau_bar_line, "design.tau_bar",
                       "--certify needs tau_bar > 0 s (got " + Fmt(tau_bar) + "); give --tau-bar");
    if (given("--gamma")) gamma = CheckGamma(o.gamma, "--gamma");
    CheckSolverFlags(o.solver, given, method);
  }
  GainAnalysisRequest ar;
  ar.tau_s = o.tau_s;
  if (given("--tau-max")) ar.tau_max_s = o.tau_max_s;
  if (given("--points")) ar.points = o.points;
  nlohmann::json j = Envelope("analyze", config);
  j.update(AnalyzeControllerJson(config, controller, ar, o.certify ? tau_bar : config.design.tau_bar_s));
  const Eigen::MatrixXd K = synth::CloseLoop(ToSynthPlant(config.plant), controller).K;
  const nlohmann::json& hinf = j["hinf"];
  const bool has_z = config.plant.performance.q() > 0;

  int code = kExitOk;
  if (o.certify && problem_mode) {
    // The certificate of the controller's loop over the set (one plant without [robust]).
    CheckProblemMethod(config, method, given("--method"));
    bool certified = false;
    const nlohmann::json d =
        CertifyControllerJson(config, method, controller, gamma, tau_bar, MakeDesignOptions(config, o.solver), &certified);
    j["certified"] = certified;
    j["margin"] = d["margin"];
    j["certify"] = d;
    code = certified ? kExitOk : kExitNotCertified;
  } else if (o.certify) {
    code = CertifyGainJson(config, K, tau_bar, gamma, &j, method, o.solver);
  }

  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) {
    std::printf("gain K = %s\n", MatrixToJson(K).dump().c_str());
    if (problem_mode) std::printf("%s", ProblemText(j).c_str());
    const nlohmann::json& dm = j["delay_margin_s"];
    std::printf("closed loop at tau = 0: %s (%d unstable root(s))\n",
                j["stable_at_zero"].get<bool>() ? "stable" : "not stable", j["unstable_roots_at_zero"].get<int>());
    std::printf("delay margin: %s\n", dm.is_number() ? Ms(dm.get<double>(), 3).c_str() : "none (stable for every delay)");
    std::printf("stable intervals in [0, %s]:", Ms(j["tau_max_s"].get<double>(), 1).c_str());
    if (j["stable_intervals_s"].empty()) std::printf(" none");
    for (const auto& iv : j["stable_intervals_s"])
      std::printf(" [%s, %s]", Ms(iv[0].get<double>(), 3).c_str(), Ms(iv[1].get<double>(), 3).c_str());
    std::printf("\n");
    if (has_z) {
      std::printf("H-inf norm w -> z of the delayed loop:\n");
      for (const auto& row : hinf)
        std::printf("  tau = %9s  %s\n", Ms(row["tau_s"].get<double>()).c_str(),
                    row["norm"].is_null() ? "unstable" : std::to_string(row["norm"].get<double>()).c_str());
    }
    if (o.certify) PrintCertifySummary(j);
  }
  return code;
}

}  // namespace

void AddAnalyzeCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* sub = app.add_subcommand("analyze",
      "Delay margin, stable tau intervals and H-inf norms of a gain (--certify: Theorem 1 or Bessel-Legendre)\n"
      "What a gain does under delay: exact delay margin, stable intervals of tau, the true H-inf norm\n"
      "of the delayed loop at each tau, poles at tau = 0. With --certify: whether Theorem 1 (Eqs. 27,\n"
      "19 with K fixed) certifies the gain at --tau-bar and --gamma.\n"
      "Example: tausynth analyze -c data/quarter_car.toml --gain \"-3292,-6361,-10125,-20\" --json");
  AddCommonOptions(sub, &o->common, false);
  sub->add_option("--gain", o->gain, "gain K, rows separated by ';' (default: [gain] K of the config)");
  sub->add_option("--gain-file", o->gain_file, "read K from a design JSON file");
  sub->add_option("--tau", o->tau_s, "delays (s) at which to compute the H-inf norm, comma-separated")->delimiter(',');
  sub->add_option("--tau-max", o->tau_max_s, "range [0, T] (s, > 0) for the stable intervals (default: max(1 s, 2 x margin))");
  sub->add_option("--points", o->points, "number of tau points on [0, margin], >= 1, when --tau is not given (default 11)");
  sub->add_flag("--certify", o->certify, "also run the fixed-gain analysis at (--tau-bar, --gamma) (default: [design])");
  sub->add_option("--tau-bar", o->tau_bar_s, "delay bound for --certify, s, > 0 (default: [design] tau_bar)");
  sub->add_option("--gamma", o->gamma, "H-inf level for --certify, > 0 (default: [design] gamma)");
  sub->add_option("--method", o->method,
                  "the certificate of --certify (default: [design] method where it certifies a given gain, else\n"
                  "theorem1, whose certificate for a given K is Theorem 1 with K fixed, Eqs. 27, 19):\n" +
                      MethodHelp(MethodRole::kCertify));
  sub->add_option("--order", o->solver.order, "bessel_legendre: order N (default: [design] order, else 3)");
  sub->add_option("--pieces", o->solver.pieces, "bessel_legendre: pieces, 0 = automatic (default: [design] pieces, else 0)");
  sub->callback([run, o]() { *run = [o]() { return RunAnalyze(*o); }; });
}

}  // namespace tausynth::cli
