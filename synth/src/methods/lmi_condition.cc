// Shared pieces of the LMI conditions (lmi_condition.h).

#include "methods/lmi_condition.h"

namespace tausynth::synth {

const Eigen::MatrixXd& Start::Get(const std::string& name) const {
  static const Eigen::MatrixXd kEmpty;
  const auto it = m.find(name);
  return it == m.end() ? kEmpty : it->second;
}

PolyMatrix ScaledGamma2Block(const ConditionSpec& spec, const MatrixVariable& g, int p) {
  if (spec.min_gamma) {
    PolyMatrix G(p, p);
    for (int i = 0; i < p; ++i) G(i, i) = Polynomial::Variable(g.offset, -1.0 / (spec.gamma_ref * spec.gamma_ref));
    return G;
  }
  return PolyMatrix::Identity(p, -spec.gamma * spec.gamma / (spec.gamma_ref * spec.gamma_ref));
}

std::vector<Start> LmiFormulation::LateStarts(const LmiCondition&, const PlantScaling&, const Plant&,
                                              const DesignOptions&, const StopToken&, DesignSummary*) const {
  return {};
}

}  // namespace tausynth::synth
