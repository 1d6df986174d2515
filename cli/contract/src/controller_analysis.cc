// What a given controller does (controller_analysis.h).

#include "tausynth/contract/controller_analysis.h"

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {

nlohmann::json AnalyzeControllerJson(const Config& config, const synth::Controller& controller,
                                     GainAnalysisRequest request, double worst_case_tau_bar_s) {
  const synth::ClosedLoop loop = synth::CloseLoop(ToSynthPlant(config.plant), controller);
  sim::DelayedPlant g = config.plant.dynamics;
  sim::PlantOutputs performance = config.plant.performance;
  if (controller.type == synth::ControllerType::kDynamicOutput) {
    // x̄ = (x, x_c): the loop of the dynamic controller is state feedback on the augmented plant.
    g.A = loop.plant.A;
    g.B1 = loop.plant.B1;
    g.B2 = loop.plant.B2;
    const long nc = loop.plant.A.rows() - config.plant.dynamics.A.rows();
    Eigen::MatrixXd C(performance.C.rows(), loop.plant.A.rows());
    C << performance.C, Eigen::MatrixXd::Zero(performance.C.rows(), nc);
    performance.C = C;
  }
  request.plant = &g;
  request.performance = &performance;
  nlohmann::json j = AnalyzeGainJson(config, loop.K, request);
  if (HasProblemSections(config)) j["controller"] = ControllerToJson(controller, config.controller.spec);
  if (config.robust.present) {
    CheckProblemMethod(config, "bessel_legendre", false);
    const double t = worst_case_tau_bar_s;
    if (!(t > 0))
      throw InputError(config.path, config.design.tau_bar_line, "design.tau_bar",
                       "the worst case over [robust] is over [0, tau_bar]: needs tau_bar > 0 s");
    const synth::PlantSet set = BuildPlantSet(config);
    j["worst_case"] = WorstCaseToJson(synth::EvaluateWorstCase(set, controller, t));
    j["worst_case"]["tau_bar_s"] = t;
    j["robust"] = {{"description", set.description}};
  }
  return j;
}

nlohmann::json CertifyControllerJson(const Config& config, const std::string& method, const synth::Controller& controller,
                                     double gamma, double tau_bar_s, const synth::DesignOptions& options, bool* certified) {
  const synth::DesignResult r = synth::Certify(ProblemOf(config), method, controller, gamma, tau_bar_s, options);
  nlohmann::json d = DesignToJson(r);
  AttachProblem(config, r, nlohmann::json::array(), &d);
  if (certified) *certified = r.certified;
  return d;
}

}  // namespace tausynth::contract
