// Diagnose (design.h): the PBH test of plant.h at every plant of a problem, before any solve.

#include "diagnosis.h"

#include <limits>
#include <stdexcept>

namespace tausynth::synth {

std::string Diagnose(const Problem& problem, const Controller* given) {
  std::string why;
  if (!problem.set.IsValid(&why)) throw std::invalid_argument(why);
  const std::vector<Plant> plants = problem.set.AllPlants();
  const std::vector<std::string> labels = problem.set.AllLabels();
  const bool set = plants.size() > 1;
  const ControllerType type = given ? given->type : problem.controller.type;
  std::string out;
  for (size_t i = 0; i < plants.size(); ++i) {
    const Plant& p = plants[i];
    // What the feedback acts through: a given gain K (or F C2), the measured output of any output
    // feedback, or nothing (state feedback to design: only u's reach matters).
    Eigen::MatrixXd seen(0, p.n());
    std::string seen_name = "the feedback";
    if (given && type != ControllerType::kDynamicOutput) {
      seen = given->StateGain(p);
      seen_name = type == ControllerType::kState ? "the given gain K" : "the given gain F C2";
    } else if (type != ControllerType::kState) {
      seen = p.MeasuredOutput();
      seen_name = "the measured output y = C2 x";
    }
    const std::string d = DescribeUnstabilisable(FixedModes(p, seen), seen_name);
    if (d.empty()) continue;
    out += (out.empty() ? "" : "; ") + (set ? "plant " + (i < labels.size() ? labels[i] : std::to_string(i)) + ": " : "") + d;
  }
  return out;
}

std::optional<DesignResult> Diagnosed(const Problem& problem, const std::string& method, double gamma,
                                      double tau_bar_s, const DesignOptions& options, const Controller* given) {
  const std::string d = Diagnose(problem, given);
  if (d.empty()) return std::nullopt;
  DesignResult r;
  r.method = method;
  r.gamma = gamma > 0.0 ? gamma : std::numeric_limits<double>::quiet_NaN();
  r.tau_bar_s = tau_bar_s;
  r.diagnosis = d;
  r.certificate_message = d;
  r.summary.termination = SolveTermination::kNotRun;
  r.summary.backend = options.backend;
  r.summary.solver = ToString(options.backend);
  r.summary.message = "no solve run: " + d;
  if (given) {
    r.controller = *given;
    if (given->type != ControllerType::kDynamicOutput) r.K = given->StateGain(problem.nominal());
  }
  return r;
}

}  // namespace tausynth::synth
