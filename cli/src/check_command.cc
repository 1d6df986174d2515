// tausynth check: re-verify designs from their stored matrices alone, for CI gates
// (design_check.h does the checking); here the flags, the JUnit report and the text.

#include <cmath>
#include <cstdio>
#include <memory>

#include "app.h"
#include "command_support.h"
#include "junit.h"
#include "output_paths.h"
#include "tausynth/contract/design_check.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"

namespace tausynth::cli {
namespace {

struct CheckOptions {
  CommonOptions common;
  std::string design_path;
  double min_margin = 0.0;
  bool validate = false;
  double eps = 1e-7;
  std::string junit_path;
  std::string baseline_path;
  double max_margin_drop = 0.5;
};

int RunCheck(const CheckOptions& o) {
  const GivenFlags& given = o.common.given;
  given.RefuseUnless(!o.baseline_path.empty(), {"--max-margin-drop"}, "without --baseline");
  if (given("--max-margin-drop")) CheckNonNegative(o.max_margin_drop, "--max-margin-drop", "(a fraction: 0.5 = 50 %)");
  if (given("--min-margin")) CheckNonNegative(o.min_margin, "--min-margin", "(the certificate margin, see --help)");
  if (given("--eps")) CheckInRange(o.eps, 0.0, 0.1, "--eps");
  const std::vector<std::string> inputs = {o.design_path, o.common.config_path, o.baseline_path};
  CheckOutputPath(o.common.output_path, "-o", inputs);
  CheckOutputPath(o.junit_path, "--junit", inputs);
  CheckDistinctOutputs(o.common.output_path, "-o", o.junit_path, "--junit");
  CheckRequest req;
  req.design_path = o.design_path;
  req.config_path = o.common.config_path;
  req.min_margin = o.min_margin;
  req.validate = o.validate;
  req.eps = o.eps;
  req.baseline_path = o.baseline_path;
  req.max_margin_drop = o.max_margin_drop;
  const CheckOutcome out = RunChecks(req);
  const nlohmann::json& j = out.report;
  if (!o.junit_path.empty()) {
    const std::string stem = [&]() {
      std::string s = o.design_path.substr(o.design_path.find_last_of('/') + 1);
      return s.substr(0, s.find('.'));
    }();
    std::vector<JunitCase> cases;
    for (const CheckedDesign& c : out.designs) {
      const nlohmann::json& r = c.result;
      JunitCase jc;
      jc.name = c.name;
      jc.classname = "tausynth.check." + stem;
      jc.status = c.failed ? JunitCase::Status::kFailed : c.allowed ? JunitCase::Status::kSkipped : JunitCase::Status::kPassed;
      jc.type = c.type;
      jc.message = c.reason;
      jc.time_s = c.time_s;
      std::string details = "where: " + (r["where"].is_string() ? r["where"].get<std::string>() : "(no line)") + "\n";
      if (c.failed || c.allowed) details += "reason: " + c.reason + "\n";
      details += "certified: " + r.value("certified", nlohmann::json(false)).dump() + "\n";
      details += "certificate margin: " + r.value("certificate_margin", nlohmann::json()).dump() + " (--min-margin " +
                 nlohmann::json(o.min_margin).dump() + ")\n";
      if (r.contains("baseline")) details += "baseline: " + r["baseline"].dump() + "\n";
      if (r.contains("point")) details += "point: " + r["point"].dump() + "\n";
      jc.details = details;
      cases.push_back(jc);
    }
    std::vector<std::pair<std::string, std::string>> props = {{"file", o.design_path}};
    if (!o.common.config_path.empty()) props.emplace_back("config", o.common.config_path);
    if (out.has_grid) props.emplace_back("grid_hash", out.grid_hash);
    if (!o.baseline_path.empty()) props.emplace_back("baseline", o.baseline_path);
    WriteFileAtomic(o.junit_path, JunitXml("tausynth check " + o.design_path, cases, props));
  }
  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) {
    for (const nlohmann::json& r : j["designs"]) {
      const std::string where = r["where"].is_string() ? r["where"].get<std::string>() : o.design_path;
      const nlohmann::json m = r.value("certificate_margin", nlohmann::json());
      std::printf("%s: %s %s%s%s%s\n", where.c_str(),
                  r["status"] == "failed" ? "FAIL" : r["status"] == "allowed" ? "ALLOWED" : "PASS",
                  r["name"].get<std::string>().c_str(), m.is_number() ? (": certificate margin " + m.dump()).c_str() : "",
                  r["reason"].is_string() ? (": " + r["reason"].get<std::string>()).c_str() : "",
                  r.contains("validation") ? (r["validation"]["passed"].get<bool>() ? ", validated" : ", VALIDATION FAILED") : "");
    }
    if (out.dropped_partial_line)
      std::printf("note: %s:%d, a partial last line (a killed sweep), was left out\n", o.design_path.c_str(), out.partial_line);
    if (out.sweep && o.common.config_path.empty()) std::printf("note: completeness not checked (give -c CONFIG to check the grid)\n");
    std::printf("%d passed, %d failed", out.passed - out.allowed, out.failed);
    if (out.allowed) std::printf(", %d allowed (uncertified in the baseline too)", out.allowed);
    if (out.sweep && out.has_grid)
      std::printf("; %zu missing, %zu duplicated, %zu foreign of %ld grid points", out.missing, out.duplicated, out.foreign,
                  out.grid_points);
    std::printf("\n");
  }
  return out.failed == 0 ? kExitOk : kExitNotCertified;
}

}  // namespace

void AddCheckCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand("check",
      "Re-verify stored designs from their matrices; gate CI on sweeps and baselines\n"
      "Re-verify designs from their stored matrices (no solver), on the plant the file embeds:\n"
      "recompute the largest eigenvalue of every LMI of the condition and require the worst\n"
      "certificate margin (-lambda_max after Jacobi scaling) to be >= --min-margin. Takes a\n"
      "design.json or a sweep's JSON Lines, in any folder, without a config. With -c CONFIG the\n"
      "file must belong to it: a design's plant must be the config's; a sweep must hold every\n"
      "point of the config's grid once, each of this sweep (missing, duplicated and foreign points\n"
      "fail, listed). --baseline OLD.jsonl fails a point certified in OLD that is now uncertified\n"
      "or missing, or whose margin fell by more than --max-margin-drop (for max_tau_bar/min_gamma\n"
      "sweeps: the searched tau_bar fell, or gamma rose, by more); a point uncertified in OLD may\n"
      "stay so. --junit writes a JUnit XML report (one test case per design or point). Exit 0 when\n"
      "everything passes, 1 otherwise: use it as a CI gate.\n"
      "Example: tausynth check -c data/examples/sweep.toml sweep.jsonl --baseline old.jsonl --junit report.xml");
  sub->add_option("design", o->design_path, "design.json, or a .jsonl file of a sweep")->required();
  AddCommonOptions(sub, &o->common, false);
  sub->add_option("--min-margin", o->min_margin,
                  "least acceptable certificate margin, >= 0 (default 0: a certificate is enough; it already needs\n"
                  "the margin above --eps)");
  sub->add_option("--eps", o->eps,
                  "certificate tolerance, in (0, 0.1]: every LMI needs its scaled largest eigenvalue below -eps\n"
                  "(default 1e-7)");
  sub->add_flag("--validate", o->validate, "also re-validate the gain in the simulator");
  sub->add_option("--junit", o->junit_path, "write a JUnit XML report here (GitLab, Jenkins, GitHub)");
  sub->add_option("--baseline", o->baseline_path, "an earlier sweep (or design) to gate regressions against");
  sub->add_option("--max-margin-drop", o->max_margin_drop,
                  "with --baseline: the largest relative fall of a margin, >= 0 (default 0.5 = 50 %)");
  sub->callback([run, o]() { *run = [o]() { return RunCheck(*o); }; });
}

}  // namespace tausynth::cli
