// The design file of one design (design_report.h).

#include "tausynth/contract/design_report.h"

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_warnings.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/contract/validation_policy.h"

namespace tausynth::contract {

bool AttachDesignFields(const Config& config, const synth::DesignResult& r, const nlohmann::json& cells, bool validate,
                        nlohmann::json* d, const nlohmann::json& gain_design, const synth::StopToken& stop) {
  // The simulator's validation is of the nominal plant's loop u = K x(t - tau) (K = F C2 for a
  // static output feedback); a dynamic controller's loop is not a gain, and its true figures are
  // synth's (true_norm, worst_case).
  const bool gain_loop = r.controller.type != synth::ControllerType::kDynamicOutput;
  // A certified, validated gain's true figures (TrueNormJson) are evaluated once: a plain state
  // feedback's worst delay is read from them too.
  nlohmann::json conservatism;
  synth::DesignResult with_truth;
  const synth::DesignResult* rr = &r;
  if (validate && r.certified && gain_loop) {
    synth::TrueNormFigures t;
    conservatism = TrueNormJson(config, r, stop, &t);
    if (!conservatism.is_null() && !r.true_norm) {
      with_truth = r;
      with_truth.true_norm = t;
      rr = &with_truth;
    }
  }
  // [controller] and [robust]: the controller object, the set's claim and its worst case.
  if (HasProblemSections(config)) AttachProblem(config, r, cells, d, gain_design);
  else (*d)["worst_case"] = WorstCaseJson(config, *rr);  // the plain state feedback's worst delay
  bool consistent = true;
  if (validate && gain_loop) consistent = AttachValidation(config, r, d, nullptr, stop);
  if (!gain_loop) (*d)["validation"] = nullptr;
  if (validate && r.certified && gain_loop) (*d)["conservatism"] = conservatism;
  return consistent;
}

DesignReport MakeDesignReport(const Config& config, const synth::DesignResult& r, const DesignReportOptions& o) {
  DesignReport out;
  nlohmann::json j = Envelope("design", config, {o.seed});
  j["plant"] = PlantToJson(config.plant);  // self-contained: `check` needs no config
  nlohmann::json d = DesignToJson(r);
  out.consistent = AttachDesignFields(config, r, o.cells, o.validate, &d, o.gain_design, o.stop);
  if (o.min_margin > 0.0)
    d["margin_target"] = {{"min_margin", o.min_margin}, {"met", synth::MeetsMarginTarget(r, o.min_margin)}};
  d["warnings"] = DesignWarnings(config.plant, r, o.min_gamma, d.value("validation", nlohmann::json()));
  j.update(d);
  out.below_target = r.certified && !synth::MeetsMarginTarget(r, o.min_margin);
  out.file = std::move(j);
  return out;
}

}  // namespace tausynth::contract
